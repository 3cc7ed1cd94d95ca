// Simple closed meshes for scene props: the track study's wagon, clutter boxes.
#pragma once

#include <Eigen/Core>

#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"

namespace touchtrack {

// A box of `size_m` (x, y, z), centred on the z axis with its bottom face at z = 0; flat
// shaded (each face its own 4 vertices and outward normal), one colour. Throws Error for
// a size that is not positive.
[[nodiscard]] Mesh MakeBox(const Eigen::Vector3f& size_m, Rgb8 color);

}  // namespace touchtrack
