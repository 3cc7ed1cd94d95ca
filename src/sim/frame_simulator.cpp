#include "touchtrack/sim/frame_simulator.h"

#include "touchtrack/core/error.h"

namespace touchtrack {

FrameSimulator::FrameSimulator(const CameraIntrinsics& intrinsics, const RenderParams& render,
                               const KinectSensorParams& sensor)
    : intrinsics_(intrinsics), render_(render), sensor_(sensor) {
  if (const auto problem = intrinsics_.Problem()) throw Error("simulator intrinsics: " + *problem);
}

RgbdFrame FrameSimulator::Simulate(const std::vector<SceneObject>& objects, const std::vector<GroundPlane>& planes,
                                   std::int64_t frame_index, double timestamp_s) {
  RgbdFrame frame;
  SimulateInto(objects, planes, frame_index, timestamp_s, frame);
  return frame;
}

void FrameSimulator::set_light_camera_m(const Eigen::Vector3f& light_camera_m) {
  render_.light_x_m = light_camera_m.x();
  render_.light_y_m = light_camera_m.y();
  render_.light_z_m = light_camera_m.z();
}

void FrameSimulator::SimulateInto(const std::vector<SceneObject>& objects, const std::vector<GroundPlane>& planes,
                                  std::int64_t frame_index, double timestamp_s, RgbdFrame& frame) {
  // The projector's view first, so that the camera's (larger: depth, normals, labels,
  // colour) is the fresher in the cache when the sensor model reads both.
  const RenderedView* projector_view = nullptr;
  if (sensor_.ir_shadow) {
    // The projector sees the same scene from its own pose: move everything into its frame.
    const Pose projector_T_camera = ProjectorFromCamera(sensor_);
    projector_objects_ = objects;
    for (SceneObject& object : projector_objects_) object.camera_T_model = projector_T_camera * object.camera_T_model;
    projector_planes_ = planes;
    for (GroundPlane& plane : projector_planes_) {
      // n · p = d in the camera frame; p_camera = camera_T_projector p_projector.
      const Eigen::Vector3f n_projector = projector_T_camera.linear() * plane.n_camera;
      plane.d_m = plane.d_m + n_projector.dot(projector_T_camera.translation());
      plane.n_camera = n_projector;
    }
    // Only its depth is used (the shadow test): the depth-only render, bit-identical in depth.
    RenderDepth(intrinsics_, projector_objects_, projector_planes_, render_, projector_view_);
    projector_view = &projector_view_;
  }
  Render(intrinsics_, objects, planes, render_, camera_view_);
  SimulateKinectInto(camera_view_, projector_view, intrinsics_, frame_index, timestamp_s, sensor_, frame);
}

}  // namespace touchtrack
