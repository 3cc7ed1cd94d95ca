// The `touch-study` scenario: the thesis' chapter 5 set-up (§5.1–5.3). A mug stands on a
// table 1 m in front of the depth camera, its camera-facing side divided into 1, 2, 4 or 6
// touch zones (Table 5.1: together 10 cm around the mug × 8 cm along its axis). Simulated
// participants, each with their own finger radius, approach speed, hover height and way of
// reaching in from their side of the table, touch each zone a number of times in a random
// order and hold each touch; the mug may be nudged a little between touches. One BOP scene
// per (participant, condition), conditions ordered by a balanced 4×4 Latin square as in the
// thesis; each scene folder gets a touch_gt.json (io/touch_truth.h) with the ground truth.
//
// World frame (internal): the table is z = 0, the mug's base centre at the origin, the
// camera at (0, −distance_m, camera_height_m) looking at the mug's middle; the camera's left
// is −x.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/zones.h"
#include "touchtrack/io/touch_truth.h"
#include "touchtrack/sim/hand_model.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

// Table 5.1: the zones of every condition together cover this much of the mug.
inline constexpr float kStudyZonesWidth_m = 0.10F;   // arc length around the mug
inline constexpr float kStudyZonesHeight_m = 0.08F;  // along the mug's axis

// The thesis' zone layout for 1, 2, 4 or 6 zones on the side of the mug facing the camera:
// columns along the arc, rows along the height (1: 1×1 of 10 × 8 cm, 2: 2×1 of 5 × 8, 4: 2×2
// of 5 × 4, 6: 3×2 of 3.33 × 4), together centred on the azimuth facing_angle_rad (model
// frame, counter-clockwise about +z from +x, the handle's side) and on half the mug's
// height. Zones are numbered 1, 2, ... left to right, top to bottom as the camera sees
// them (left to right is increasing azimuth) and named "zone 1", ...; each is a cylinder
// sector about the mug's axis from the inner wall (outer radius − wall thickness) out to
// radial_margin_m beyond the outer surface. Throws Error for another count or a mug too
// small to carry 10 × 8 cm on half its circumference.
[[nodiscard]] ZoneSet MugStudyZones(int n_zones, const MugParams& mug, float facing_angle_rad,
                                    float radial_margin_m = 0.02F);

struct TouchStudyParams {
  static constexpr std::string_view kStage = "sim.touch_study";

