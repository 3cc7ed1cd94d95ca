// One object's tracker (../shared/design/ALGORITHMS.md §3, thesis §3.2.2 "Object
// Tracking"): a state machine around ICP and the detector.
//
//   detecting ──found──▶ tracking ──quality too low──▶ lost
//       ▲                   ▲                           │
//       │                   └──── found near the last pose (re-detect in a crop)
//       └──── after lost_frames_before_global frames lost: re-detect everywhere
//
// Tracking: the pose predicted at constant velocity, the template the model's samples seen
// from the view nearest the camera's direction (PreparedModel's per-view visibility, so the
// far side of a handle is not in it), point-to-plane ICP against the organised depth image
// (track/icp.h), occluders (a hand) excluded. Quality = share of the template points in
// view whose measured depth agrees with the model (ICP's inliers); below min_quality (or an RMS above max_rms_m) the
// object is lost.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/track/icp.h"

namespace touchtrack {

enum class TrackState {
  kDetecting,  // not found yet, or lost long enough: the detector searches the whole frame
  kTracking,   // the pose follows the object frame by frame
  kLost,       // tracking failed: the detector searches near the last pose
};
// "detecting", "tracking", "lost".
[[nodiscard]] std::string_view TrackStateName(TrackState state);

struct TrackerParams {
  static constexpr std::string_view kStage = "track.tracker";

