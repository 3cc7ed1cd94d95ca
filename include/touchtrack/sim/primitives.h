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

// A closed cylinder (a can, a bottle) of `radius_m` and `height_m` standing on z = 0,
// centred on the z axis: smooth sides of `n_segments` facets, flat caps, one colour.
// Throws Error for a size that is not positive or fewer than 3 segments.
[[nodiscard]] Mesh MakeCylinder(float radius_m, float height_m, Rgb8 color, int n_segments = 32);

}  // namespace touchtrack
