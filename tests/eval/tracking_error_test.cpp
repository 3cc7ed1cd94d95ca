#include "touchtrack/eval/tracking_error.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

Eigen::Isometry3d Pose3d(double angle_rad, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

TEST(TrackingErrorTest, QuaternionDistanceIsEquation42) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(QuaternionDistance(q, q), 0.0, 1e-15);
  EXPECT_NEAR(QuaternionDistance(q, Eigen::Quaterniond(-q.coeffs())), 0.0, 1e-15);  // the same rotation
  // A turn by α: ‖q1 − q2‖ = 2 sin(α / 4).
  const Eigen::Quaterniond turned = q * Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(QuaternionDistance(q, turned), 2.0 * std::sin(0.25), 1e-12);
  const Eigen::Quaterniond half_turn = q * Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(QuaternionDistance(q, half_turn), std::sqrt(2.0), 1e-12);  // the largest
  EXPECT_NEAR(RotationErrorDeg(q.toRotationMatrix(), turned.toRotationMatrix()), 180.0 / std::numbers::pi, 1e-9);
}

TEST(TrackingErrorTest, ErrorStatsAreTheThesisColumns) {
  const ErrorStats stats = SummariseErrors({1.0, -3.0, 2.0, -2.0});
  EXPECT_DOUBLE_EQ(stats.mean_abs, 2.0);
  EXPECT_DOUBLE_EQ(stats.max_abs, 3.0);
  EXPECT_NEAR(stats.sd_abs, std::sqrt((1.0 + 1.0 + 0.0 + 0.0) / 3.0), 1e-15);
  EXPECT_NEAR(stats.accuracy, std::sqrt((1.0 + 9.0 + 4.0 + 4.0) / 3.0), 1e-15);  // Eq. 4.1: m − 1
  EXPECT_EQ(stats.n, 4U);
  EXPECT_EQ(SummariseErrors({}).n, 0U);
}

TEST(TrackingErrorTest, SummaryIsPerAxisOfTheTruthsFrame) {
  std::vector<Eigen::Isometry3d> truth, estimate;
  for (int i = 0; i < 4; ++i) {
    truth.push_back(Pose3d(0.1 * i, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(i, 0.0, 1.0)));
    Eigen::Isometry3d e = truth.back();
    e.translation() += Eigen::Vector3d(i % 2 == 0 ? 0.01 : -0.01, 0.02, 0.0);
    e.linear() = e.linear() * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
    estimate.push_back(e);
  }
  const TrackingErrorSummary summary = SummariseTracking(estimate, truth);
  EXPECT_EQ(summary.n_frames, 4U);
  EXPECT_NEAR(summary.position[0].mean_abs, 0.01, 1e-12);
  EXPECT_NEAR(summary.position[1].mean_abs, 0.02, 1e-12);
  EXPECT_NEAR(summary.position[2].max_abs, 0.0, 1e-12);
  EXPECT_NEAR(summary.distance.mean_abs, std::sqrt(0.0005), 1e-12);
  EXPECT_NEAR(summary.angle_deg.mean_abs, 0.02 * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(summary.theta.mean_abs, 2.0 * std::sin(0.005), 1e-9);
  EXPECT_THROW((void)SummariseTracking(estimate, {}), Error);
}

TEST(TrackingErrorTest, AddMeasuresMotionAndAddSForgivesSymmetry) {
  // A ring of points about z: turning it about z moves every point but leaves the set.
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 360.0;
    ring.emplace_back(0.04 * std::cos(a), 0.04 * std::sin(a), 0.0);
  }
  const ModelDistance distance(ring);
  const Eigen::Isometry3d truth = Pose3d(0.3, Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0.1, 0.2, 1.0));
  Eigen::Isometry3d shifted = truth;
  shifted.translation() += Eigen::Vector3d(0.003, -0.004, 0.0);
  EXPECT_NEAR(distance.Add(shifted, truth), 0.005, 1e-12);
  const double ten_deg = 10.0 * std::numbers::pi / 180.0;  // a whole number of the ring's steps
  const Eigen::Isometry3d turned = truth * Pose3d(ten_deg, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(distance.Add(turned, truth), 2.0 * 0.04 * std::sin(0.5 * ten_deg), 1e-9);
  EXPECT_LT(distance.AddS(turned, truth), 1e-6);
  // A shift along the ring's axis is no symmetry: ADD-S sees all of it.
  Eigen::Isometry3d raised = truth;
  raised.translation() += truth.linear() * Eigen::Vector3d(0.0, 0.0, 0.005);
  EXPECT_NEAR(distance.AddS(raised, truth), 0.005, 1e-9);
  EXPECT_THROW(ModelDistance({}), Error);
}

}  // namespace
}  // namespace touchtrack
