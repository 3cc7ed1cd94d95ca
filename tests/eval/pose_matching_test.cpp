#include "touchtrack/eval/pose_matching.h"

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

TimedPose At(double t, double x) {
  TimedPose sample;
  sample.timestamp_s = t;
  sample.pose.translation().x() = x;
  return sample;
}

TEST(PoseMatchingTest, NearestInTimeWithinTheGapEachEstimateOnce) {
  const std::vector<TimedPose> truth = {At(0.0, 0), At(0.1, 1), At(0.2, 2), At(0.3, 3), At(0.4, 4)};
  // 0.11 belongs to 0.1; 0.285 and 0.31 compete for 0.3 (0.31 is nearer, 0.285 is left over);
  // nothing near 0.0 or 0.2 (tracking lost).
  const std::vector<TimedPose> estimate = {At(0.11, 10), At(0.285, 30), At(0.31, 31), At(0.405, 40)};
  const MatchedPoses matched = MatchByTime(estimate, truth, 0.02);
  ASSERT_EQ(matched.truth.size(), 3U);
  EXPECT_EQ(matched.timestamps_s, (std::vector<double>{0.1, 0.3, 0.4}));
  EXPECT_EQ(matched.estimate[0].translation().x(), 10);
  EXPECT_EQ(matched.estimate[1].translation().x(), 31);
  EXPECT_EQ(matched.estimate[2].translation().x(), 40);
  EXPECT_EQ(matched.truth[1].translation().x(), 3);
  EXPECT_EQ(matched.n_truth_without_estimate, 2U);
  EXPECT_EQ(matched.n_estimate_unused, 1U);
}

}  // namespace
}  // namespace touchtrack