  float min_quality = 0.45F;            // share of the template points in view with a measured partner
  float max_rms_m = 0.006F;             // point-to-plane RMS above this: lost
  bool predict = true;                  // constant-velocity prediction of the next pose
  float max_speed_m_per_s = 3.0F;       // faster predicted motion is not trusted (prediction dropped)
  float slide_margin_m = 0.03F;         // a tracked centre farther from the last than that speed allows + this: lost
  float max_acceleration_m_per_s2 = 20.0F;  // a tracked centre farther from the predicted one than this allows
  float prediction_margin_m = 0.01F;    //   over the time since + this: lost
  float max_angular_speed_rad_s = 3.0F; // the predicted turn rate is capped here; a faster turn is a correction
  float jump_margin_rad = 0.05F;        //   (a jump, not motion) when faster by more than this
  float centre_prior_weight = 20.0F;    // ICP holds the centre to the predicted one as this many point pairs would
  float min_velocity_information = 40.0F;  // the velocity is dropped along directions ICP saw less than this (pairs)
  float velocity_smoothing = 0.6F;      // share of the previous velocity kept when a new one is measured
  bool retrack_lost = true;             // while lost near the last pose, first try tracking from it
  int lost_frames_before_global = 5;    // frames of re-detection near the last pose before searching everywhere
  float near_radius_ratio = 1.5F;       // the crop for re-detection near the last pose: this × diameter around it
  float near_turn_margin_deg = 30.0F;   //   and its instances turned from the last pose by at most max_angular_speed_rad_s
                                        //   × the time since + this rank first
  int detect_interval_frames = 1;       // while detecting, run the detector every this many frames
  int recheck_interval_frames = 10;     // while tracking, try turns about the model's z axis this often (0: never)
  float recheck_step_deg = 30.0F;       //   in these steps (a mug's handle: the turn depth sees only with it)
  float recheck_min_gain = 0.06F;       //   and take the best turn when its quality is higher by this
  float recheck_min_gain_detected = 0.03F;  //   or by this right after a detection
  float recheck_max_tip_deg = 10.0F;    //   among turns whose ICP kept the z axis within this
  float turn_visible_share = 0.03F;     // the turn about z is visible from a view when this share of what it sees,
  float turn_off_surface_ratio = 0.02F; //   turned by a recheck step, lies this × diameter off the surface

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("min_quality", min_quality, ParamRange{0.0, 1.0},
      "share of the visible template that must find measured partners, else the object is lost");
    v("max_rms_m", max_rms_m, ParamRange{0.0001, 0.1}, "point-to-plane RMS above this: the object is lost");
    v("predict", predict, ParamRange{}, "predict the next pose at constant velocity");
    v("max_speed_m_per_s", max_speed_m_per_s, ParamRange{0.0, 100.0},
      "a predicted speed above this is not trusted (the last pose is used)");
    v("slide_margin_m", slide_margin_m, ParamRange{0.0, 10.0},
      "a tracked pose whose centre lies farther from the last than max_speed_m_per_s × the time since + this is "
      "lost: ICP slid along a surface it fits (a hand, the table), the object did not move so fast");
    v("max_acceleration_m_per_s2", max_acceleration_m_per_s2, ParamRange{0.0, 1000.0},
      "while the motion is predicted, a tracked pose whose centre lies farther from the predicted one than this "
      "acceleration allows over the time since (½·a·t²), + prediction_margin_m, is lost: ICP jumped into the "
      "support or the table, the object did not change its speed so fast");
    v("prediction_margin_m", prediction_margin_m, ParamRange{0.0, 10.0},
      "the margin of that test, for the prediction's own error (its velocity is smoothed over frames)");
    v("max_angular_speed_rad_s", max_angular_speed_rad_s, ParamRange{0.0, 100.0},
      "the predicted turn rate is capped at this (a hand turns an object at a few rad/s); a faster turn from frame "
      "to frame is ICP correcting the pose, not motion");
    v("jump_margin_rad", jump_margin_rad, ParamRange{0.0, 3.15},
      "a frame-to-frame turn counts as a jump when it exceeds max_angular_speed_rad_s by more than this");
    v("centre_prior_weight", centre_prior_weight, ParamRange{0.0, 1e6},
      "ICP's pull of the model's centre toward the predicted one, counted in point pairs (a pair's residual along "
      "every direction): a direction the depth hardly constrains (a mug seen from its side low down slides along its "
      "axis at no cost) stays where the motion says, one it constrains does not feel it (0: none)");
    v("min_velocity_information", min_velocity_information, ParamRange{0.0, 1e6},
      "the velocity keeps no part along a direction the depth constrained less than this (ICP's information, in "
      "point pairs along it): there the pose is the prior's, and a velocity would carry itself on (0: keep all)");
    v("velocity_smoothing", velocity_smoothing, ParamRange{0.0, 0.99},
      "share of the previous velocity kept when a new one is measured: higher is steadier, lags more");
    v("retrack_lost", retrack_lost, ParamRange{},
      "from the frame after a loss, first try a tracking step from the last pose, then re-detection near it");
    v("lost_frames_before_global", lost_frames_before_global, ParamRange{0, 100000},
      "frames of re-detection near the last pose before the detector searches the whole frame");
    v("near_radius_ratio", near_radius_ratio, ParamRange{0.1, 100.0},
      "radius of the crop for re-detection near the last pose, × the model's diameter");
    v("near_turn_margin_deg", near_turn_margin_deg, ParamRange{0.0, 180.0},
      "re-detection near the last pose prefers instances turned from it by at most max_angular_speed_rad_s × the time "
      "since it + this (an object hidden for a moment has not turned over; 180: no preference)");
    v("recheck_interval_frames", recheck_interval_frames, ParamRange{0, 100000},
      "while tracking, every this many frames, test turns about the model's z axis (0: never)");
    v("recheck_step_deg", recheck_step_deg, ParamRange{1.0, 180.0}, "step of those turns");
    v("recheck_min_gain", recheck_min_gain, ParamRange{0.0, 1.0},
      "while tracking, a turn replaces the pose when its quality is higher by this (with a hand beside the object, "
      "a turn a centimetre off can score a few hundredths higher)");
    v("recheck_min_gain_detected", recheck_min_gain_detected, ParamRange{0.0, 1.0},
      "right after a detection, when its turn about the z axis is least certain, a turn replaces it when its "
      "quality is higher by this");
    v("recheck_max_tip_deg", recheck_max_tip_deg, ParamRange{0.0, 180.0},
      "a tested turn counts only when its ICP kept the model's z axis within this of where it was");
    v("turn_visible_share", turn_visible_share, ParamRange{0.0, 1.0},
      "the turn about z counts as visible (not ambiguous) from a view when this share of its samples leaves the "
      "surface turned by a recheck step");
    v("turn_off_surface_ratio", turn_off_surface_ratio, ParamRange{0.0, 1.0},
      "off the surface: this far from it, × the model's diameter");
    v("detect_interval_frames", detect_interval_frames, ParamRange{1, 100000},
      "while not tracking, run the detector every this many frames (it costs tens of ms)");
  }
};

