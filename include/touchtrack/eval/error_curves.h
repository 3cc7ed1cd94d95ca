// Tracking error against the object's distance from the camera and against its angular
// speed as the camera sees it (the thesis' Figures 4.6–4.12): per-frame samples and their
// means over bins of the variable.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace touchtrack {

struct ErrorSample {
  double timestamp_s = 0.0;
  double distance = 0.0;             // camera to the object (the truth), in the poses' length unit
  double angular_speed_rad_s = 0.0;  // of the direction camera → object (the truth), from the neighbouring samples
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  // estimate − truth, per axis of the truth's frame
  double angle_deg = 0.0;            // the rotation between estimate and truth
};

// One sample per matched pair. estimate[i], truth[i]: truth_frame_T_model at timestamps_s[i];
// camera_T_truth_frame places the truth's frame relative to the camera (identity when the
// truth is in the camera frame). Error when the sizes differ.
[[nodiscard]] std::vector<ErrorSample> ErrorSamples(const std::vector<double>& timestamps_s,
                                                    const std::vector<Eigen::Isometry3d>& estimate,
                                                    const std::vector<Eigen::Isometry3d>& truth,
                                                    const Eigen::Isometry3d& camera_T_truth_frame);

enum class ErrorVariable { kDistance, kAngularSpeed };

struct ErrorBin {
  double low = 0.0;   // the bin holds variable values in [low, high)
  double high = 0.0;
  std::size_t n = 0;
  std::array<double, 3> mean_abs_axis{};  // mean |error| per axis
  double mean_abs_distance = 0.0;         // mean |position error|
  double mean_angle_deg = 0.0;
};

// The samples' means over n_bins equal bins spanning the variable's range (empty bins kept,
// with n = 0). Error when n_bins < 1.
[[nodiscard]] std::vector<ErrorBin> BinErrors(const std::vector<ErrorSample>& samples, ErrorVariable variable,
                                              int n_bins);

}  // namespace touchtrack
