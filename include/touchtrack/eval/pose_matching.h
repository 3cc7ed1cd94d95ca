// Pairs an estimated trajectory with the ground truth by time, and moves the estimate into
// the truth's frame (the thesis' chapter 4 compares in the motion capture's frame).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

namespace touchtrack {

struct TimedPose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // frame_T_model
};

struct MatchedPoses {
  std::vector<double> timestamps_s;          // the truth's
  std::vector<Eigen::Isometry3d> estimate;
  std::vector<Eigen::Isometry3d> truth;
  std::size_t n_truth_without_estimate = 0;  // the tracker reported nothing near that time (lost)
  std::size_t n_estimate_unused = 0;
};

// For each truth sample, the estimate nearest in time within max_gap_s (each estimate
// used once). Both lists in increasing time.
[[nodiscard]] MatchedPoses MatchByTime(const std::vector<TimedPose>& estimate, const std::vector<TimedPose>& truth,
                                       double max_gap_s);

}  // namespace touchtrack
