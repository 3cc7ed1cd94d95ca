// Scenarios that stress a tracker where the thesis' studies do not: fast motion, a hand
// passing in front of the object, the object leaving the view and coming back, clutter
// around it, and changing light. One object on a table in front of the camera, the world
// of the static scene (the table is z = 0, the camera looks at the table's origin).
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "touchtrack/core/params.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

enum class StressKind { kFastMotion, kHandOcclusion, kLeaveView, kClutter, kLighting };

// "stress-fast", "stress-occlusion", "stress-leave", "stress-clutter", "stress-lighting".
[[nodiscard]] std::string_view StressScenarioName(StressKind kind);
[[nodiscard]] const std::vector<StressKind>& AllStressKinds();

struct StressParams {
  static constexpr std::string_view kStage = "sim.stress";

  int n_frames = 300;
  float rate_hz = 30.0F;
  float distance_m = 0.9F;        // camera to the table's origin, along the ground
  float camera_height_m = 0.45F;  // above the table
  // stress-fast: the object slides on a figure of eight, spins and is lifted and tilted.
  float peak_speed_m_s = 0.8F;
  float peak_spin_rad_s = 4.0F;
  float lift_m = 0.15F;
  float tilt_deg = 45.0F;
  // stress-occlusion: a hand sweeps between the camera and the object.
  float occluded_share = 0.5F;    // of the object's image height above the palm's lower edge at its deepest
  float sweep_period_s = 3.0F;
  // stress-leave: the object slides out of the view, stays out, and comes back turned.
  float out_of_view_s = 1.5F;
  // stress-clutter: props on the table around the object.
  int n_clutter = 6;
  // stress-lighting: the light circles the scene and the sensor's gain drifts.
  float light_period_s = 6.0F;
  float lighting_gain_sigma = 0.25F;
  std::uint64_t seed = 1;         // clutter placement and sizes

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("n_frames", n_frames, ParamRange{1, 100000}, "frames to simulate");
    v("rate_hz", rate_hz, ParamRange{1.0, 240.0}, "frame rate");
    v("distance_m", distance_m, ParamRange{0.5, 3.0}, "camera to the table's origin along the ground");
    v("camera_height_m", camera_height_m, ParamRange{0.0, 2.0}, "camera above the table");
    v("peak_speed_m_s", peak_speed_m_s, ParamRange{0.0, 5.0}, "stress-fast: peak sliding speed");
    v("peak_spin_rad_s", peak_spin_rad_s, ParamRange{0.0, 20.0}, "stress-fast: peak spin about the vertical");
    v("lift_m", lift_m, ParamRange{0.0, 0.5}, "stress-fast: how high the object is lifted");
    v("tilt_deg", tilt_deg, ParamRange{0.0, 90.0}, "stress-fast: tilt while lifted");
    v("occluded_share", occluded_share, ParamRange{0.0, 1.0}, "stress-occlusion: share of the object the hand covers");
    v("sweep_period_s", sweep_period_s, ParamRange{0.5, 60.0}, "stress-occlusion: time of one sweep of the hand");
    v("out_of_view_s", out_of_view_s, ParamRange{0.0, 60.0}, "stress-leave: time the object spends out of view");
    v("n_clutter", n_clutter, ParamRange{0, 50}, "stress-clutter: props on the table");
    v("light_period_s", light_period_s, ParamRange{0.5, 600.0}, "stress-lighting: time the light takes to circle");
    v("lighting_gain_sigma", lighting_gain_sigma, ParamRange{0.0, 1.0}, "stress-lighting: size of the gain's drift");
    v("seed", seed, ParamRange{}, "seed of the clutter's placement and sizes");
  }
};

// One scene of `model` (its obj_id) under the stress of `kind`.
[[nodiscard]] std::unique_ptr<Scenario> MakeStressScenario(StressKind kind, ScenarioModel model,
                                                           const StressParams& params);

}  // namespace touchtrack
