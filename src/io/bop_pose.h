// A pose as scene_gt.json holds it (private to io): the numbers BopSceneWriter writes
// (cam_R_m2c row-major at each float's shortest decimal, cam_t_m2c in mm) and the pose
// the BOP reader makes of them (the nearest rotation), so that BopStoredPose is exactly
// what a written scene reads back as.
#pragma once

#include <array>

#include "io/json_numbers.h"
#include "touchtrack/core/pose.h"

namespace touchtrack::bop_pose {

struct BopPoseNumbers {
  std::array<double, 9> cam_R_m2c{};     // row-major
  std::array<double, 3> cam_t_m2c_mm{};  // millimetres
};

inline BopPoseNumbers NumbersOf(const Pose& camera_T_model) {
  BopPoseNumbers numbers;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      numbers.cam_R_m2c[static_cast<std::size_t>(3 * row + col)] = json_numbers::FloatForJson(camera_T_model.linear()(row, col));
    }
  }
  for (int i = 0; i < 3; ++i) {
    numbers.cam_t_m2c_mm[static_cast<std::size_t>(i)] = json_numbers::MillimetresForJson(camera_T_model.translation()(i));
  }
  return numbers;
}

inline Pose PoseOf(const std::array<double, 9>& cam_R_m2c, const std::array<double, 3>& cam_t_m2c_mm) {
  std::array<float, 9> r_float{};
  for (std::size_t j = 0; j < 9; ++j) r_float[j] = static_cast<float>(cam_R_m2c[j]);
  return PoseFromRowMajor(r_float.data(), Eigen::Vector3f(static_cast<float>(cam_t_m2c_mm[0] / 1000.0),
                                                          static_cast<float>(cam_t_m2c_mm[1] / 1000.0),
                                                          static_cast<float>(cam_t_m2c_mm[2] / 1000.0)));
}

}  // namespace touchtrack::bop_pose
