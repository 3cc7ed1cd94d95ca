// Gestures from a tracked object's poses and touches (issue 7; the thesis' §1.1 and §4.5:
// the tasks of Corsten's studies): rotation steps about a chosen object axis (the cup as a
// volume knob: one event per rotation_step_deg), tilt (about 45°), flip (about 90°) and back
// upright, lift and put down (height above the ground plane), move (along the ground), point
// (the direction an object axis points in while the object is held up), and the touch events of touch/touch_events.h
// passed through. A gesture fires only once its condition has held for time_to_live_s, so
// brief accidental motion does not (iCons, thesis §2.6.8).
//
// One GestureInterpreter per object, fed every frame. Camera frame (OpenCV), metres; the
// up direction is the ground plane's normal, or, without a plane, the up axis as the
// object stood when first seen.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/zones.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/touch/touch_events.h"

namespace touchtrack {

struct GestureParams {
  static constexpr std::string_view kStage = "interpret";

  int rotation_axis = 2;            // model axis turned about (0 x, 1 y, 2 z): a mug's axis is z
  float rotation_step_deg = 15.0F;  // one rotate event per this much turn
  int up_axis = 2;                  // model axis pointing up when the object stands
  float tilt_deg = 45.0F;           // tilted: the up axis this far from vertical (less the tolerance)
  float flip_deg = 90.0F;           // flipped: this far
  float angle_tolerance_deg = 10.0F;  // tilt and flip fire this much short of their angle
  float angle_hysteresis_deg = 10.0F; // and end this much below where they fired
  float lift_height_m = 0.03F;      // lifted: the object's centre this far above where it stood
  float height_hysteresis_m = 0.01F;  // put down again below lift_height_m − this
  float move_distance_m = 0.05F;    // one move event per this much travel along the ground of the object standing
                                    //   (its up axis within angle_tolerance_deg of vertical)
  int point_axis = 0;               // model axis that points (0 x, 1 y, 2 z)
  float point_step_deg = 15.0F;     // a point event when that axis, lifted, turns this far from the last one
  float time_to_live_s = 0.25F;     // a condition must hold this long before its gesture fires
  float max_gap_s = 0.5F;           // an object unseen this long starts afresh (no burst on return)

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("rotation_axis", rotation_axis, ParamRange{0, 2}, "model axis of rotation steps: 0 x, 1 y, 2 z (a mug's axis)");
    v("rotation_step_deg", rotation_step_deg, ParamRange{1.0, 180.0}, "one rotate event per this much turn: smaller is finer");
    v("up_axis", up_axis, ParamRange{0, 2}, "model axis that points up when the object stands: 0 x, 1 y, 2 z");
    v("tilt_deg", tilt_deg, ParamRange{5.0, 85.0}, "tilt: the up axis this far from vertical (thesis §4.5: about 45°)");
    v("flip_deg", flip_deg, ParamRange{10.0, 180.0}, "flip: this far (thesis §4.5: about 90°)");
    v("angle_tolerance_deg", angle_tolerance_deg, ParamRange{0.0, 40.0}, "tilt and flip fire this much short of their angle");
    v("angle_hysteresis_deg", angle_hysteresis_deg, ParamRange{0.0, 40.0},
      "tilt and flip end this much below where they fired: larger is steadier");
    v("lift_height_m", lift_height_m, ParamRange{0.005, 1.0}, "lift: the centre this far above where the object stood");
    v("height_hysteresis_m", height_hysteresis_m, ParamRange{0.0, 0.5}, "put down below lift_height_m minus this");
    v("move_distance_m", move_distance_m, ParamRange{0.005, 5.0}, "a move event per this much travel of the standing object");
    v("point_axis", point_axis, ParamRange{0, 2}, "model axis that points: 0 x, 1 y, 2 z");
    v("point_step_deg", point_step_deg, ParamRange{1.0, 180.0}, "a point event when the lifted object's axis turns this far");
    v("time_to_live_s", time_to_live_s, ParamRange{0.0, 10.0},
      "a gesture's condition must hold this long before it fires: longer ignores more accidents, reacts later");
    v("max_gap_s", max_gap_s, ParamRange{0.0, 60.0}, "an object unseen this long starts afresh when it returns");
  }
};

