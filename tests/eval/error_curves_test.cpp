// Error against distance and angular speed (the thesis' Figures 4.6-4.12): per-frame
// samples from known motions, and their means over bins.
#include "touchtrack/eval/error_curves.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// The object circles the camera at `radius` in the x-z plane at `rate_rad_s`; the estimate
// is off by `offset` along the truth's axes.
struct Circle {
  std::vector<double> t;
  std::vector<Eigen::Isometry3d> truth, estimate;
};
Circle MakeCircle(double radius, double rate_rad_s, const Eigen::Vector3d& offset, int n) {
  Circle c;
  for (int i = 0; i < n; ++i) {
    const double t = i / 30.0;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = radius * Eigen::Vector3d(std::sin(rate_rad_s * t), 0.0, std::cos(rate_rad_s * t));
    c.t.push_back(t);
    c.truth.push_back(pose);
    pose.translation() += offset;
    pose.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
    c.estimate.push_back(pose);
  }
  return c;
}

TEST(ErrorCurvesTest, SamplesHaveTheCirclesDistanceAngularSpeedAndError) {
  const Circle c = MakeCircle(1000.0, 0.18, Eigen::Vector3d(1.0, -2.0, 3.0), 60);
  const std::vector<ErrorSample> samples = ErrorSamples(c.t, c.estimate, c.truth, Eigen::Isometry3d::Identity());
  ASSERT_EQ(samples.size(), 60U);
  for (const ErrorSample& s : samples) {
    EXPECT_NEAR(s.distance, 1000.0, 1e-9);
    EXPECT_NEAR(s.angular_speed_rad_s, 0.18, 1e-6);
    EXPECT_TRUE(s.position_error.isApprox(Eigen::Vector3d(1.0, -2.0, 3.0), 1e-9));
    EXPECT_NEAR(s.angle_deg, 0.1 * 180.0 / M_PI, 1e-9);
  }
  // The truth in another frame: moved back into the camera's, distances are the same.
  Eigen::Isometry3d truth_frame_T_camera = Eigen::Isometry3d::Identity();
  truth_frame_T_camera.translation() = Eigen::Vector3d(500.0, 0.0, 0.0);
  std::vector<Eigen::Isometry3d> moved = c.truth;
  for (Eigen::Isometry3d& pose : moved) pose = truth_frame_T_camera * pose;
  const std::vector<ErrorSample> in_other =
      ErrorSamples(c.t, moved, moved, truth_frame_T_camera.inverse());
  EXPECT_NEAR(in_other[10].distance, 1000.0, 1e-9);
  EXPECT_THROW((void)ErrorSamples(c.t, c.estimate, {}, Eigen::Isometry3d::Identity()), Error);
}

TEST(ErrorCurvesTest, BinsAverageTheSamplesInTheirRange) {
  // Two circles, 1 m and 2 m away, the farther with twice the error.
  Circle near = MakeCircle(1000.0, 0.1, Eigen::Vector3d(1.0, 0.0, 0.0), 30);
  const Circle far = MakeCircle(2000.0, 0.1, Eigen::Vector3d(2.0, 0.0, 0.0), 30);
  std::vector<ErrorSample> samples = ErrorSamples(near.t, near.estimate, near.truth, Eigen::Isometry3d::Identity());
  const std::vector<ErrorSample> far_samples = ErrorSamples(far.t, far.estimate, far.truth, Eigen::Isometry3d::Identity());
  samples.insert(samples.end(), far_samples.begin(), far_samples.end());
  const std::vector<ErrorBin> bins = BinErrors(samples, ErrorVariable::kDistance, 4);
  ASSERT_EQ(bins.size(), 4U);
  EXPECT_NEAR(bins.front().low, 1000.0, 1e-9);
  EXPECT_NEAR(bins.back().high, 2000.0, 1e-9);
  EXPECT_EQ(bins[0].n, 30U);
  EXPECT_EQ(bins[1].n + bins[2].n, 0U);
  EXPECT_EQ(bins[3].n, 30U);
  EXPECT_NEAR(bins[0].mean_abs_axis[0], 1.0, 1e-9);
  EXPECT_NEAR(bins[3].mean_abs_axis[0], 2.0, 1e-9);
  EXPECT_NEAR(bins[3].mean_abs_distance, 2.0, 1e-9);
  EXPECT_THROW((void)BinErrors(samples, ErrorVariable::kAngularSpeed, 0), Error);
  EXPECT_TRUE(BinErrors({}, ErrorVariable::kDistance, 3).empty());
}

}  // namespace
}  // namespace touchtrack
