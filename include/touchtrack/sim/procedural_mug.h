// A procedural mug like the one tracked in the thesis: a cylindrical cup with a handle,
// painted dark blue. Used by the simulator and as a model when no scan is at hand.
#pragma once

#include <string_view>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"

namespace touchtrack {

struct MugParams {
  static constexpr std::string_view kStage = "sim.mug";

  float outer_diameter_m = 0.080F;     // of the cup's outer wall
  float height_m = 0.095F;             // from the outer bottom to the rim
  float wall_thickness_m = 0.004F;     // side wall; the rim is an annulus this wide
  float bottom_thickness_m = 0.006F;   // from the outer bottom to the inner floor
  float handle_tube_radius_m = 0.006F; // radius of the handle's round cross-section
  float handle_height_m = 0.045F;      // between the centres of the handle's two joints with the wall
  float handle_reach_m = 0.030F;       // how far the handle sticks out beyond the outer wall
  float handle_centre_height_m = 0.050F;  // height of the handle's middle above the outer bottom
  int n_segments = 64;                 // around the cup: more is rounder and heavier
  int n_handle_segments = 32;          // along the handle
  int n_tube_segments = 16;            // around the handle's cross-section
  int color_r = 25;                    // dark blue, like the thesis' painted objects
  int color_g = 40;
  int color_b = 110;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("outer_diameter_m", outer_diameter_m, ParamRange{0.01, 1.0}, "outer diameter of the cup");
    v("height_m", height_m, ParamRange{0.01, 1.0}, "height from the outer bottom to the rim");
    v("wall_thickness_m", wall_thickness_m, ParamRange{0.0005, 0.1}, "side wall thickness (= rim width)");
    v("bottom_thickness_m", bottom_thickness_m, ParamRange{0.0005, 0.1}, "bottom thickness (outer bottom to inner floor)");
    v("handle_tube_radius_m", handle_tube_radius_m, ParamRange{0.001, 0.05}, "radius of the handle's round cross-section");
    v("handle_height_m", handle_height_m, ParamRange{0.005, 1.0}, "distance between the handle's joints with the wall");
    v("handle_reach_m", handle_reach_m, ParamRange{0.005, 0.5}, "how far the handle sticks out beyond the wall");
    v("handle_centre_height_m", handle_centre_height_m, ParamRange{0.0, 1.0}, "height of the handle's middle");
    v("n_segments", n_segments, ParamRange{8, 1024}, "segments around the cup: rounder but heavier");
    v("n_handle_segments", n_handle_segments, ParamRange{4, 512}, "segments along the handle");
    v("n_tube_segments", n_tube_segments, ParamRange{4, 256}, "segments around the handle's cross-section");
    v("color_r", color_r, ParamRange{0, 255}, "red of the mug's colour");
    v("color_g", color_g, ParamRange{0, 255}, "green of the mug's colour");
    v("color_b", color_b, ParamRange{0, 255}, "blue of the mug's colour");
  }
};

// A closed, outward-wound triangle mesh in metres. Model frame: origin at the centre of the
// outer bottom, +z up the mug's axis, the handle on +x. Parts: outer bottom, outer wall,
// rim, inner wall, inner floor (one closed surface), and the handle, a closed tube whose
// capped ends sit inside the wall (a union, not a boolean merge). Vertices are duplicated
// at sharp creases so that per-vertex normals stay sharp; welding them by position gives a
// surface where every edge has exactly two faces. Per-vertex colours are the mug's colour.
// Throws Error when the dimensions do not make a mug (e.g. a wall thicker than the radius).
[[nodiscard]] Mesh MakeMug(const MugParams& params = {});

}  // namespace touchtrack
