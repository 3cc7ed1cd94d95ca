// Pictures of frames for a person to look at: false-colour depth and contact sheets.
// Visualisation lives here, in the app, never inside algorithm modules.
#pragma once

#include <vector>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack::app {

// Depth as colour: near red through yellow and green to far blue (a "jet"-like ramp over
// [near_m, far_m]); black where there is no measurement.
[[nodiscard]] ColorImage FalseColorDepth(const RgbdFrame& frame, float near_m, float far_m);

// Frames side by side at half size, one row per frame: colour (grey when the frame has
// none) on the left, false-colour depth on the right.
[[nodiscard]] ColorImage ContactSheet(const std::vector<RgbdFrame>& frames, float near_m, float far_m);

// The depths a false-colour ramp of `frame` should span: its 1st to 99th percentile, and no
// farther than the Kinect's 4 m (an ideal sensor sees the floor to the horizon).
struct DepthRange {
  float near_m = 0.0F;
  float far_m = 1.0F;
};
[[nodiscard]] DepthRange PreviewDepthRange(const RgbdFrame& frame);

// `frame`'s colour, or its false-colour depth over PreviewDepthRange when it has none.
[[nodiscard]] ColorImage FramePicture(const RgbdFrame& frame);

// Draws `mesh` at `camera_T_model` over `image` (seen through `intrinsics`, the image's
// size): its silhouette tinted and outlined in `color`.
void DrawModel(ColorImage& image, const CameraIntrinsics& intrinsics, const Mesh& mesh, const Pose& camera_T_model,
               Rgb8 color);

}  // namespace touchtrack::app