enum class GestureType {
  kRotate,     // a rotation step: direction +1 counter-clockwise seen from the axis' tip, −1 clockwise;
               //   steps count from where the last one left the turn (turning back first takes up the part-step)
  kTilt,       // the up axis reached tilt_deg (from upright, or back from flipped)
  kFlip,       // the up axis reached flip_deg
  kUpright,    // back upright after a tilt or flip
  kLift,
  kPutDown,
  kMove,
  kPoint,
  kTouchDown,
  kTouchHold,
  kTouchUp,
};
// "rotate", "tilt", "flip", "upright", "lift", "put_down", "move", "point", "touch_down",
// "touch_hold", "touch_up"; Parse throws Error naming `field` for anything else.
[[nodiscard]] std::string_view GestureTypeName(GestureType type);
[[nodiscard]] GestureType ParseGestureType(std::string_view text, std::string_view field);

struct GestureEvent {
  GestureType type = GestureType::kRotate;
  double timestamp_s = 0.0;
  int direction = 0;           // rotate: +1 counter-clockwise seen from the axis' tip, −1 clockwise
  float angle_deg = 0.0F;      // rotate: the step; tilt, flip, upright: the up axis' angle from vertical
  float height_m = 0.0F;       // lift, put down: the centre above where the object stood
  Eigen::Vector3f vector_camera = Eigen::Vector3f::Zero();  // move: the step (m); point, tilt: unit direction
  int zone_id = kNoZone;       // touch events
  Eigen::Vector3f contact_model_m = Eigen::Vector3f::Zero();
  double duration_s = 0.0;     // touch events: since touch_down
};

// One frame of one object.
struct GestureInput {
  double timestamp_s = 0.0;
  std::optional<Pose> camera_T_model;          // none: not tracked this frame
  bool turn_ambiguous = false;                 // the tracker cannot see the turn about a symmetry axis
  bool pose_jumped = false;                    // the pose came from the detector or a turn re-check, or was corrected
                                               //   (TrackResult::jumped), not from
                                               //   following: its change since the last frame is not motion
  std::optional<Plane> ground_camera;          // the supporting plane, when known
  const std::vector<TouchEvent>* touch_events = nullptr;
};

class GestureInterpreter {
 public:
  // centre_model: the point whose height and travel count (the model's bounding-box centre).
  // Throws Error when a parameter is out of its range or flip_deg ≤ tilt_deg.
  GestureInterpreter(const GestureParams& params, const Eigen::Vector3f& centre_model);

  [[nodiscard]] std::vector<GestureEvent> Update(const GestureInput& input);

 private:
  // A condition that must hold for time_to_live_s: true once it has.
  struct Pending {
    std::optional<double> since_s;
    [[nodiscard]] bool Held(bool condition, double now_s, float ttl_s);
  };
  enum class Lean { kUpright, kTilted, kFlipped };

  void Start(const Pose& camera_T_model, const std::optional<Plane>& ground, double timestamp_s);
  void Rotation(const Pose& camera_T_model, bool count_turn, double now_s, std::vector<GestureEvent>& events);
  void Tilt(const Pose& camera_T_model, const std::optional<Plane>& ground, double now_s,
            std::vector<GestureEvent>& events);
  void Height(const Pose& camera_T_model, const std::optional<Plane>& ground, double now_s,
              std::vector<GestureEvent>& events);
  void Pointing(const Pose& camera_T_model, double now_s, std::vector<GestureEvent>& events);
  [[nodiscard]] Eigen::Vector3f Up(const std::optional<Plane>& ground) const;

  GestureParams params_;
  Eigen::Vector3f centre_model_;
  bool started_ = false;
  double last_seen_s_ = 0.0;
  Pose last_camera_T_model_ = Pose::Identity();
  Eigen::Vector3f rest_up_camera_ = Eigen::Vector3f::Zero();  // the up axis when first seen (no plane)
  double turn_rad_ = 0.0;           // accumulated turn about the rotation axis
  double turn_reference_rad_ = 0.0; // where the last rotate event left it
  Pending turn_pending_;
  Lean lean_ = Lean::kUpright;
  Lean lean_candidate_ = Lean::kUpright;
  Pending lean_pending_;
  bool lifted_ = false;
  Pending lift_pending_;
  Eigen::Vector3f rest_centre_camera_ = Eigen::Vector3f::Zero();  // where the standing object last stood
  Pending move_pending_;
  Eigen::Vector3f point_reference_camera_ = Eigen::Vector3f::Zero();
  Pending point_pending_;
};

}  // namespace touchtrack