struct TrackResult {
  TrackState state = TrackState::kDetecting;  // after this frame
  bool valid = false;                          // camera_T_model holds this frame's pose
  Pose camera_T_model = Pose::Identity();
  float quality = 0.0F;       // share of the template points in view with a measured partner
  float rms_m = 0.0F;         // point-to-plane RMS of the last ICP iteration
  int n_correspondences = 0;
  int n_occluded = 0;         // template points behind an occluder (a hand)
  int icp_iterations = 0;
  Eigen::Matrix3f translation_information = Eigen::Matrix3f::Zero();  // ICP's JᵀWJ for the translation (pairs' worth)
  bool detected = false;      // the pose came from the detector this frame
  bool ambiguous = false;     // depth cannot see the turn about the model's z axis from here (a mug's handle hidden)
  bool turned = false;        // the turn test replaced the pose this frame
  bool jumped = false;        // the pose was corrected, not followed: the frame after a detection or a turn test,
                              //   or a turn faster than max_angular_speed_rad_s allows
  float detect_score = 0.0F;  // its score, when detected
  double time_s = 0.0;        // this object's work in this frame
};

// What the pipeline needs of a tracker: ours (ObjectTracker) or the thesis' baseline
// (ThesisTracker, track/thesis_tracker.h).
class Tracker {
 public:
  virtual ~Tracker() = default;
  // Follows the object into `frame`. `ground_camera`: the supporting plane, for detection
  // (none: the detector fits one when its parameters say so).
  [[nodiscard]] virtual TrackResult Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) = 0;
  // Starts tracking from a known pose (skips detection), as at frame `timestamp_s`.
  virtual void Start(const Pose& camera_T_model, double timestamp_s) = 0;
  [[nodiscard]] virtual TrackState state() const = 0;
};

class ObjectTracker final : public Tracker {
 public:
  // `model` is referenced and must outlive the tracker.
  ObjectTracker(const PreparedModel& model, const TrackerParams& params, const IcpParams& icp,
                const DetectParams& detect);

  [[nodiscard]] TrackResult Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) override;
  void Start(const Pose& camera_T_model, double timestamp_s) override;
  [[nodiscard]] TrackState state() const override { return state_; }

 private:
  [[nodiscard]] TrackResult Follow(const RgbdFrame& frame);
  [[nodiscard]] TrackResult FollowFrom(const RgbdFrame& frame, const Pose& camera_T_model_start);
  void RecheckTurn(const RgbdFrame& frame, TrackResult& result);
  [[nodiscard]] bool TurnVisible(std::size_t view);
  [[nodiscard]] std::optional<DetectInstance> Find(const RgbdFrame& frame, const std::optional<Plane>& ground_camera);
  [[nodiscard]] Pose Predicted(double timestamp_s) const;
  [[nodiscard]] DetectPrior TurnPrior(double timestamp_s) const;

  const PreparedModel* model_;
  TrackerParams params_;
  IcpParams icp_;
  Detector detector_;
  TrackState state_ = TrackState::kDetecting;
  Pose last_camera_T_model_ = Pose::Identity();
  double last_timestamp_s_ = 0.0;
  Eigen::Vector3f velocity_m_per_s_ = Eigen::Vector3f::Zero();  // of the model's centre, camera frame
  Eigen::Vector3f angular_velocity_ = Eigen::Vector3f::Zero();  // rad/s, camera frame, about the centre
  bool has_velocity_ = false;
  bool seen_ = false;  // a pose has been tracked (or given): the last one bounds the turn since
  int frames_lost_ = 0;
  int frames_since_detect_ = 0;
  int frames_since_recheck_ = 0;
  std::vector<std::uint32_t> template_subset_;  // the view's samples, reused from frame to frame
  bool last_pose_jumped_ = false;  // the last frame's pose came from the detector or a turn test
  std::vector<std::int8_t> turn_visible_;  // per view of the model: 1 the turn about z is visible, 0 not, −1 not yet known
};

}  // namespace touchtrack