  int n_participants = 16;            // the thesis had 16
  int touches_per_zone = 10;          // per zone and condition, in a random order
  float hold_s = 5.0F;                // each touch is held this long
  bool condition_1_zone = true;       // the conditions simulated (Table 5.1)
  bool condition_2_zones = true;
  bool condition_4_zones = true;
  bool condition_6_zones = true;
  float rate_hz = 30.0F;
  float pause_s = 1.0F;               // hand at rest between touches (the mug may be nudged then)
  float press_s = 0.3F;               // from the hover point down onto the surface
  float hover_s = 0.5F;               // the wait at the hover height, when a touch hovers
  float hover_probability = 0.5F;     // share of touches that wait at the hover height first
  float approach_speed_min_m_s = 0.25F;  // per participant, drawn between these
  float approach_speed_max_m_s = 0.6F;
  float finger_radius_min_m = 0.007F;    // per participant
  float finger_radius_max_m = 0.010F;
  float hover_height_min_m = 0.005F;     // per participant: fingertip surface above the mug when hovering
  float hover_height_max_m = 0.030F;
  float approach_elevation_min_deg = 30.0F;  // per participant: the finger's rise above the horizontal
  float approach_elevation_max_deg = 60.0F;
  float approach_swing_min_deg = 40.0F;      // per participant: the finger's turn from the surface normal
  float approach_swing_max_deg = 75.0F;      //   towards the participant (at most to their direction)
  float approach_jitter_deg = 8.0F;          // per touch, on elevation and swing
  float approach_reach_m = 0.08F;            // the last stretch to the hover point runs along the finger
  float left_side_share = 1.0F;   // participants sitting on the camera's left (the thesis' finger entered there)
  float rest_side_m = 0.30F;      // the resting hand's fingertip: this far to the participant's side of the mug
  float rest_height_m = 0.12F;    //   and this high above the table
  float distance_m = 1.0F;        // camera to mug along the table (the thesis: 1 m)
  float camera_height_m = 0.10F;  // camera above the table (the thesis' Kinect stood on it)
  float handle_side_deg = 90.0F;  // handle's azimuth from the camera-facing direction; + = camera's right
  float contact_spread = 0.6F;    // contacts fall in this central share of the zone's width and height
  float mug_move_probability = 0.3F;  // share of pauses in which the mug is nudged
  float mug_shift_m = 0.005F;     // a nudged mug is within this of its first place on the table
  float mug_turn_deg = 3.0F;      //   and turned at most this about its axis
  float min_mug_visible_share = 0.6F;  // the hand may hide at most the rest of the mug's camera-facing side
  float hand_clearance_m = 0.002F;     // the hand (but the fingertip) keeps this far off the mug and the table
  std::uint64_t seed = 1;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("n_participants", n_participants, ParamRange{1, 1000}, "simulated participants (thesis: 16): more scenes");
    v("touches_per_zone", touches_per_zone, ParamRange{1, 1000}, "touches of each zone per condition (thesis: 10)");
    v("hold_s", hold_s, ParamRange{0.05, 600.0}, "how long each touch is held (thesis: 5 s)");
    v("condition_1_zone", condition_1_zone, ParamRange{}, "simulate the 1-zone condition (10 × 8 cm)");
    v("condition_2_zones", condition_2_zones, ParamRange{}, "simulate the 2-zone condition (5 × 8 cm each)");
    v("condition_4_zones", condition_4_zones, ParamRange{}, "simulate the 4-zone condition (5 × 4 cm each)");
    v("condition_6_zones", condition_6_zones, ParamRange{}, "simulate the 6-zone condition (3.33 × 4 cm each)");
    v("rate_hz", rate_hz, ParamRange{1.0, 240.0}, "frame rate");
    v("pause_s", pause_s, ParamRange{0.0, 600.0}, "hand at rest between touches: longer scenes, more idle frames");
    v("press_s", press_s, ParamRange{0.0, 10.0}, "time from the hover point onto the surface");
    v("hover_s", hover_s, ParamRange{0.0, 60.0}, "wait at the hover height when a touch hovers");
    v("hover_probability", hover_probability, ParamRange{0.0, 1.0}, "share of touches that wait at the hover height");
    v("approach_speed_min_m_s", approach_speed_min_m_s, ParamRange{0.01, 5.0}, "slowest participant's hand speed");
    v("approach_speed_max_m_s", approach_speed_max_m_s, ParamRange{0.01, 5.0}, "fastest participant's hand speed");
    v("finger_radius_min_m", finger_radius_min_m, ParamRange{0.003, 0.02}, "thinnest participant's fingertip radius");
    v("finger_radius_max_m", finger_radius_max_m, ParamRange{0.003, 0.02}, "thickest participant's fingertip radius");
    v("hover_height_min_m", hover_height_min_m, ParamRange{0.001, 0.2}, "lowest participant hover height above the mug");
    v("hover_height_max_m", hover_height_max_m, ParamRange{0.001, 0.2}, "highest participant hover height above the mug");
    v("approach_elevation_min_deg", approach_elevation_min_deg, ParamRange{0.0, 80.0},
      "least rise of the finger above the horizontal: lower fingers occlude less, hit the table more");
    v("approach_elevation_max_deg", approach_elevation_max_deg, ParamRange{0.0, 80.0}, "most rise of the finger");
    v("approach_swing_min_deg", approach_swing_min_deg, ParamRange{0.0, 75.0},
      "least turn of the finger from the surface normal towards the participant: more crosses the mug's front");
    v("approach_swing_max_deg", approach_swing_max_deg, ParamRange{0.0, 75.0}, "most turn of the finger towards the side");
    v("approach_jitter_deg", approach_jitter_deg, ParamRange{0.0, 30.0}, "per-touch variation of elevation and swing");
    v("approach_reach_m", approach_reach_m, ParamRange{0.0, 0.5}, "last stretch of the approach run along the finger");
    v("left_side_share", left_side_share, ParamRange{0.0, 1.0}, "share of participants on the camera's left (else right)");
    v("rest_side_m", rest_side_m, ParamRange{0.1, 1.0}, "resting fingertip's distance to the participant's side");
    v("rest_height_m", rest_height_m, ParamRange{0.02, 0.5}, "resting fingertip's height above the table");
    v("distance_m", distance_m, ParamRange{0.4, 4.0}, "camera to mug along the table (thesis: 1 m)");
    v("camera_height_m", camera_height_m, ParamRange{0.0, 2.0}, "camera above the table");
    v("handle_side_deg", handle_side_deg, ParamRange{-180.0, 180.0},
      "handle's azimuth from the camera-facing side (+ right): must clear the zones");
    v("contact_spread", contact_spread, ParamRange{0.0, 0.95}, "central share of a zone where contacts fall: more is harder");
    v("mug_move_probability", mug_move_probability, ParamRange{0.0, 1.0}, "share of pauses in which the mug is nudged");
    v("mug_shift_m", mug_shift_m, ParamRange{0.0, 0.05}, "how far a nudged mug may be from its first place");
    v("mug_turn_deg", mug_turn_deg, ParamRange{0.0, 10.0}, "how far a nudged mug may be turned about its axis");
    v("min_mug_visible_share", min_mug_visible_share, ParamRange{0.0, 1.0},
      "share of the mug's camera-facing side the hand must leave visible: higher restricts approaches");
    v("hand_clearance_m", hand_clearance_m, ParamRange{0.0, 0.02}, "gap kept between the hand (not the fingertip) and mug or table");
    v("seed", seed, ParamRange{}, "seed of every draw: participants, zone orders, contacts, approaches, mug nudges");
  }
};

