#include "touchtrack/interpret/gestures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr std::array<std::pair<GestureType, std::string_view>, 11> kGestureNames{{
    {GestureType::kRotate, "rotate"},
    {GestureType::kTilt, "tilt"},
    {GestureType::kFlip, "flip"},
    {GestureType::kUpright, "upright"},
    {GestureType::kLift, "lift"},
    {GestureType::kPutDown, "put_down"},
    {GestureType::kMove, "move"},
    {GestureType::kPoint, "point"},
    {GestureType::kTouchDown, "touch_down"},
    {GestureType::kTouchHold, "touch_hold"},
    {GestureType::kTouchUp, "touch_up"},
}};

Eigen::Vector3f Axis(int index) { return Eigen::Vector3f::Unit(index); }

float AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float cosine = std::clamp(a.normalized().dot(b.normalized()), -1.0F, 1.0F);
  return static_cast<float>(std::acos(static_cast<double>(cosine)) / kDegToRad);
}

// The turn about `axis_model` (unit) of the rotation model_R (swing–twist decomposition), in
// (−π, π].
double TwistRad(const Eigen::Matrix3f& rotation_model, const Eigen::Vector3f& axis_model) {
  const Eigen::Quaternionf q(rotation_model);
  double twist = 2.0 * std::atan2(static_cast<double>(q.vec().dot(axis_model)), static_cast<double>(q.w()));
  if (twist > std::numbers::pi) twist -= 2.0 * std::numbers::pi;
  if (twist <= -std::numbers::pi) twist += 2.0 * std::numbers::pi;
  return twist;
}

GestureType FromTouch(TouchEvent::Type type) {
  switch (type) {
    case TouchEvent::Type::kDown: return GestureType::kTouchDown;
    case TouchEvent::Type::kHold: return GestureType::kTouchHold;
    case TouchEvent::Type::kUp: return GestureType::kTouchUp;
  }
  return GestureType::kTouchUp;
}

}  // namespace

std::string_view GestureTypeName(GestureType type) {
  for (const auto& [t, name] : kGestureNames) {
    if (t == type) return name;
  }
  return "unknown";
}

GestureType ParseGestureType(std::string_view text, std::string_view field) {
  std::string known;
  for (const auto& [type, name] : kGestureNames) {
    if (name == text) return type;
    known += (known.empty() ? "" : ", ") + std::string(name);
  }
  throw Error(std::string(field) + ": '" + std::string(text) + "' is not a gesture; expected one of " + known);
}

bool GestureInterpreter::Pending::Held(bool condition, double now_s, float ttl_s) {
  if (!condition) {
    since_s.reset();
    return false;
  }
  if (!since_s) since_s = now_s;
  if (now_s - *since_s + 1e-9 < static_cast<double>(ttl_s)) return false;
  since_s.reset();
  return true;
}

GestureInterpreter::GestureInterpreter(const GestureParams& params, const Eigen::Vector3f& centre_model)
    : params_(params), centre_model_(centre_model) {
  CheckParamRanges(params_);
  if (params_.flip_deg <= params_.tilt_deg) {
    throw Error("interpret: flip_deg " + std::to_string(params_.flip_deg) + " is not above tilt_deg " +
                std::to_string(params_.tilt_deg) + "; expected a flip to turn further than a tilt");
  }
}

Eigen::Vector3f GestureInterpreter::Up(const std::optional<Plane>& ground) const {
  return ground ? ground->n_camera.normalized() : rest_up_camera_;
}

