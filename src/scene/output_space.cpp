// Output spaces (thesis §3.1). Thesis = OpenCV camera frame rotated 180° about X (y and z
// negated), in millimetres; OpenCV = the camera frame itself, in millimetres.
#include "touchtrack/scene/output_space.h"

#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kMmPerM = 1000.0F;

// output_R_camera: diag(1, -1, -1) for the thesis frame, identity for OpenCV.
Eigen::Vector3f AxisSigns(OutputFrame frame) {
  return frame == OutputFrame::kThesis ? Eigen::Vector3f(1.0F, -1.0F, -1.0F) : Eigen::Vector3f::Ones();
}

}  // namespace

std::string_view OutputFrameName(OutputFrame frame) {
  switch (frame) {
    case OutputFrame::kThesis: return "thesis";
    case OutputFrame::kOpenCv: return "opencv";
  }
  return "thesis";
}

OutputFrame ParseOutputFrame(std::string_view text, std::string_view flag) {
  if (text == "thesis") return OutputFrame::kThesis;
  if (text == "opencv") return OutputFrame::kOpenCv;
  throw Error(std::string(flag) + ": '" + std::string(text) + "' is not an output frame; expected thesis or opencv");
}

Eigen::Vector3f CameraToOutputMm(const Eigen::Vector3f& p_camera_m, OutputFrame frame) {
  return AxisSigns(frame).cwiseProduct(p_camera_m) * kMmPerM;
}

Eigen::Vector3f OutputMmToCamera(const Eigen::Vector3f& p_output_mm, OutputFrame frame) {
  // The axis flip is its own inverse.
  return AxisSigns(frame).cwiseProduct(p_output_mm) / kMmPerM;
}

OutputPose CameraPoseToOutput(const Pose& camera_T_model, OutputFrame frame) {
  const Eigen::Matrix3f output_R_camera = AxisSigns(frame).asDiagonal();
  OutputPose out;
  out.rotation = output_R_camera * camera_T_model.rotation();
  out.translation_mm = CameraToOutputMm(camera_T_model.translation(), frame);
  return out;
}

}  // namespace touchtrack
