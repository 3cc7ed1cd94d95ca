#include "touchtrack/eval/tracking_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/kd_tree.h"

namespace touchtrack {

double QuaternionDistance(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2) {
  const Eigen::Vector4d a = q1.normalized().coeffs();
  const Eigen::Vector4d b = q2.normalized().coeffs();
  return std::min((a - b).norm(), (a + b).norm());
}

double RotationErrorDeg(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2) {
  const double cosine = std::clamp(0.5 * ((r1.transpose() * r2).trace() - 1.0), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / std::numbers::pi;
}

ErrorStats SummariseErrors(const std::vector<double>& signed_errors) {
  ErrorStats stats;
  stats.n = signed_errors.size();
  if (stats.n == 0) return stats;
  double sum_abs = 0.0;
  double sum_sq = 0.0;
  for (const double e : signed_errors) {
    sum_abs += std::abs(e);
    sum_sq += e * e;
    stats.max_abs = std::max(stats.max_abs, std::abs(e));
  }
  const double n = static_cast<double>(stats.n);
  stats.mean_abs = sum_abs / n;
  double sum_dev = 0.0;
  for (const double e : signed_errors) sum_dev += (std::abs(e) - stats.mean_abs) * (std::abs(e) - stats.mean_abs);
  const double dof = stats.n > 1 ? n - 1.0 : 1.0;  // the sample SD and Eq. 4.1's m − 1
  stats.sd_abs = std::sqrt(sum_dev / dof);
  stats.accuracy = std::sqrt(sum_sq / dof);
  return stats;
}

struct ModelDistance::Index {
  KdTree tree;
};

ModelDistance::ModelDistance(std::vector<Eigen::Vector3d> model_points) : points_(std::move(model_points)) {
  if (points_.empty()) throw Error("ADD/ADD-S: the model has no points");
  std::vector<Eigen::Vector3f> points_f;
  points_f.reserve(points_.size());
  for (const Eigen::Vector3d& p : points_) points_f.push_back(p.cast<float>());
  index_ = std::make_unique<Index>(Index{KdTree(std::move(points_f))});
}
ModelDistance::~ModelDistance() = default;
ModelDistance::ModelDistance(ModelDistance&&) noexcept = default;
ModelDistance& ModelDistance::operator=(ModelDistance&&) noexcept = default;

double ModelDistance::Add(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) const {
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points_) sum += (estimate * p - truth * p).norm();
  return sum / static_cast<double>(points_.size());
}

double ModelDistance::AddS(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) const {
  // min_j |E p_i − T p_j| = min_j |T⁻¹ E p_i − p_j|: one tree over the model serves every pose.
  const Eigen::Isometry3d truth_inverse_estimate = truth.inverse() * estimate;
  double sum = 0.0;
  for (const Eigen::Vector3d& p : points_) {
    const Eigen::Vector3d q = truth_inverse_estimate * p;
    const std::vector<Neighbor> nearest = index_->tree.Nearest(q.cast<float>(), 1);
    sum += (q - points_[nearest.front().index]).norm();
  }
  return sum / static_cast<double>(points_.size());
}

TrackingErrorSummary SummariseTracking(const std::vector<Eigen::Isometry3d>& estimate,
                                       const std::vector<Eigen::Isometry3d>& truth) {
  if (estimate.size() != truth.size() || estimate.empty()) {
    throw Error("tracking error: " + std::to_string(estimate.size()) + " estimated and " +
                std::to_string(truth.size()) + " true poses; expected the same number, at least one");
  }
  std::array<std::vector<double>, 3> axis_errors;
  std::vector<double> distance, theta, angle;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector3d e = estimate[i].translation() - truth[i].translation();
    for (int axis = 0; axis < 3; ++axis) axis_errors[static_cast<std::size_t>(axis)].push_back(e[axis]);
    distance.push_back(e.norm());
    theta.push_back(QuaternionDistance(Eigen::Quaterniond(estimate[i].linear()), Eigen::Quaterniond(truth[i].linear())));
    angle.push_back(RotationErrorDeg(estimate[i].linear(), truth[i].linear()));
  }
  TrackingErrorSummary summary;
  for (std::size_t axis = 0; axis < 3; ++axis) summary.position[axis] = SummariseErrors(axis_errors[axis]);
  summary.distance = SummariseErrors(distance);
  summary.theta = SummariseErrors(theta);
  summary.angle_deg = SummariseErrors(angle);
  summary.n_frames = estimate.size();
  return summary;
}

}  // namespace touchtrack