// What was drawn for one simulated participant.
struct TouchStudyParticipant {
  int participant = 1;             // 1, 2, ...
  bool on_left = true;             // sits on the camera's left (enters from −x)
  float finger_radius_m = 0.008F;
  float hover_height_m = 0.01F;
  float approach_speed_m_s = 0.4F;
  float approach_elevation_deg = 30.0F;
  float approach_swing_deg = 30.0F;
  std::vector<int> condition_order;  // zone counts in the order performed (Latin square row, enabled ones)
};

// The scenario, with the ground truth it writes. MakeTouchStudyScenario returns it as a
// Scenario; tests and tools may build it directly for Truth().
class TouchStudyScenario final : public Scenario {
 public:
  // Draws everything from params.seed and plans every scene. Throws Error for inconsistent
  // parameters (a min above its max, zones that do not fit the mug, a handle inside the
  // zones) or when no approach to some contact keeps the hand off the mug and the table
  // and the mug in view.
  TouchStudyScenario(const TouchStudyParams& params, const MugParams& mug, const HandParams& hand);
  ~TouchStudyScenario() override;
  TouchStudyScenario(const TouchStudyScenario&) = delete;  // frames point into its meshes
  TouchStudyScenario& operator=(const TouchStudyScenario&) = delete;

  [[nodiscard]] std::string_view name() const override { return "touch-study"; }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override;
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override;
  // objects: the mug (label 1) and the participant's hand (kHandLabel); planes: the table.
  void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const override;
  // Writes touch_gt.json (Truth(scene)) into the scene folder.
  void WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const override;

  [[nodiscard]] const std::vector<TouchStudyParticipant>& participants() const;
  [[nodiscard]] const TouchStudyParticipant& participant_of(std::size_t scene) const;
  [[nodiscard]] int n_zones_of(std::size_t scene) const;
  [[nodiscard]] const ZoneSet& zones_of(std::size_t scene) const;
  // The participant's hand (HandParams with their finger radius).
  [[nodiscard]] const HandParams& hand_of(std::size_t scene) const;
  // The model-frame azimuth of the side facing the camera (before any nudge of the mug).
  [[nodiscard]] float facing_angle_rad() const;

  // Ground truth of one frame, and of a whole scene (what touch_gt.json holds).
  [[nodiscard]] TouchTruthFrame TruthFrame(std::size_t scene, int frame_index) const;
  [[nodiscard]] TouchTruth Truth(std::size_t scene) const;

 private:
  struct Plan;
  std::unique_ptr<const Plan> plan_;
};

// The `touch-study` scenario (obj_id 1, the mug of `mug`; the hand of `hand` with each
// participant's finger radius).
[[nodiscard]] std::unique_ptr<Scenario> MakeTouchStudyScenario(const TouchStudyParams& params, const MugParams& mug,
                                                               const HandParams& hand);

// Distance from a model-frame point to the surface of the mug of `params` (its cup as a
// solid cylinder, its handle as the tube around its centre line), negative inside: how the
// scenario measures the fingertip's distance (fingertip_distance_m) and keeps the hand off
// the mug. Within 0.2 mm of MakeMug's tessellated surface outside the mug (default MugParams).
class MugDistanceField {
 public:
  explicit MugDistanceField(const MugParams& params);
  [[nodiscard]] float operator()(const Eigen::Vector3f& p_model) const;

 private:
  float radius_m_;
  float height_m_;
  float tube_radius_m_;
  std::vector<Eigen::Vector3f> handle_line_m_;  // the handle's centre line, a polyline
  AxisAlignedBox handle_box_m_;                  // around the handle's surface
};

}  // namespace touchtrack
