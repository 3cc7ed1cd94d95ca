// The oriented-pair descriptor (thesis Eq. 2.7), its quantisation into hash keys, the
// frame a pair defines, and the seeded generator, shared by preparation and detection.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "touchtrack/core/pose.h"
#include "touchtrack/core/split_mix.h"

namespace touchtrack::detect_detail {

using touchtrack::SplitMix64;

// f = (‖p_v − p_u‖, ∠(n_u, n_v), ∠(n_u, p_v − p_u), ∠(n_v, p_u − p_v)), angles in [0, π].
struct PairFeature {
  float width_m = 0.0F;
  float angle_normals_rad = 0.0F;
  float angle_u_rad = 0.0F;
  float angle_v_rad = 0.0F;
};

inline float SafeAngle(float cosine) { return std::acos(std::clamp(cosine, -1.0F, 1.0F)); }

// False for a degenerate pair (coincident points, non-finite input): never a NaN key.
inline bool ComputePairFeature(const Eigen::Vector3f& p_u, const Eigen::Vector3f& n_u, const Eigen::Vector3f& p_v,
                               const Eigen::Vector3f& n_v, PairFeature& out) {
  const Eigen::Vector3f d = p_v - p_u;
  const float width = d.norm();
  if (!(width > 1e-9F) || !std::isfinite(width)) return false;
  const Eigen::Vector3f dir = d / width;
  out.width_m = width;
  out.angle_normals_rad = SafeAngle(n_u.dot(n_v));
  out.angle_u_rad = SafeAngle(n_u.dot(dir));
  out.angle_v_rad = SafeAngle(-n_v.dot(dir));
  return std::isfinite(out.angle_normals_rad) && std::isfinite(out.angle_u_rad) && std::isfinite(out.angle_v_rad);
}

// Hash bins and 8-bit codes of a feature.
struct PairQuantiser {
  float min_width_m = 0.0F;  // pair_width − tolerance
  float width_range_m = 1.0F;  // 2 × tolerance
  int n_distance_bins = 1;
  int n_angle_bins = 1;
  float angle_step_rad = 1.0F;

  [[nodiscard]] int n_keys() const { return n_distance_bins * n_angle_bins * n_angle_bins * n_angle_bins; }
  [[nodiscard]] float WidthUnit(float width_m) const { return (width_m - min_width_m) / width_range_m; }  // [0, 1] in range
  [[nodiscard]] int DistanceBin(float width_unit) const {
    return std::clamp(static_cast<int>(std::floor(width_unit * static_cast<float>(n_distance_bins))), 0,
                      n_distance_bins - 1);
  }
  [[nodiscard]] int AngleBin(float angle_rad) const {
    return std::clamp(static_cast<int>(std::floor(angle_rad / angle_step_rad)), 0, n_angle_bins - 1);
  }
  [[nodiscard]] int Key(int distance_bin, int b1, int b2, int b3) const {
    return ((distance_bin * n_angle_bins + b1) * n_angle_bins + b2) * n_angle_bins + b3;
  }
  [[nodiscard]] static std::uint32_t Code(float unit) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(unit, 0.0F, 1.0F) * 255.0F));
  }
  [[nodiscard]] std::uint32_t Descriptor(const PairFeature& f) const {
    constexpr float kInvPi = 1.0F / std::numbers::pi_v<float>;
    return Code(WidthUnit(f.width_m)) | (Code(f.angle_normals_rad * kInvPi) << 8U) |
           (Code(f.angle_u_rad * kInvPi) << 16U) | (Code(f.angle_v_rad * kInvPi) << 24U);
  }
};

// The frame of an oriented pair: origin at the midpoint, x along p_v − p_u, y along the part
// of n_u orthogonal to x (or of n_v when n_u is parallel to x). Also returns the part of n_v
// orthogonal to x (unit, or zero when parallel) to average the roll about x later.
struct PairFrame {
  Eigen::Matrix3f axes;  // columns x, y, z
  Eigen::Vector3f origin;
  Eigen::Vector3f v_perp;  // unit, or zero
  bool ok = false;
};

inline PairFrame MakePairFrame(const Eigen::Vector3f& p_u, const Eigen::Vector3f& n_u, const Eigen::Vector3f& p_v,
                               const Eigen::Vector3f& n_v) {
  PairFrame frame;
  const Eigen::Vector3f x = (p_v - p_u).normalized();
  Eigen::Vector3f a = n_u - n_u.dot(x) * x;
  Eigen::Vector3f b = n_v - n_v.dot(x) * x;
  const float na = a.norm();
  const float nb = b.norm();
  constexpr float kMinPerp = 0.05F;  // sin 3°: closer to parallel does not fix the roll
  frame.v_perp = nb > kMinPerp ? Eigen::Vector3f(b / nb) : Eigen::Vector3f::Zero();
  Eigen::Vector3f y;
  if (na > kMinPerp) {
    y = a / na;
  } else if (nb > kMinPerp) {
    y = frame.v_perp;
    frame.v_perp.setZero();  // already used for the roll
  } else {
    return frame;
  }
  frame.axes.col(0) = x;
  frame.axes.col(1) = y;
  frame.axes.col(2) = x.cross(y);
  frame.origin = 0.5F * (p_u + p_v);
  frame.ok = x.allFinite() && y.allFinite();
  return frame;
}

// camera_T_model mapping the model pair's frame onto the scene pair's. The roll about the
// pair axis is the mean of the rolls n_u and n_v each imply (halving the normal noise).
inline Pose PoseFromFrames(const PairFrame& model, const PairFrame& scene) {
  Eigen::Matrix3f rotation = scene.axes * model.axes.transpose();
  if (model.v_perp.squaredNorm() > 0.0F && scene.v_perp.squaredNorm() > 0.0F) {
    const Eigen::Vector3f x = scene.axes.col(0);
    const Eigen::Vector3f mapped = rotation * model.v_perp;
    const float roll = std::atan2(x.dot(mapped.cross(scene.v_perp)), mapped.dot(scene.v_perp));
    rotation = Eigen::AngleAxisf(0.5F * roll, x).toRotationMatrix() * rotation;
  }
  Pose pose = Pose::Identity();
  pose.linear() = rotation;
  pose.translation() = scene.origin - rotation * model.origin;
  return pose;
}

}  // namespace touchtrack::detect_detail
