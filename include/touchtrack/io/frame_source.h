// Frame sources that deliver frames as they happen (issue 7): live cameras through OpenNI2
// (`openni2://` or `openni2://DEVICE_URI`: Kinect v1, Xtion, Astra …) and libfreenect
// (`freenect://` or `freenect://INDEX`: Kinect v1), and anything else that paces frames in
// real time (the simulator's `sim://`, sim/simulated_source.h). Depth is registered to
// colour by the device; intrinsics come from the device or a calibration file.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack {

struct FrameSourceInfo {
  std::string uri;             // as opened
  std::string description;     // one line for people: "OpenNI2: PrimeSense Carmine 1.09"
  double rate_hz = 30.0;       // the device's frame rate
  CameraIntrinsics intrinsics; // of the (registered) depth image
  bool has_color = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  [[nodiscard]] virtual const FrameSourceInfo& info() const = 0;
  // The next frame, waiting for it (frame_index counts from 0, timestamp_s from the first
  // frame); nullopt when the source has ended. Throws Error when the device fails or is
  // unplugged mid-run, naming the source.
  [[nodiscard]] virtual std::optional<RgbdFrame> Next() = 0;
};

// Whether `uri` names a live camera (openni2://…, freenect://…).
[[nodiscard]] bool IsLiveCameraUri(std::string_view uri);

// Opens a live camera. `calibration`: a camera.json (fx, fy, cx, cy, width, height) whose
// intrinsics replace the device's. Throws Error with one line for a build without that
// driver, no device attached ("openni2://: no device attached (OpenNI2: …)"), or a device
// that cannot deliver registered depth.
[[nodiscard]] std::unique_ptr<FrameSource> OpenLiveCamera(std::string_view uri,
                                                          const std::optional<std::filesystem::path>& calibration = {});

}  // namespace touchtrack
