// Pictures of frames for a person to look at: false-colour depth and contact sheets.
// Visualisation lives here, in the app, never inside algorithm modules.
#pragma once

#include <vector>

#include "touchtrack/core/image.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack::app {

// Depth as colour: near red through yellow and green to far blue (a "jet"-like ramp over
// [near_m, far_m]); black where there is no measurement.
[[nodiscard]] ColorImage FalseColorDepth(const RgbdFrame& frame, float near_m, float far_m);

// Frames side by side at half size, one row per frame: colour (grey when the frame has
// none) on the left, false-colour depth on the right.
[[nodiscard]] ColorImage ContactSheet(const std::vector<RgbdFrame>& frames, float near_m, float far_m);

}  // namespace touchtrack::app
