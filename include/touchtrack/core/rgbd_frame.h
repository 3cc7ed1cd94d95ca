// One frame of a depth camera, with its registered colour when the source has it.
#pragma once

#include <cstdint>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/image.h"

namespace touchtrack {

struct RgbdFrame {
  DepthImage depth;             // uint16; metres = value × depth_unit_m; 0 = no measurement
  float depth_unit_m = 0.001F;  // metres per depth unit (BOP depth_scale × 0.001; TUM 1/5000)
  ColorImage color;             // registered to depth (same size), or empty when the source has none
  CameraIntrinsics intrinsics;  // of the depth image
  double timestamp_s = 0.0;     // seconds, from the source's clock (0 at the first frame for simulated data)
  std::int64_t frame_index = 0; // the source's own frame id (BOP im_id, or position in a TUM list)

  [[nodiscard]] bool HasColor() const { return !color.empty(); }
  // Depth at (x, y) in metres, 0 where there is no measurement.
  [[nodiscard]] float DepthAtM(int x, int y) const {
    return static_cast<float>(depth.at(x, y)) * depth_unit_m;
  }
};

}  // namespace touchtrack
