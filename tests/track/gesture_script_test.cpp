// Gestures end to end (issue 7): the mug is turned, tilted, lifted and flipped on a script
// (sim/gesture_script.h) in front of the simulated Kinect; the pipeline finds and tracks it
// and its gesture interpreter must report every scripted rotation step, tilt, flip, lift and
// their returns once, in the span the script did them, and nothing else.
#include "touchtrack/sim/gesture_script.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/sim/procedural_mug.h"

#include "scenario_frames.h"

namespace touchtrack {
namespace {

std::string Describe(const GestureEvent& event) {
  std::string text(GestureTypeName(event.type));
  if (event.type == GestureType::kRotate) text.append(event.direction > 0 ? "+" : "-");
  return text.append(" at ").append(std::to_string(event.timestamp_s)).append(" s");
}

std::string Describe(const ScriptedGesture& gesture) {
  std::string text(GestureTypeName(gesture.type));
  if (gesture.type == GestureType::kRotate) text.append(gesture.direction > 0 ? "+" : "-");
  return text.append(" in [").append(std::to_string(gesture.start_s)).append(", ").append(std::to_string(gesture.end_s)).append("] s");
}

// Each scripted gesture matched to one reported event of its type (and direction) in its
// span, in order; what is left over on either side is a failure.
void ExpectEveryScriptedGestureOnce(const std::vector<ScriptedGesture>& script, const std::vector<GestureEvent>& events) {
  std::vector<bool> used(events.size(), false);
  for (const ScriptedGesture& gesture : script) {
    bool found = false;
    for (std::size_t i = 0; i < events.size() && !found; ++i) {
      const GestureEvent& e = events[i];
      if (used[i] || e.type != gesture.type || e.timestamp_s < gesture.start_s || e.timestamp_s > gesture.end_s) continue;
      if (gesture.type == GestureType::kRotate && e.direction != gesture.direction) continue;
      used[i] = true;
      found = true;
    }
    EXPECT_TRUE(found) << "not reported: " << Describe(gesture);
  }
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_TRUE(used[i]) << "spurious: " << Describe(events[i]);
  }
}

GestureScriptScenario MugScript() { return GestureScriptScenario(ScenarioModel{1, "mug", MakeMug()}, GestureScriptParams{}); }

TEST(GestureScriptTest, TheScriptTurnsTiltsLiftsAndFlipsTheMugOnTheTable) {
  const GestureScriptScenario scenario = MugScript();
  std::vector<std::string> kinds;
  for (const ScriptedGesture& g : scenario.script()) kinds.push_back(Describe(g).substr(0, Describe(g).find(' ')));
  EXPECT_EQ(kinds, (std::vector<std::string>{"rotate+", "rotate+", "rotate+", "rotate-", "rotate-", "tilt", "upright",
                                             "lift", "put_down", "flip", "upright"}));
  // Nothing ever goes below the table; the lift raises it, the flip lays it on its side.
  const Mesh mug = MakeMug();
  const GroundPlane& table = scenario.table();
  const int n_frames = scenario.scenes().front().n_frames;
  float highest_bottom_m = 0.0F;
  float most_lean_deg = 0.0F;
  for (int i = 0; i < n_frames; i += 3) {
    const Pose camera_T_model = scenario.CameraFromModel(i / 30.0);
    float lowest_m = 1e9F;
    for (const Eigen::Vector3f& v : mug.vertices) lowest_m = std::min(lowest_m, table.n_camera.dot(camera_T_model * v) - table.d_m);
    EXPECT_GT(lowest_m, -1e-4F) << "frame " << i;
    highest_bottom_m = std::max(highest_bottom_m, lowest_m);
    const float cosine = camera_T_model.linear().col(2).dot(table.n_camera);
    most_lean_deg = std::max(most_lean_deg, std::acos(std::clamp(cosine, -1.0F, 1.0F)) * 57.29578F);
  }
  EXPECT_NEAR(highest_bottom_m, GestureScriptParams{}.lift_m, 0.002F);
  EXPECT_NEAR(most_lean_deg, GestureScriptParams{}.flip_deg, 1.5F);
}

TEST(GestureScriptTest, TheInterpreterOnTheTruePosesReportsTheScriptExactly) {
  const GestureScriptScenario scenario = MugScript();
  const Mesh mug = MakeMug();
  const AxisAlignedBox box = BoundingBox(mug.vertices);
  GestureInterpreter interpreter(GestureParams{}, 0.5F * (box.min + box.max));
  std::vector<GestureEvent> events;
  for (int i = 0; i < scenario.scenes().front().n_frames; ++i) {
    GestureInput input;
    input.timestamp_s = i / 30.0;
    input.camera_T_model = scenario.CameraFromModel(input.timestamp_s);
    input.ground_camera = Plane{scenario.table().n_camera, scenario.table().d_m};
    for (GestureEvent& e : interpreter.Update(input)) events.push_back(e);
  }
  ExpectEveryScriptedGestureOnce(scenario.script(), events);
}

TEST(GestureScriptTest, ThePipelineReportsEveryScriptedGestureOnceAndNothingElse) {
  const GestureScriptScenario scenario = MugScript();
  testing::ScenarioFrames frames(scenario, 11);
  const PreparedModel model = Prepare(MakeMug());
  Pipeline pipeline({{&model, "mug"}}, PipelineParams{});
  std::vector<GestureEvent> events;
  int n_tracked = 0;
  for (int i = 0; i < frames.size(); ++i) {
    const FrameResult result = pipeline.Process(frames.Frame(i));
    const ObjectTrack& object = result.objects.front();
    n_tracked += object.track.valid ? 1 : 0;
    for (const GestureEvent& e : object.gestures) events.push_back(e);
  }
  EXPECT_GE(n_tracked, frames.size() - 30);  // found within the first second and never lost
  ExpectEveryScriptedGestureOnce(scenario.script(), events);
}

}  // namespace
}  // namespace touchtrack
