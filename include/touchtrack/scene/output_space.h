// The output spaces (thesis §3.1). Inside touchtrack everything is in the OpenCV camera
// frame (x right, y down, z forward) in metres. The thesis reports in millimetres, origin
// at the lens, X right, Y up, Z growing towards the back of the camera, so objects in
// front have negative Z: the OpenCV frame rotated 180° about X, scaled × 1000.
#pragma once

#include <string_view>

#include <Eigen/Core>

#include "touchtrack/core/pose.h"

namespace touchtrack {

enum class OutputFrame {
  kThesis,  // mm, X right, Y up, Z towards the back (default of every output)
  kOpenCv,  // mm, x right, y down, z forward (BOP's convention)
};

// "thesis" or "opencv"; the name used in files and messages.
[[nodiscard]] std::string_view OutputFrameName(OutputFrame frame);
// Parses "thesis" or "opencv"; throws Error naming `flag` otherwise.
[[nodiscard]] OutputFrame ParseOutputFrame(std::string_view text, std::string_view flag);

// A camera-frame point (metres) in the output space (millimetres).
[[nodiscard]] Eigen::Vector3f CameraToOutputMm(const Eigen::Vector3f& p_camera_m, OutputFrame frame);
// The inverse: an output-space point (mm) back into the camera frame (metres).
[[nodiscard]] Eigen::Vector3f OutputMmToCamera(const Eigen::Vector3f& p_output_mm, OutputFrame frame);

// A pose in an output space: p_output_mm = rotation * p_model_m * 1000 + translation_mm.
struct OutputPose {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  // output_R_model
  Eigen::Vector3f translation_mm = Eigen::Vector3f::Zero();
};
[[nodiscard]] OutputPose CameraPoseToOutput(const Pose& camera_T_model, OutputFrame frame);

}  // namespace touchtrack
