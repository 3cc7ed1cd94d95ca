// The bigger simulated touch study for the report (label study): both detectors on
// 2 participants x all 4 conditions x 3 touches per zone, printing Table 5.1's figures.
#include <gtest/gtest.h>

#include "touch_study_runner.h"

namespace touchtrack {
namespace {

TEST(TouchStudyReport, BothDetectorsOnTheFullConditions) {
  TouchStudyParams study;
  study.n_participants = 2;
  study.touches_per_zone = 3;
  study.hold_s = 1.0F;
  study.seed = 11;
  testing::TouchStudyRunOptions thesis_options;
  thesis_options.kind = TouchKind::kThesis;
  const std::vector<testing::TouchStudyStats> stats = testing::RunTouchStudy(study, {testing::TouchStudyRunOptions{}, thesis_options});
  const testing::TouchStudyStats& ours = stats[0];
  const testing::TouchStudyStats& thesis = stats[1];
  ours.Print("default");
  thesis.Print("thesis");
  EXPECT_GE(ours.OverallAccuracy(), thesis.OverallAccuracy());
}

}  // namespace
}  // namespace touchtrack
