// Synthetic scenes shared by the benchmarks, so that ours and the peers' run on the same data.
#pragma once

#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack::bench {

// A 640×480 Kinect-v1-like depth frame (mm, ~2 % dropouts) of a tabletop with four boxes,
// a floor and a wall, seen from 0.9 m above and 0.8 m in front of the table.
[[nodiscard]] RgbdFrame TabletopFrame();

}  // namespace touchtrack::bench
