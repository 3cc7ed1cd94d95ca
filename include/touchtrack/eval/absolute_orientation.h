// Absolute orientation (Horn 1987, closed form with unit quaternions; the thesis' Appendix
// B): the rigid transform that maps points measured in one frame onto the same points
// measured in another. Chapter 4 aligns the tracker's space to the motion capture's this
// way, from the 40 calibration points of Table 4.1.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "touchtrack/io/trajectory.h"

namespace touchtrack {

struct AbsoluteOrientation {
  Eigen::Isometry3d b_T_a = Eigen::Isometry3d::Identity();  // b ≈ b_T_a · a for each pair
  double rms_residual = 0.0;                                // of |b − b_T_a · a|, in the pairs' unit
  double max_residual = 0.0;
  std::size_t n_pairs = 0;
};

// Least-squares rigid alignment of pairs[i].a onto pairs[i].b. Throws Error for fewer than
// three pairs, or points that do not fix a rotation (all on one line).
[[nodiscard]] AbsoluteOrientation AlignPointPairs(const std::vector<PointPair>& pairs);

}  // namespace touchtrack
