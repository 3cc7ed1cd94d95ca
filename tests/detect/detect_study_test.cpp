// The detection study of issue 4 as a test suite: 100 simulated scenes with each object
// and 50 without (full Kinect v1 sensor model, 0.6–1.5 m, clutter, up to 50 % occluded).
// At least 95 % found and at most 5 % false detections. About 20 s in Release, part of the
// default suite there; the asan preset leaves it out (label "study", ten times slower under
// the sanitizers, and the quick subset in detect_accuracy_test.cpp covers the same code).
// Alone: `ctest --preset study`.
#include <gtest/gtest.h>

#include "detect_scenes.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

void ExpectStudyPasses(const testing::DetectStudyOutcome& outcome) {
  EXPECT_GE(outcome.n_with, 100);
  EXPECT_GE(outcome.n_success * 100, 95 * outcome.n_with) << outcome.n_success << " of " << outcome.n_with << "\n"
                                                           << outcome.failures;
  EXPECT_LE(outcome.n_false * 100, 5 * outcome.n_without) << outcome.n_false << " of " << outcome.n_without << "\n"
                                                           << outcome.failures;
}

TEST(DetectStudyTest, TheMugIn100ScenesAndNotIn50) {
  const Mesh mug = MakeMug();
  ExpectStudyPasses(testing::RunDetectStudy(mug, MakeDuck(), true, Prepare(mug), 1000, 100, 50));
}

TEST(DetectStudyTest, TheDuckIn100ScenesAndNotIn50) {
  const Mesh duck = MakeDuck();
  ExpectStudyPasses(testing::RunDetectStudy(duck, MakeMug(), false, Prepare(duck), 1000, 100, 50));
}

}  // namespace
}  // namespace touchtrack
