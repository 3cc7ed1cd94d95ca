#include "touchtrack/core/pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace touchtrack {
namespace {

// Below this angle the series expansions are used (their error is far below float epsilon).
constexpr float kSmallAngleRad = 1e-4F;

// V = I + (1 − cos θ)/θ² [w]× + (θ − sin θ)/θ³ [w]×², the left Jacobian of SO(3).
Eigen::Matrix3f LeftJacobianSO3(const Eigen::Vector3f& w) {
  const float theta = w.norm();
  const Eigen::Matrix3f W = Hat(w);
  if (theta < kSmallAngleRad) return Eigen::Matrix3f::Identity() + 0.5F * W + W * W / 6.0F;
  const float theta_sq = theta * theta;
  return Eigen::Matrix3f::Identity() + (1.0F - std::cos(theta)) / theta_sq * W +
         (theta - std::sin(theta)) / (theta_sq * theta) * W * W;
}

Eigen::Matrix3f InverseLeftJacobianSO3(const Eigen::Vector3f& w) {
  const float theta = w.norm();
  const Eigen::Matrix3f W = Hat(w);
  if (theta < kSmallAngleRad) return Eigen::Matrix3f::Identity() - 0.5F * W + W * W / 12.0F;
  const float half = 0.5F * theta;
  const float coefficient = (1.0F - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3f::Identity() - 0.5F * W + coefficient * W * W;
}

}  // namespace

Eigen::Matrix3f Hat(const Eigen::Vector3f& a) {
  Eigen::Matrix3f m;
  m << 0.0F, -a.z(), a.y(),  //
      a.z(), 0.0F, -a.x(),   //
      -a.y(), a.x(), 0.0F;
  return m;
}

Eigen::Matrix3f ExpSO3(const Eigen::Vector3f& rotation_vector_rad) {
  const float theta = rotation_vector_rad.norm();
  if (theta < kSmallAngleRad) {
    const Eigen::Matrix3f W = Hat(rotation_vector_rad);
    Eigen::Matrix3f R = Eigen::Matrix3f::Identity() + W + 0.5F * W * W;
    // Re-orthonormalise the truncated series through a quaternion.
    return Eigen::Quaternionf(R).normalized().toRotationMatrix();
  }
  return Eigen::AngleAxisf(theta, rotation_vector_rad / theta).toRotationMatrix();
}

Eigen::Vector3f LogSO3(const Eigen::Matrix3f& rotation) {
  // Through the quaternion: stable near 0 and near pi, where the trace formula is not.
  Eigen::Quaternionf q(rotation);
  q.normalize();
  if (q.w() < 0.0F) q.coeffs() = -q.coeffs();  // the shorter of the two rotations
  const Eigen::Vector3f v = q.vec();
  const float sin_half = v.norm();
  if (sin_half < 1e-7F) return 2.0F * v;  // θ ≈ 2 sin(θ/2)
  const float theta = 2.0F * std::atan2(sin_half, q.w());
  return theta / sin_half * v;
}

Pose ExpSE3(const Vector6f& twist) {
  const Eigen::Vector3f v = twist.head<3>();
  const Eigen::Vector3f w = twist.tail<3>();
  Pose pose = Pose::Identity();
  pose.linear() = ExpSO3(w);
  pose.translation() = LeftJacobianSO3(w) * v;
  return pose;
}

Vector6f LogSE3(const Pose& pose) {
  Vector6f twist;
  const Eigen::Vector3f w = LogSO3(pose.linear());
  twist.tail<3>() = w;
  twist.head<3>() = InverseLeftJacobianSO3(w) * pose.translation();
  return twist;
}

float RotationAngleBetweenRad(const Pose& a, const Pose& b) {
  const Eigen::Matrix3f relative = a.linear().transpose() * b.linear();
  return LogSO3(relative).norm();
}

Pose PoseFromRowMajor(const float rotation_row_major[9], const Eigen::Vector3f& translation_m) {
  const Eigen::Matrix3f raw = Eigen::Map<const Eigen::Matrix<float, 3, 3, Eigen::RowMajor>>(rotation_row_major);
  // Nearest rotation in the Frobenius sense: U diag(1, 1, det(U V^T)) V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3f> svd(raw, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3f correction = Eigen::Matrix3f::Identity();
  correction(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0F ? -1.0F : 1.0F;
  Pose pose = Pose::Identity();
  pose.linear() = svd.matrixU() * correction * svd.matrixV().transpose();
  pose.translation() = translation_m;
  return pose;
}

}  // namespace touchtrack
