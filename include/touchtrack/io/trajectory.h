// Trajectory and point-pair files, the formats of motion-capture ground truth:
// - TUM trajectories (vision.in.tum.de/data/datasets/rgbd-dataset/file_formats):
//   "timestamp tx ty tz qx qy qz qw" per line, '#' comments, metres; each line is
//   target_T_body at that time (TUM's groundtruth.txt: world_T_camera).
// - Point pairs: "ax ay az bx by bz" per line, '#' comments; the same physical point
//   measured in two frames (the thesis' Table 4.1: camera, in its output space, and the
//   motion-capture world, in mm), for absolute orientation (Horn 1987).
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "touchtrack/core/pose.h"

namespace touchtrack {

struct TumPose {
  double timestamp_s = 0.0;
  Eigen::Vector3d t_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // unit

  [[nodiscard]] Pose ToPose() const;
  [[nodiscard]] static TumPose FromPose(double timestamp_s, const Pose& pose);
};

// Reads every line. Throws FieldError naming the file and line for a line that is not 8
// finite numbers, a zero-length quaternion (others are normalised), or a timestamp not
// after the previous line's.
[[nodiscard]] std::vector<TumPose> ReadTumTrajectory(const std::filesystem::path& file);

// Writes `comment` (each of its lines prefixed "# ") and one line per pose, atomically
// (a reader never sees half a file). Timestamps must increase (Error otherwise).
void WriteTumTrajectory(const std::filesystem::path& file, const std::vector<TumPose>& poses,
                        std::string_view comment);

struct PointPair {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

// Throws FieldError naming the file and line for a line that is not 6 finite numbers.
[[nodiscard]] std::vector<PointPair> ReadPointPairs(const std::filesystem::path& file);
void WritePointPairs(const std::filesystem::path& file, const std::vector<PointPair>& pairs, std::string_view comment);

}  // namespace touchtrack
