#include "touchtrack/eval/absolute_orientation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "touchtrack/core/error.h"

namespace touchtrack {

AbsoluteOrientation AlignPointPairs(const std::vector<PointPair>& pairs) {
  if (pairs.size() < 3) {
    throw Error("absolute orientation: " + std::to_string(pairs.size()) + " point pairs; expected at least 3");
  }
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
  for (const PointPair& pair : pairs) {
    mean_a += pair.a;
    mean_b += pair.b;
  }
  mean_a /= static_cast<double>(pairs.size());
  mean_b /= static_cast<double>(pairs.size());
  // M = Σ a' b'ᵀ over the centred points; Horn's symmetric 4×4 N; its top eigenvector is
  // the rotation's quaternion (w, x, y, z).
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const PointPair& pair : pairs) m += (pair.a - mean_a) * (pair.b - mean_b).transpose();
  const Eigen::Vector3d delta(m(1, 2) - m(2, 1), m(2, 0) - m(0, 2), m(0, 1) - m(1, 0));
  Eigen::Matrix4d n;
  n(0, 0) = m.trace();
  n.block<1, 3>(0, 1) = delta.transpose();
  n.block<3, 1>(1, 0) = delta;
  n.block<3, 3>(1, 1) = m + m.transpose() - m.trace() * Eigen::Matrix3d::Identity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(n);
  const Eigen::Vector4d eigenvalues = solver.eigenvalues();  // increasing
  // Collinear points leave the rotation about their line free: the two largest eigenvalues
  // coincide (relative to the spread of the points).
  const double spread = std::max(m.norm(), 1e-300);
  if (eigenvalues(3) - eigenvalues(2) < 1e-9 * spread) {
    throw Error("absolute orientation: the " + std::to_string(pairs.size()) +
                " points lie on one line (or one point); expected points that span a plane or a volume");
  }
  const Eigen::Vector4d q = solver.eigenvectors().col(3);
  AbsoluteOrientation result;
  result.b_T_a.linear() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
  result.b_T_a.translation() = mean_b - result.b_T_a.linear() * mean_a;
  double sum_sq = 0.0;
  for (const PointPair& pair : pairs) {
    const double residual = (pair.b - result.b_T_a * pair.a).norm();
    sum_sq += residual * residual;
    result.max_residual = std::max(result.max_residual, residual);
  }
  result.n_pairs = pairs.size();
  result.rms_residual = std::sqrt(sum_sq / static_cast<double>(pairs.size()));
  return result;
}

}  // namespace touchtrack