void GestureInterpreter::Start(const Pose& camera_T_model, const std::optional<Plane>& ground, double timestamp_s) {
  started_ = true;
  last_seen_s_ = timestamp_s;
  last_camera_T_model_ = camera_T_model;
  rest_up_camera_ = camera_T_model.linear() * Axis(params_.up_axis);
  rest_centre_camera_ = camera_T_model * centre_model_;
  turn_rad_ = 0.0;
  turn_reference_rad_ = 0.0;
  point_reference_camera_ = camera_T_model.linear() * Axis(params_.point_axis);
  const float angle_deg = AngleDeg(camera_T_model.linear() * Axis(params_.up_axis), Up(ground));
  lean_ = angle_deg >= params_.flip_deg - params_.angle_tolerance_deg   ? Lean::kFlipped
          : angle_deg >= params_.tilt_deg - params_.angle_tolerance_deg ? Lean::kTilted
                                                                        : Lean::kUpright;
  lean_candidate_ = lean_;
  lifted_ = false;
  for (Pending* p : {&turn_pending_, &lean_pending_, &lift_pending_, &move_pending_, &point_pending_}) p->since_s.reset();
}

std::vector<GestureEvent> GestureInterpreter::Update(const GestureInput& input) {
  std::vector<GestureEvent> events;
  const double now_s = input.timestamp_s;
  if (input.camera_T_model) {
    const Pose& pose = *input.camera_T_model;
    if (!started_ || now_s - last_seen_s_ > static_cast<double>(params_.max_gap_s)) {
      Start(pose, input.ground_camera, now_s);
    } else {
      // A jump corrects the poses before it too: the part-step turned since the last step
      // is not trusted.
      if (input.pose_jumped) turn_rad_ = turn_reference_rad_;
      Rotation(pose, !input.turn_ambiguous && !input.pose_jumped, now_s, events);
      Tilt(pose, input.ground_camera, now_s, events);
      Height(pose, input.ground_camera, now_s, events);
      if (lifted_) Pointing(pose, now_s, events);
      last_camera_T_model_ = pose;
      last_seen_s_ = now_s;
    }
  }
  if (input.touch_events != nullptr) {
    for (const TouchEvent& touch : *input.touch_events) {
      GestureEvent event;
      event.type = FromTouch(touch.type);
      event.timestamp_s = now_s;
      event.zone_id = touch.zone_id;
      event.contact_model_m = touch.contact_model_m;
      event.duration_s = touch.duration_s;
      events.push_back(event);
    }
  }
  return events;
}

void GestureInterpreter::Rotation(const Pose& camera_T_model, bool count_turn, double now_s,
                                  std::vector<GestureEvent>& events) {
  if (count_turn) {
    const Eigen::Matrix3f last_R_now = last_camera_T_model_.linear().transpose() * camera_T_model.linear();
    turn_rad_ += TwistRad(last_R_now, Axis(params_.rotation_axis));
  }
  const double step_rad = static_cast<double>(params_.rotation_step_deg) * kDegToRad;
  const double offset_rad = turn_rad_ - turn_reference_rad_;
  const auto steps = static_cast<int>(std::floor(std::abs(offset_rad) / step_rad + 1e-9));
  if (!turn_pending_.Held(steps >= 1, now_s, params_.time_to_live_s)) return;
  const int direction = offset_rad > 0.0 ? 1 : -1;
  for (int i = 0; i < steps; ++i) {
    GestureEvent event;
    event.type = GestureType::kRotate;
    event.timestamp_s = now_s;
    event.direction = direction;
    event.angle_deg = params_.rotation_step_deg;
    events.push_back(event);
  }
  turn_reference_rad_ += direction * steps * step_rad;
}

