// The quick accuracy suite (issue 4): simulated scenes with the full Kinect v1 sensor model,
// the object at a random stable pose on a table 0.6–1.5 m away, among boxes (and often the
// other object), up to 50 % hidden by an occluder. Success: the best instance within 10 % of
// the diameter by ADD-S for the mug (rotationally symmetric but for its handle, which is
// often out of sight) and by ADD for the duck. The 200-scene study is in
// bench/detect_bench.cpp (BM_DetectStudy).
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "detect_scenes.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

constexpr std::uint64_t kScenesWithObject = 8;   // per object
constexpr std::uint64_t kScenesWithout = 4;      // per object

// Each test program run prepares only the model it needs (ctest runs one test per process).
struct Object {
  Mesh mesh;
  Mesh other;
  PreparedModel model;
};
const Object& SharedObject(bool mug) {
  if (mug) {
    static const Object the_mug{MakeMug(), MakeDuck(), Prepare(MakeMug())};
    return the_mug;
  }
  static const Object the_duck{MakeDuck(), MakeMug(), Prepare(MakeDuck())};
  return the_duck;
}

struct Outcome {
  int n_scenes = 0;
  int n_success = 0;
  std::string failures;  // one line per failed scene
};

Outcome RunWithObject(bool mug) {
  const Object& shared = SharedObject(mug);
  const Mesh& object = shared.mesh;
  const PreparedModel& model = shared.model;
  testing::DetectSceneMaker maker(object, shared.other, mug);
  Detector detector(model, DetectParams{});
  Outcome outcome;
  for (std::uint64_t seed = 1; seed <= kScenesWithObject; ++seed) {
    const testing::DetectScene scene = maker.Make(seed, {});
    const DetectResult result = detector.Detect(scene.frame);
    ++outcome.n_scenes;
    float error = -1.0F;
    if (result.valid) {
      const Pose& estimate = result.instances.front().camera_T_model;
      error = mug ? testing::AddSError(object.vertices, estimate, scene.camera_T_model)
                  : testing::AddError(object.vertices, estimate, scene.camera_T_model);
      if (error < 0.1F * model.diameter_m) {
        ++outcome.n_success;
        continue;
      }
    }
    outcome.failures += "seed " + std::to_string(seed) + " at " + std::to_string(scene.distance_m) + " m, " +
                        std::to_string(scene.occlusion) + " hidden: " +
                        (result.valid ? "error " + std::to_string(error) + " m" : result.reason) + "\n";
  }
  return outcome;
}

Outcome RunWithout(bool mug) {
  const Object& shared = SharedObject(mug);
  testing::DetectSceneMaker maker(shared.mesh, shared.other, mug);
  Detector detector(shared.model, DetectParams{});
  testing::DetectSceneOptions options;
  options.with_object = false;
  Outcome outcome;
  for (std::uint64_t seed = 1; seed <= kScenesWithout; ++seed) {
    const DetectResult result = detector.Detect(maker.Make(seed, options).frame);
    ++outcome.n_scenes;
    if (!result.valid) {
      ++outcome.n_success;
    } else {
      outcome.failures += "seed " + std::to_string(seed) + ": score " + std::to_string(result.instances.front().score) + "\n";
    }
  }
  return outcome;
}

// At least 95 % (with these few scenes: all of them).
void ExpectAtLeast95Percent(const Outcome& outcome) {
  EXPECT_GE(outcome.n_success * 100, 95 * outcome.n_scenes) << outcome.n_success << " of " << outcome.n_scenes << "\n"
                                                             << outcome.failures;
}

TEST(DetectAccuracyTest, FindsTheMug) { ExpectAtLeast95Percent(RunWithObject(true)); }
TEST(DetectAccuracyTest, FindsTheDuck) { ExpectAtLeast95Percent(RunWithObject(false)); }
TEST(DetectAccuracyTest, FindsNoMugWhereThereIsNone) { ExpectAtLeast95Percent(RunWithout(true)); }
TEST(DetectAccuracyTest, FindsNoDuckWhereThereIsNone) { ExpectAtLeast95Percent(RunWithout(false)); }

}  // namespace
}  // namespace touchtrack
