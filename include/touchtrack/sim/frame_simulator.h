// One simulated RGB-D frame: the scene rendered from the IR camera and from the projector,
// then passed through the sensor model. Keeps its render buffers between frames.
#pragma once

#include <cstdint>
#include <vector>

#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {

class FrameSimulator {
 public:
  FrameSimulator(const CameraIntrinsics& intrinsics, const RenderParams& render, const KinectSensorParams& sensor);

  // The frame the sensor would report for `objects` and `planes` (camera frame). The
  // projector's view is rendered only when the sensor model needs it (ir_shadow on).
  [[nodiscard]] RgbdFrame Simulate(const std::vector<SceneObject>& objects, const std::vector<GroundPlane>& planes,
                                   std::int64_t frame_index, double timestamp_s);
  // The same, into `frame`, reusing its buffers (the frame loop's form).
  void SimulateInto(const std::vector<SceneObject>& objects, const std::vector<GroundPlane>& planes,
                    std::int64_t frame_index, double timestamp_s, RgbdFrame& frame);

  // Moves the point light (camera frame) for the following frames (a moving light).
  void set_light_camera_m(const Eigen::Vector3f& light_camera_m);

  // The ideal view of the last Simulate call, before the sensor model (for tests and previews).
  [[nodiscard]] const RenderedView& ideal_view() const { return camera_view_; }

 private:
  CameraIntrinsics intrinsics_;
  RenderParams render_;
  KinectSensorParams sensor_;
  RenderedView camera_view_;
  RenderedView projector_view_;
  std::vector<SceneObject> projector_objects_;  // reused: the objects as the projector sees them
  std::vector<GroundPlane> projector_planes_;
};

}  // namespace touchtrack
