// A procedural toy duck like the second object tracked in the thesis (§4.2): an
// ellipsoidal body with a flat bottom, a round head forward and up, a flattened beak
// pointing forward and a small raised tail. Unlike the mug it has no rotational symmetry,
// which is what a tracker's second test object is for.
#pragma once

#include <string_view>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"

namespace touchtrack {

struct DuckParams {
  static constexpr std::string_view kStage = "sim.duck";

  float body_length_m = 0.100F;        // body ellipsoid along x (head and tail stick out beyond it)
  float body_width_m = 0.070F;         // body ellipsoid along y
  float body_height_m = 0.060F;        // from the flat bottom to the top of the body
  float bottom_cut_m = 0.006F;         // how much of the body ellipsoid is cut off below the floor
  float head_radius_m = 0.022F;        // the head is a sphere
  float head_forward_m = 0.028F;       // x of the head's centre (the body's centre is at x = 0)
  float head_centre_height_m = 0.063F; // z of the head's centre above the bottom
  float beak_length_m = 0.020F;        // how far the beak's tip sticks out beyond the head's front
  float beak_width_m = 0.018F;         // across the beak (y)
  float beak_thickness_m = 0.009F;     // top to bottom of the beak (z)
  float tail_length_m = 0.022F;        // from the tail's root on the body's back to its tip
  float tail_width_m = 0.026F;         // across the tail (y)
  float tail_thickness_m = 0.010F;     // of the flattened tail
  float tail_angle_deg = 35.0F;        // the tail points backwards, raised by this much above horizontal
  float blend_radius_m = 0.008F;       // smooth-union radius of the neck and the joints: larger is rounder
  float eye_radius_m = 0.0035F;        // dark eye patches on the head; 0 = no eyes
  int n_segments = 192;                // around the vertical axis: more is smoother and heavier
  int n_rings = 96;                    // from the top to the bottom
  int color_r = 230;                   // yellow body and head
  int color_g = 190;
  int color_b = 40;
  int beak_color_r = 240;              // orange beak
  int beak_color_g = 120;
  int beak_color_b = 20;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("body_length_m", body_length_m, ParamRange{0.01, 1.0}, "length of the body ellipsoid (x)");
    v("body_width_m", body_width_m, ParamRange{0.01, 1.0}, "width of the body ellipsoid (y)");
    v("body_height_m", body_height_m, ParamRange{0.01, 1.0}, "height of the body's top above the flat bottom");
    v("bottom_cut_m", bottom_cut_m, ParamRange{0.0, 1.0}, "body ellipsoid cut off below the floor: larger is a wider flat bottom");
    v("head_radius_m", head_radius_m, ParamRange{0.003, 0.5}, "radius of the spherical head");
    v("head_forward_m", head_forward_m, ParamRange{-1.0, 1.0}, "x of the head's centre (forward of the body's centre)");
    v("head_centre_height_m", head_centre_height_m, ParamRange{0.0, 1.0}, "z of the head's centre above the bottom");
    v("beak_length_m", beak_length_m, ParamRange{0.002, 0.5}, "how far the beak sticks out beyond the head");
    v("beak_width_m", beak_width_m, ParamRange{0.002, 0.5}, "width of the beak (y)");
    v("beak_thickness_m", beak_thickness_m, ParamRange{0.002, 0.5}, "thickness of the beak (z)");
    v("tail_length_m", tail_length_m, ParamRange{0.002, 0.5}, "length of the tail from its root on the back");
    v("tail_width_m", tail_width_m, ParamRange{0.002, 0.5}, "width of the tail (y)");
    v("tail_thickness_m", tail_thickness_m, ParamRange{0.002, 0.5}, "thickness of the flattened tail");
    v("tail_angle_deg", tail_angle_deg, ParamRange{0.0, 80.0}, "tail's rise above horizontal, pointing backwards");
    v("blend_radius_m", blend_radius_m, ParamRange{0.0, 0.1}, "smooth-union radius of the joints: rounder but less detailed");
    v("eye_radius_m", eye_radius_m, ParamRange{0.0, 0.05}, "radius of the dark eye patches (0 = none)");
    v("n_segments", n_segments, ParamRange{8, 2048}, "vertices around the vertical axis: smoother but heavier");
    v("n_rings", n_rings, ParamRange{4, 1024}, "bands from top to bottom: smoother but heavier");
    v("color_r", color_r, ParamRange{0, 255}, "red of the body's colour");
    v("color_g", color_g, ParamRange{0, 255}, "green of the body's colour");
    v("color_b", color_b, ParamRange{0, 255}, "blue of the body's colour");
    v("beak_color_r", beak_color_r, ParamRange{0, 255}, "red of the beak's colour");
    v("beak_color_g", beak_color_g, ParamRange{0, 255}, "green of the beak's colour");
    v("beak_color_b", beak_color_b, ParamRange{0, 255}, "blue of the beak's colour");
  }
};

// A closed, outward-wound triangle mesh in metres. Model frame: origin at the centre of the
// flat bottom (the duck rests on the plane z = 0), +z up, +x forward (the beak's direction),
// the duck mirror-symmetric about y = 0 and nothing else. Construction: one star-shaped
// surface seen from a centre in the neck, a UV sphere whose radius along each ray is
// the outermost crossing of a smooth union of the body, head, beak and tail, cut flat at
// z = 0; so it is one sphere topology, every edge shared by exactly two faces with no
// welding needed (concavities not visible from the centre, at the neck, are filled: the
// dip between the back and the raised tail becomes a flat wedge up to the tail's tip).
// Per-vertex normals are area-weighted face normals; colours: the beak orange, the eyes
// dark, the rest yellow. Throws Error when the dimensions do not make a duck (e.g. a head
// detached from the body).
[[nodiscard]] Mesh MakeDuck(const DuckParams& params = {});

}  // namespace touchtrack
