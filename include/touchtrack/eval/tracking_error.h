// The thesis' tracking-error measures (chapter 4, ALGORITHMS.md §5): per axis of the
// ground truth's frame the mean |error| ± SD, the maximum and the "average accuracy" of
// Eq. 4.1; the quaternion distance θ of Eq. 4.2 and the angle; and ADD / ADD-S (mean
// model-point distance, and to the nearest model point for symmetric objects).
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

namespace touchtrack {

// θ(q1, q2) = min(‖q1 − q2‖, ‖q1 + q2‖) for unit quaternions, in [0, √2] (Eq. 4.2).
[[nodiscard]] double QuaternionDistance(const Eigen::Quaterniond& q1, const Eigen::Quaterniond& q2);
// The angle of the rotation from one orientation to the other, degrees in [0, 180].
[[nodiscard]] double RotationErrorDeg(const Eigen::Matrix3d& r1, const Eigen::Matrix3d& r2);

// Mean |e| ± SD, max |e| and a = sqrt(Σ e² / (m − 1)) (Eq. 4.1) of a list of signed errors.
struct ErrorStats {
  double mean_abs = 0.0;
  double sd_abs = 0.0;
  double max_abs = 0.0;
  double accuracy = 0.0;  // Eq. 4.1
  std::size_t n = 0;
};
[[nodiscard]] ErrorStats SummariseErrors(const std::vector<double>& signed_errors);

// ADD and ADD-S of an estimated pose against the truth, over a model's points (both
// poses map model points into the same frame; distances in that frame's unit).
class ModelDistance {
 public:
  explicit ModelDistance(std::vector<Eigen::Vector3d> model_points);  // Error when empty
  ~ModelDistance();
  ModelDistance(ModelDistance&&) noexcept;
  ModelDistance& operator=(ModelDistance&&) noexcept;

  [[nodiscard]] double Add(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) const;
  [[nodiscard]] double AddS(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) const;

 private:
  struct Index;
  std::vector<Eigen::Vector3d> points_;
  std::unique_ptr<Index> index_;
};

// The Table 4.2 columns for one run: the errors of estimated positions against the truth,
// per axis of the truth's frame (in the poses' unit), and the orientation errors.
struct TrackingErrorSummary {
  std::array<ErrorStats, 3> position;  // x, y, z of the truth's frame
  ErrorStats distance;                 // |position error|
  ErrorStats theta;                    // Eq. 4.2
  ErrorStats angle_deg;
  std::size_t n_frames = 0;
};
// Pairs estimate[i] with truth[i] (both truth_frame_T_model); Error when the sizes differ
// or are zero.
[[nodiscard]] TrackingErrorSummary SummariseTracking(const std::vector<Eigen::Isometry3d>& estimate,
                                                     const std::vector<Eigen::Isometry3d>& truth);

}  // namespace touchtrack
