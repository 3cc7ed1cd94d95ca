// A scripted gesture session (issue 7): one object on a table in front of the camera turns,
// tilts, is lifted and flipped on a script, with pauses between, so that the gestures of
// interpret/gestures.h can be checked against what was done: every scripted rotation step,
// tilt, flip and lift, once. The world of the static scene (the table is z = 0, the camera
// looks at the table's origin); the object's motion eases in and out of each movement.
//
// The script, from where the object stands (yaw_deg, its rotation axis vertical):
//   still → turn by turn_deg about its axis → still → turn back by turn_back_deg → still →
//   tilt sideways (to the camera's left) to tilt_deg about its bottom edge → hold → back upright → still →
//   lift by lift_m → hold → put down → still → flip onto its side (flip_deg) → hold →
//   back upright → still.
// With the defaults (GestureParams' 15° steps, tilt at 45° − 10°, flip at 90° − 10°, lift at
// 3 cm) the turn of 52° is three steps counter-clockwise and the turn back of 42° two steps
// clockwise, each with margin to the next step.
#pragma once
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/interpret/gestures.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

struct GestureScriptParams {
  static constexpr std::string_view kStage = "sim.gestures";
  float distance_m = 0.9F;        // camera to the table's origin, along the ground
  float camera_height_m = 0.45F;  // above the table
  float yaw_deg = -25.0F;         // the object's turn about the vertical at the start: the mug's handle (its +x)
                                  //   to the camera's right, in view while it turns (65°–117° from the camera)
  float turn_deg = 52.0F;         // the first turn, counter-clockwise seen from above
  float turn_back_deg = 42.0F;    // the turn back, clockwise
  float turn_speed_deg_s = 40.0F; // peak speed of the turns
  float tilt_deg = 50.0F;         // the tilt, sideways (to the camera's left, away from the handle) about the bottom edge
  float flip_deg = 90.0F;         // the flip, onto its side (the same way)
  float lift_m = 0.10F;           // how high it is lifted
  float move_s = 0.8F;            // time of each tilt, lift, put-down and return
  float flip_move_s = 0.5F;       // time of the flip and its return (quick: a flip is one movement)
  float hold_s = 1.0F;            // holding a tilt, a lift or a flip
  float still_s = 1.0F;           // still between gestures, and at the start (detection) and the end
  float rate_hz = 30.0F;
  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("distance_m", distance_m, ParamRange{0.5, 3.0}, "camera to the table's origin along the ground");
    v("camera_height_m", camera_height_m, ParamRange{0.0, 2.0}, "camera above the table");
    v("yaw_deg", yaw_deg, ParamRange{-360.0, 360.0}, "the object's turn about the vertical at the start");
    v("turn_deg", turn_deg, ParamRange{0.0, 360.0}, "the first turn about the object's axis, counter-clockwise");
    v("turn_back_deg", turn_back_deg, ParamRange{0.0, 360.0}, "the turn back, clockwise");
    v("turn_speed_deg_s", turn_speed_deg_s, ParamRange{1.0, 720.0}, "peak speed of the turns");
    v("tilt_deg", tilt_deg, ParamRange{0.0, 89.0}, "the tilt about the bottom edge");
    v("flip_deg", flip_deg, ParamRange{0.0, 180.0}, "the flip about the bottom edge (90: onto its side)");
    v("lift_m", lift_m, ParamRange{0.0, 1.0}, "how high the object is lifted");
    v("move_s", move_s, ParamRange{0.05, 10.0}, "time of each tilt, lift, put-down and return");
    v("flip_move_s", flip_move_s, ParamRange{0.05, 10.0}, "time of the flip and of its return");
    v("hold_s", hold_s, ParamRange{0.0, 60.0}, "time a tilt, lift or flip is held");
    v("still_s", still_s, ParamRange{0.0, 60.0}, "time still between gestures, at the start and at the end");
    v("rate_hz", rate_hz, ParamRange{1.0, 240.0}, "frame rate");
  }
};

// One gesture the script performs, with the time span in which the interpreter should report
// it (from the movement's start to its end plus the time it takes to settle).
struct ScriptedGesture {
  GestureType type = GestureType::kRotate;
  int direction = 0;  // rotate: +1 counter-clockwise seen from above, −1 clockwise
  double start_s = 0.0;
  double end_s = 0.0;
};

class GestureScriptScenario final : public Scenario {
 public:
  // `model`: its rotation axis is its z (a mug's), its bottom at its minimum z; steps of
  // `gestures.rotation_step_deg` make the expected rotate events.
  GestureScriptScenario(ScenarioModel model, const GestureScriptParams& params, const GestureParams& gestures = {});

  [[nodiscard]] std::string_view name() const override { return "gestures"; }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return models_; }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return scenes_; }
  void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const override;
  // gestures_gt.json: the scripted gestures (format: docs/formats.md).
  void WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const override;

  // What the script does, in order.
  [[nodiscard]] const std::vector<ScriptedGesture>& script() const { return script_; }
  // The table in the camera frame.
  [[nodiscard]] const GroundPlane& table() const { return table_; }
  [[nodiscard]] Pose CameraFromModel(double t_s) const;

 private:
  // The object's state along the script at one time.
  struct Placement {
    float yaw_rad = 0.0F;
    float lean_rad = 0.0F;  // about the bottom edge on the camera's right
    float height_m = 0.0F;
  };
  // A stretch of the script: from `from` to `to` over [start_s, end_s] (eased).
  struct Segment {
    double start_s = 0.0;
    double end_s = 0.0;
    Placement from;
    Placement to;
  };
  void AddSegment(double duration_s, const Placement& to);
  [[nodiscard]] Placement PlacementAt(double t_s) const;

  std::vector<ScenarioModel> models_;
  GestureScriptParams params_;
  std::vector<ScenarioScene> scenes_;
  std::vector<Segment> segments_;
  std::vector<ScriptedGesture> script_;
  Pose world_T_camera_;
  Pose camera_T_world_;
  GroundPlane table_;
  float model_bottom_m_ = 0.0F;
  float model_half_width_m_ = 0.0F;  // the bottom edge it tips over: this far to the side of its axis
};

// The `gestures` scenario of `touchtrack simulate` and `record --input sim://gestures`.
[[nodiscard]] std::unique_ptr<Scenario> MakeGestureScriptScenario(ScenarioModel model, const GestureScriptParams& params);

}  // namespace touchtrack