void GestureInterpreter::Tilt(const Pose& camera_T_model, const std::optional<Plane>& ground, double now_s,
                              std::vector<GestureEvent>& events) {
  const Eigen::Vector3f up = Up(ground);
  const Eigen::Vector3f object_up = camera_T_model.linear() * Axis(params_.up_axis);
  const float angle_deg = AngleDeg(object_up, up);
  const float flip_on = params_.flip_deg - params_.angle_tolerance_deg;
  const float tilt_on = params_.tilt_deg - params_.angle_tolerance_deg;
  Lean candidate = Lean::kUpright;
  if (angle_deg >= flip_on || (lean_ == Lean::kFlipped && angle_deg >= flip_on - params_.angle_hysteresis_deg)) {
    candidate = Lean::kFlipped;
  } else if (angle_deg >= tilt_on || (lean_ != Lean::kUpright && angle_deg >= tilt_on - params_.angle_hysteresis_deg)) {
    candidate = Lean::kTilted;
  }
  if (candidate != lean_candidate_) {
    lean_candidate_ = candidate;
    lean_pending_.since_s.reset();
  }
  if (!lean_pending_.Held(candidate != lean_, now_s, params_.time_to_live_s)) return;
  lean_ = candidate;
  GestureEvent event;
  event.type = candidate == Lean::kFlipped ? GestureType::kFlip : candidate == Lean::kTilted ? GestureType::kTilt
                                                                                              : GestureType::kUpright;
  event.timestamp_s = now_s;
  event.angle_deg = angle_deg;
  const Eigen::Vector3f lean_direction = object_up - object_up.dot(up) * up;  // towards where it leans
  if (lean_direction.norm() > 1e-6F) event.vector_camera = lean_direction.normalized();
  events.push_back(event);
}

void GestureInterpreter::Height(const Pose& camera_T_model, const std::optional<Plane>& ground, double now_s,
                                std::vector<GestureEvent>& events) {
  const Eigen::Vector3f up = Up(ground);
  const Eigen::Vector3f centre = camera_T_model * centre_model_;
  const Eigen::Vector3f offset = centre - rest_centre_camera_;
  const float height_m = offset.dot(up);
  const bool change = lifted_ ? height_m < params_.lift_height_m - params_.height_hysteresis_m
                              : height_m >= params_.lift_height_m;
  if (lift_pending_.Held(change, now_s, params_.time_to_live_s)) {
    lifted_ = !lifted_;
    GestureEvent event;
    event.type = lifted_ ? GestureType::kLift : GestureType::kPutDown;
    event.timestamp_s = now_s;
    event.height_m = height_m;
    events.push_back(event);
    if (!lifted_) rest_centre_camera_ = centre;  // it stands here now
    point_reference_camera_ = camera_T_model.linear() * Axis(params_.point_axis);  // pointing starts from the lift
    move_pending_.since_s.reset();
    point_pending_.since_s.reset();
    return;
  }
  // Moves: the object slid while it stands (a tilt or flip shifts its centre too, also while
  // it is on its way into one, before the tilt or flip has fired).
  const Eigen::Vector3f object_up = camera_T_model.linear() * Axis(params_.up_axis);
  const bool standing = lean_ == Lean::kUpright && AngleDeg(object_up, up) < params_.angle_tolerance_deg;
  if (lifted_ || !standing) {
    move_pending_.since_s.reset();
    return;
  }
  const Eigen::Vector3f along_ground = offset - height_m * up;
  const auto steps = static_cast<int>(std::floor(along_ground.norm() / params_.move_distance_m + 1e-6F));
  if (!move_pending_.Held(steps >= 1, now_s, params_.time_to_live_s)) return;
  const Eigen::Vector3f step_m = along_ground.normalized() * params_.move_distance_m;
  for (int i = 0; i < steps; ++i) {
    GestureEvent event;
    event.type = GestureType::kMove;
    event.timestamp_s = now_s;
    event.vector_camera = step_m;
    events.push_back(event);
  }
  rest_centre_camera_ += static_cast<float>(steps) * step_m;
}

void GestureInterpreter::Pointing(const Pose& camera_T_model, double now_s, std::vector<GestureEvent>& events) {
  const Eigen::Vector3f direction = camera_T_model.linear() * Axis(params_.point_axis);
  const bool turned = AngleDeg(direction, point_reference_camera_) >= params_.point_step_deg;
  if (!point_pending_.Held(turned, now_s, params_.time_to_live_s)) return;
  GestureEvent event;
  event.type = GestureType::kPoint;
  event.timestamp_s = now_s;
  event.vector_camera = direction.normalized();
  events.push_back(event);
  point_reference_camera_ = direction;
}

}  // namespace touchtrack
