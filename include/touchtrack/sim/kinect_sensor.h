// The Kinect v1 sensor model (../shared/design/ALGORITHMS.md §1): turns an ideal rendered
// view into the depth and colour a structured-light camera would report. Every effect is
// switchable and seeded; KinectSensorParams::Ideal() turns them all off.
#pragma once

#include <cstdint>
#include <string_view>

#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {

struct KinectSensorParams {
  static constexpr std::string_view kStage = "sim.kinect";

  std::uint64_t seed = 1;  // every random draw of a frame comes from (seed, frame_index)

  // Depth from disparity z = b f / d, d quantised to 1/8 px: the step grows as z².
  bool quantise_disparity = true;
  float baseline_m = 0.075F;             // IR projector to IR camera, along +x
  float ir_focal_px = 580.0F;            // the IR camera's focal length
  float disparity_step_px = 0.125F;      // 1/8 pixel sub-pixel disparity

  // Axial noise σ_z = a + b (z − z0)² (Nguyen et al. 2012), Gaussian, in metres.
  bool axial_noise = true;
  float axial_sigma_a_m = 0.0012F;
  float axial_sigma_b_per_m = 0.0019F;
  float axial_sigma_z0_m = 0.4F;

  // Lateral noise: each pixel reports the depth of a neighbour displaced by N(0, σ) px.
  bool lateral_noise = true;
  float lateral_sigma_px = 0.8F;

  // Range: nothing reported outside [min_range_m, max_range_m].
  bool range_limits = true;
  float min_range_m = 0.5F;
  float max_range_m = 4.0F;

  // Grazing incidence: no depth where the surface normal is more than this from the ray.
  bool grazing_dropout = true;
  float max_incidence_deg = 78.0F;

  // IR shadow: no depth where the projector (offset by baseline_m along +x) cannot see the point.
  bool ir_shadow = true;

  // Boundary bleeding (§2.3, Fig. 3.11): foreground depth spreads this many pixels into the
  // background across depth edges larger than bleed_min_jump_m.
  bool boundary_bleeding = true;
  int bleed_px = 2;
  float bleed_min_jump_m = 0.03F;

  // Colour: Gaussian noise per channel, and a global gain (lighting change) per frame.
  bool color_noise = true;
  float color_sigma = 3.0F;       // in 0–255 units
  bool lighting_change = false;   // when on, the gain varies smoothly over frames (LightingGain)
  float lighting_gain_sigma = 0.1F;

  float depth_unit_m = 0.001F;  // the output's uint16 unit (Kinect drivers report mm)

  [[nodiscard]] static KinectSensorParams Ideal();  // every effect off (range limits too)

  template <class Visitor>
  void VisitFields(Visitor& v);  // defined below the struct
};

// Applies the sensor model to `camera_view`. `projector_view` is the same scene rendered
// from the projector (the camera moved by +baseline_m along x, same intrinsics), used for
// the IR shadow; it may be null when ir_shadow is off. Deterministic in (params.seed,
// frame_index). Throws Error when a view's size does not match the intrinsics, or when
// ir_shadow is on and projector_view is null or of another size.
[[nodiscard]] RgbdFrame SimulateKinect(const RenderedView& camera_view, const RenderedView* projector_view,
                                       const CameraIntrinsics& intrinsics, std::int64_t frame_index,
                                       double timestamp_s, const KinectSensorParams& params);

// The same, into `frame`, reusing its buffers (the frame loop's form: no allocation after
// the first call at a size). Scratch buffers are kept per thread across calls; the output
// depends only on the arguments.
void SimulateKinectInto(const RenderedView& camera_view, const RenderedView* projector_view,
                        const CameraIntrinsics& intrinsics, std::int64_t frame_index, double timestamp_s,
                        const KinectSensorParams& params, RgbdFrame& frame);

// The pose of the projector's view relative to the camera: projector_T_camera, a pure
// translation by (−baseline_m, 0, 0) (the projector sits at +baseline_m along the camera's x).
[[nodiscard]] Pose ProjectorFromCamera(const KinectSensorParams& params);

// The colour gain of frame `frame_index`: 1 when lighting_change is off, else
// 1 + lighting_gain_sigma × (sin(2π f / 150 + φ1) + sin(2π f / 41 + φ2)) clamped to
// [0.3, 2], with phases φ1, φ2 drawn from the seed only (so the gain is smooth in f; the
// two sines have unit variance together over the frames).
[[nodiscard]] float LightingGain(const KinectSensorParams& params, std::int64_t frame_index);

template <class Visitor>
void KinectSensorParams::VisitFields(Visitor& v) {
  v("seed", seed, ParamRange{}, "seed of every random draw (with the frame index)");
  v("quantise_disparity", quantise_disparity, ParamRange{}, "quantise disparity: depth step grows as z²");
  v("baseline_m", baseline_m, ParamRange{0.01, 0.5}, "projector to IR camera distance");
  v("ir_focal_px", ir_focal_px, ParamRange{100.0, 2000.0}, "IR camera focal length for disparity");
  v("disparity_step_px", disparity_step_px, ParamRange{0.01, 1.0}, "disparity quantum");
  v("axial_noise", axial_noise, ParamRange{}, "Gaussian depth noise σ = a + b (z − z0)²");
  v("axial_sigma_a_m", axial_sigma_a_m, ParamRange{0.0, 0.1}, "constant part of σ_z");
  v("axial_sigma_b_per_m", axial_sigma_b_per_m, ParamRange{0.0, 0.1}, "quadratic part of σ_z");
  v("axial_sigma_z0_m", axial_sigma_z0_m, ParamRange{0.0, 5.0}, "depth where σ_z is smallest");
  v("lateral_noise", lateral_noise, ParamRange{}, "pixels report a randomly displaced neighbour's depth");
  v("lateral_sigma_px", lateral_sigma_px, ParamRange{0.0, 5.0}, "σ of that displacement");
  v("range_limits", range_limits, ParamRange{}, "no depth outside [min_range_m, max_range_m]");
  v("min_range_m", min_range_m, ParamRange{0.0, 10.0}, "nearest reported depth");
  v("max_range_m", max_range_m, ParamRange{0.1, 20.0}, "farthest reported depth");
  v("grazing_dropout", grazing_dropout, ParamRange{}, "no depth at grazing incidence");
  v("max_incidence_deg", max_incidence_deg, ParamRange{0.0, 90.0}, "largest angle between normal and ray with depth");
  v("ir_shadow", ir_shadow, ParamRange{}, "no depth where the projector cannot see");
  v("boundary_bleeding", boundary_bleeding, ParamRange{}, "foreground depth bleeds into the background at edges");
  v("bleed_px", bleed_px, ParamRange{0, 8}, "how far it bleeds");
  v("bleed_min_jump_m", bleed_min_jump_m, ParamRange{0.0, 1.0}, "depth edges smaller than this do not bleed");
  v("color_noise", color_noise, ParamRange{}, "Gaussian noise on colour");
  v("color_sigma", color_sigma, ParamRange{0.0, 64.0}, "σ of the colour noise, 0–255 units");
  v("lighting_change", lighting_change, ParamRange{}, "a slowly varying global brightness gain over frames");
  v("lighting_gain_sigma", lighting_gain_sigma, ParamRange{0.0, 1.0}, "size of that gain's variation");
  v("depth_unit_m", depth_unit_m, ParamRange{1e-5, 0.01}, "metres per unit of the output depth");
}

}  // namespace touchtrack
