// A scenario's scene read as a sequence (SimulatedSequence) is the scene WriteScenario
// writes, read back from its files: the same depth, colour, camera, times and ground truth
// (the oracle is the written dataset), in whatever order its frames are read.
#include "touchtrack/sim/simulated_sequence.h"

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"
#include "touchtrack/sim/stress_scenarios.h"

namespace touchtrack {
namespace {

constexpr int kNFrames = 4;

// The static mug whose light moves only at frame 1: WriteScenario's simulator keeps that
// light for the frames after it, so a frame's light depends on the frames before it.
class LightMovedOnceScenario final : public Scenario {
 public:
  LightMovedOnceScenario() {
    StaticSceneParams params;
    params.n_frames = kNFrames;
    inner_ = MakeStaticScenario(ScenarioModel{1, "mug", MakeMug()}, params);
  }
  [[nodiscard]] std::string_view name() const override { return "light-moved-once"; }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return inner_->models(); }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return inner_->scenes(); }
  void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const override {
    inner_->Frame(scene, frame_index, frame);
    if (frame_index == 1) frame.light_camera_m = Eigen::Vector3f(-0.8F, -0.2F, 0.3F);
  }

 private:
  std::unique_ptr<Scenario> inner_;
};

// Every field a reader gives of each frame, against the written and read-back scene.
void ExpectSameAsWritten(const Scenario& written_scenario, std::unique_ptr<Scenario> streamed_scenario,
                         const std::string& name, const std::vector<std::size_t>& read_order) {
  const std::filesystem::path dataset = testing::ScratchDir("simulated-scene-sequence-" + name);
  ScenarioWriteOptions options;  // the full sensor model
  WriteScenario(written_scenario, dataset, options);
  const std::unique_ptr<SequenceReader> written = OpenSequence(dataset / "test" / "000001");
  SimulatedSequence streamed(std::move(streamed_scenario), 0, options.render, options.sensor);

  const SequenceInfo& info = streamed.info();
  EXPECT_EQ(info.format, SequenceFormat::kSimulated);
  EXPECT_EQ(info.path.filename(), "000001");  // the scene folder's name: track's default --scene-id
  EXPECT_EQ(info.n_frames, written->info().n_frames);
  EXPECT_EQ(info.frame_ids, written->info().frame_ids);
  EXPECT_EQ(info.intrinsics, written->info().intrinsics);
  EXPECT_EQ(info.depth_unit_m, written->info().depth_unit_m);
  EXPECT_EQ(info.has_color, written->info().has_color);
  EXPECT_EQ(info.obj_ids, written->info().obj_ids);
  ASSERT_EQ(read_order.size(), info.n_frames);
  for (const std::size_t position : read_order) {
    const RgbdFrame expected = written->ReadFrame(position);
    const RgbdFrame frame = streamed.ReadFrame(position);
    EXPECT_EQ(frame.depth, expected.depth) << name << " frame " << position;
    EXPECT_EQ(frame.color, expected.color) << name << " frame " << position;
    EXPECT_EQ(frame.intrinsics, expected.intrinsics);
    EXPECT_EQ(frame.depth_unit_m, expected.depth_unit_m);
    EXPECT_EQ(frame.timestamp_s, expected.timestamp_s);
    EXPECT_EQ(frame.frame_index, expected.frame_index);
    EXPECT_EQ(streamed.TimestampS(position), written->TimestampS(position));
    const std::vector<GroundTruthPose> truth = streamed.ObjectGroundTruth(position);
    const std::vector<GroundTruthPose> expected_truth = written->ObjectGroundTruth(position);
    ASSERT_EQ(truth.size(), expected_truth.size());
    for (std::size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(truth[i].obj_id, expected_truth[i].obj_id);
      // Bit for bit: what scene_gt.json holds, not the scenario's own (unrounded) pose.
      EXPECT_TRUE(truth[i].camera_T_model.matrix() == expected_truth[i].camera_T_model.matrix())
          << name << " frame " << position << "\n" << truth[i].camera_T_model.matrix() << "\nvs\n"
          << expected_truth[i].camera_T_model.matrix();
    }
    EXPECT_FALSE(streamed.CameraGroundTruth(position).has_value());
  }
}

TEST(SimulatedSceneSequenceTest, ReadsInOrderWhatWriteScenarioWrites) {
  // The lighting stress scene: the light circles, the sensor's gain drifts, the mug stands still.
  StressParams params;
  params.n_frames = kNFrames;
  const auto make = [&params] { return MakeStressScenario(StressKind::kLighting, ScenarioModel{1, "mug", MakeMug()}, params); };
  ExpectSameAsWritten(*make(), make(), "lighting", {0, 1, 2, 3});
}

TEST(SimulatedSceneSequenceTest, AnyReadOrderGivesTheWrittenFrames) {
  // Frames 2 and 3 have frame 1's light in the written scene, also when read before frame 1.
  ExpectSameAsWritten(LightMovedOnceScenario(), std::make_unique<LightMovedOnceScenario>(), "light-moved-once", {3, 0, 2, 1});
}

TEST(SimulatedSceneSequenceTest, RejectsAFrameOrSceneItDoesNotHave) {
  StaticSceneParams params;
  params.n_frames = 2;
  SimulatedSequence scene(MakeStaticScenario(ScenarioModel{1, "mug", MakeMug()}, params), 0, RenderParams{}, KinectSensorParams{});
  try {
    (void)scene.ReadFrame(2);
    ADD_FAILURE() << "frame 2 of 2 was read";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sim://static/000001: no frame at position 2; it has 2");
  }
  try {
    const SimulatedSequence missing(MakeStaticScenario(ScenarioModel{1, "mug", MakeMug()}, params), 1, RenderParams{},
                                    KinectSensorParams{});
    ADD_FAILURE() << "scene 2 of 1 was opened";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "sim://static: no scene 2; it has 1");
  }
}

}  // namespace
}  // namespace touchtrack
