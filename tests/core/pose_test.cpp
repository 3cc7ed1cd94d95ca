#include "touchtrack/core/pose.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

// Oracle: the 4×4 matrix exponential of the twist's se(3) matrix, by scaling and squaring a
// Taylor series in double precision.
Eigen::Matrix4d MatrixExponential(const Eigen::Matrix4d& a) {
  int squarings = 0;
  double norm = a.norm();
  while (norm > 0.5) { norm /= 2.0; ++squarings; }
  const Eigen::Matrix4d scaled = a / std::pow(2.0, squarings);
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 30; ++k) {
    term = term * scaled / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

Vector6f RandomTwist(std::mt19937& rng, float max_angle_rad) {
  std::uniform_real_distribution<float> unit(-1.0F, 1.0F);
  Eigen::Vector3f axis(unit(rng), unit(rng), unit(rng));
  axis.normalize();
  std::uniform_real_distribution<float> angle(0.0F, max_angle_rad);
  Vector6f twist;
  twist.head<3>() = Eigen::Vector3f(unit(rng), unit(rng), unit(rng)) * 0.5F;
  twist.tail<3>() = axis * angle(rng);
  return twist;
}

TEST(PoseTest, ExpMatchesTheMatrixExponential) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector6f twist = RandomTwist(rng, 3.0F);
    Eigen::Matrix4d se3 = Eigen::Matrix4d::Zero();
    se3.topLeftCorner<3, 3>() = Hat(twist.tail<3>()).cast<double>();
    se3.topRightCorner<3, 1>() = twist.head<3>().cast<double>();
    const Eigen::Matrix4d expected = MatrixExponential(se3);
    const Eigen::Matrix4d actual = ExpSE3(twist).matrix().cast<double>();
    EXPECT_LT((expected - actual).cwiseAbs().maxCoeff(), 2e-6) << "twist " << twist.transpose();
  }
}

TEST(PoseTest, ExpOfLogIsIdentityMap) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    // Angles up to just below pi, and tiny ones that take the series branch.
    const float max_angle = trial % 5 == 0 ? 1e-5F : 3.1F;
    const Pose pose = ExpSE3(RandomTwist(rng, max_angle));
    const Pose back = ExpSE3(LogSE3(pose));
    EXPECT_LT((pose.matrix() - back.matrix()).cwiseAbs().maxCoeff(), 2e-5F);
  }
}

TEST(PoseTest, LogOfExpRecoversTheTwist) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const Vector6f twist = RandomTwist(rng, trial % 4 == 0 ? 1e-5F : 3.0F);
    EXPECT_LT((LogSE3(ExpSE3(twist)) - twist).cwiseAbs().maxCoeff(), 5e-5F) << twist.transpose();
  }
}

TEST(PoseTest, LogIsStableNearHalfTurn) {
  const Eigen::Vector3f axis = Eigen::Vector3f(1.0F, 2.0F, -0.5F).normalized();
  const float angle = std::numbers::pi_v<float> - 1e-6F;
  const Eigen::Vector3f w = LogSO3(Eigen::AngleAxisf(angle, axis).toRotationMatrix());
  EXPECT_NEAR(w.norm(), angle, 1e-4F);
  EXPECT_GT(std::abs(w.normalized().dot(axis)), 1.0F - 1e-5F);
}

TEST(PoseTest, CompositionOfRotationsAboutOneAxisAddsTwists) {
  // exp(a) exp(b) = exp(a + b) when a and b commute (same rotation axis, translation along it).
  const Eigen::Vector3f axis = Eigen::Vector3f(0.3F, -0.4F, 0.866F).normalized();
  Vector6f a;
  a.head<3>() = 0.2F * axis;
  a.tail<3>() = 0.7F * axis;
  Vector6f b;
  b.head<3>() = -0.05F * axis;
  b.tail<3>() = 0.9F * axis;
  const Pose composed = ExpSE3(a) * ExpSE3(b);
  EXPECT_LT((composed.matrix() - ExpSE3(a + b).matrix()).cwiseAbs().maxCoeff(), 1e-5F);
}

TEST(PoseTest, FrameNamedCompositionChainsLikeTheConvention) {
  std::mt19937 rng(4);
  const Pose camera_T_model = ExpSE3(RandomTwist(rng, 2.0F));
  const Pose model_T_zone = ExpSE3(RandomTwist(rng, 2.0F));
  const Eigen::Vector3f p_zone(0.01F, 0.02F, -0.03F);
  const Eigen::Vector3f via_model = camera_T_model * (model_T_zone * p_zone);
  const Eigen::Vector3f direct = (camera_T_model * model_T_zone) * p_zone;
  EXPECT_LT((via_model - direct).norm(), 1e-6F);
  const Pose identity = camera_T_model * camera_T_model.inverse();
  EXPECT_LT((identity.matrix() - Eigen::Matrix4f::Identity()).cwiseAbs().maxCoeff(), 1e-6F);
}

TEST(PoseTest, RotationAngleBetweenPoses) {
  Pose a = Pose::Identity();
  Pose b = Pose::Identity();
  b.linear() = Eigen::AngleAxisf(0.25F, Eigen::Vector3f::UnitY()).toRotationMatrix();
  b.translation() = Eigen::Vector3f(1.0F, 2.0F, 3.0F);  // translation does not count
  EXPECT_NEAR(RotationAngleBetweenRad(a, b), 0.25F, 1e-6F);
  EXPECT_NEAR(RotationAngleBetweenRad(b, a), 0.25F, 1e-6F);
}

TEST(PoseTest, PoseFromRowMajorReadsRowsAndReorthonormalises) {
  // A rotation of 90° about z, written row-major with round-off as files have it.
  const float rotation[9] = {0.0F, -1.0000003F, 0.0F, 0.9999998F, 0.0F, 0.0F, 0.0F, 0.0F, 1.0000001F};
  const Pose pose = PoseFromRowMajor(rotation, Eigen::Vector3f(0.1F, 0.2F, 0.3F));
  const Eigen::Vector3f x_rotated = pose.linear() * Eigen::Vector3f::UnitX();
  EXPECT_LT((x_rotated - Eigen::Vector3f::UnitY()).norm(), 1e-6F);
  EXPECT_LT((pose.linear() * pose.linear().transpose() - Eigen::Matrix3f::Identity()).norm(), 1e-6F);
  EXPECT_NEAR(pose.linear().determinant(), 1.0F, 1e-6F);
  EXPECT_EQ(pose.translation(), Eigen::Vector3f(0.1F, 0.2F, 0.3F));
}

}  // namespace
}  // namespace touchtrack
