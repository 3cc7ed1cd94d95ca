// The touch study (thesis §5.1–5.3). Everything is drawn and planned in the constructor:
// per participant a hand, a rest pose and approach habits; per (participant, condition) a
// shuffled list of zones and, per touch, a contact point, an approach that keeps the hand
// off the mug and the table and leaves the mug and the fingertip in view (rejection
// sampling with cheap analytic checks), and the frame counts of its phases. Frame() and
// TruthFrame() then only look the trial up and interpolate.
//
// A trial, in frames: pause (hand at rest at the participant's side; the mug may be nudged),
// approach (a quadratic Bézier from rest to the hover point whose last stretch runs along
// the finger), hover (optional wait with the fingertip's surface hover_height above the
// contact), press (straight in along the surface normal), hold (touching), retreat (back
// along the finger, then to rest). After the last trial the hand rests for one more pause.
#include "touchtrack/sim/touch_study.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "sim/shape_checks.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/split_mix.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kRadPerDeg = kPi / 180.0F;
constexpr int kMaxAttempts = 60;             // approach draws per touch before giving up
constexpr float kMaxElevationDeg = 80.0F;    // failed draws relax towards this elevation
constexpr float kSwingRelax = 0.7F;          //   and towards this much less turn
constexpr float kMaxRollTowardsCamera = 1.5F; // the back of the hand's hint: up + this × towards the camera
constexpr float kMaxSwingDeg = 75.0F;
constexpr int kPathChecks = 8;               // poses checked along the approach and along the retreat
constexpr float kCapsuleStep_m = 0.003F;     // capsule axes are checked against the mug at this spacing
constexpr float kContactTolerance_m = 1e-4F; // the touching fingertip may overlap the mug by this (round-off)
constexpr std::array<int, 4> kConditions = {1, 2, 4, 6};  // zone counts, in Latin-square index order

std::string Text(double value) { return sim_detail::NumberText(value); }
void Check(bool ok, const std::string& what) { sim_detail::Require(ok, TouchStudyParams::kStage, what); }

// ---- Randomness: SplitMix64 streams keyed on (seed, what), so one draw never shifts another's.
constexpr std::uint64_t kGolden = kSplitMixGamma;
std::uint64_t StreamKey(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return Mix64(Mix64(seed ^ 0x70C4707C4707C470ULL) ^ Mix64(a * kGolden + b));
}

class Random {
 public:
  explicit Random(std::uint64_t key) : state_(key) {}
  std::uint64_t Next() {
    state_ += kGolden;
    return Mix64(state_);
  }
  float Unit() { return static_cast<float>(static_cast<double>(Next() >> 11U) * (1.0 / 9007199254740992.0)); }  // [0, 1)
  float Uniform(float lo, float hi) { return lo + (hi - lo) * Unit(); }
  float Symmetric(float half_width) { return half_width * (2.0F * Unit() - 1.0F); }
  bool Chance(float probability) { return Unit() < probability; }
  std::size_t Below(std::size_t n) { return static_cast<std::size_t>(Next() % static_cast<std::uint64_t>(n)); }
  template <class T>
  void Shuffle(std::vector<T>& items) {
    for (std::size_t i = items.size(); i > 1; --i) std::swap(items[i - 1], items[Below(i)]);
  }

 private:
  std::uint64_t state_;
};

// ---- Geometry helpers.
float SmoothStep(float u) {
  u = std::clamp(u, 0.0F, 1.0F);
  return u * u * (3.0F - 2.0F * u);
}

Eigen::Vector3f Bezier(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2, float s) {
  return (1.0F - s) * (1.0F - s) * p0 + 2.0F * s * (1.0F - s) * p1 + s * s * p2;
}

float BezierLength(const Eigen::Vector3f& p0, const Eigen::Vector3f& p1, const Eigen::Vector3f& p2) {
  float length = 0.0F;
  Eigen::Vector3f previous = p0;
  for (int i = 1; i <= 16; ++i) {
    const Eigen::Vector3f next = Bezier(p0, p1, p2, static_cast<float>(i) / 16.0F);
    length += (next - previous).norm();
    previous = next;
  }
  return length;
}

Pose MakePose(const Eigen::Quaternionf& rotation, const Eigen::Vector3f& translation) {
  Pose pose = Pose::Identity();
  pose.linear() = rotation.toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

Pose Interpolate(const Pose& a, const Pose& b, float s) {
  const Eigen::Quaternionf qa(a.linear());
  const Eigen::Quaternionf qb(b.linear());
  return MakePose(qa.slerp(s, qb), (1.0F - s) * a.translation() + s * b.translation());
}

// Squared distance between the segments p1–q1 and p2–q2 (Ericson, Real-Time Collision
// Detection, §5.1.9).
float SegmentSegmentDistanceSq(const Eigen::Vector3f& p1, const Eigen::Vector3f& q1, const Eigen::Vector3f& p2,
                               const Eigen::Vector3f& q2) {
  const Eigen::Vector3f d1 = q1 - p1;
  const Eigen::Vector3f d2 = q2 - p2;
  const Eigen::Vector3f r = p1 - p2;
  const float a = d1.squaredNorm();
  const float e = d2.squaredNorm();
  const float f = d2.dot(r);
  constexpr float kEpsilon = 1e-12F;
  float s = 0.0F;
  float t = 0.0F;
  if (a <= kEpsilon && e <= kEpsilon) return r.squaredNorm();
  if (a <= kEpsilon) {
    t = std::clamp(f / e, 0.0F, 1.0F);
  } else {
    const float c = d1.dot(r);
    if (e <= kEpsilon) {
      s = std::clamp(-c / a, 0.0F, 1.0F);
    } else {
      const float b = d1.dot(d2);
      const float denominator = a * e - b * b;
      s = denominator > kEpsilon ? std::clamp((b * f - c * e) / denominator, 0.0F, 1.0F) : 0.0F;
      t = (b * s + f) / e;
      if (t < 0.0F) {
        t = 0.0F;
        s = std::clamp(-c / a, 0.0F, 1.0F);
      } else if (t > 1.0F) {
        t = 1.0F;
        s = std::clamp((b - c) / a, 0.0F, 1.0F);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

float PointSegmentDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const Eigen::Vector3f ab = b - a;
  const float length_sq = ab.squaredNorm();
  const float t = length_sq > 0.0F ? std::clamp((p - a).dot(ab) / length_sq, 0.0F, 1.0F) : 0.0F;
  return (p - (a + t * ab)).norm();
}

float BoxDistance(const AxisAlignedBox& box, const Eigen::Vector3f& p) {
  const Eigen::Vector3f outside = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0F);
  return outside.norm();
}

std::vector<Capsule> Transformed(const std::vector<Capsule>& capsules, const Pose& frame_T_hand) {
  std::vector<Capsule> out = capsules;
  for (Capsule& capsule : out) {
    capsule.a_m = frame_T_hand * capsule.a_m;
    capsule.b_m = frame_T_hand * capsule.b_m;
  }
  return out;
}

// Least distance between the capsule's surface and the mug (sampled along the axis).
float CapsuleMugDistance(const Capsule& capsule, const MugDistanceField& mug) {
  const float length = (capsule.b_m - capsule.a_m).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(length / kCapsuleStep_m)));
  float best = std::numeric_limits<float>::infinity();
  for (int i = 0; i <= n; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(n);
    best = std::min(best, mug((1.0F - t) * capsule.a_m + t * capsule.b_m) - capsule.radius_m);
  }
  return best;
}

// ---- Zone layouts (Table 5.1).
struct Layout {
  int n_columns;
  int n_rows;
};

Layout LayoutFor(int n_zones) {
  switch (n_zones) {
    case 1: return {1, 1};
    case 2: return {2, 1};
    case 4: return {2, 2};
    case 6: return {3, 2};
    default: break;
  }
  throw Error(std::string(TouchStudyParams::kStage) + ": " + std::to_string(n_zones) +
              " zones is not a layout of the thesis; expected 1, 2, 4 or 6");
}

int ConditionIndex(int n_zones) {
  for (std::size_t i = 0; i < kConditions.size(); ++i) {
    if (kConditions[i] == n_zones) return static_cast<int>(i);
  }
  return -1;
}

// Row r of a balanced (Williams) 4×4 Latin square: each condition once per row and per
// column, and each ordered pair of neighbours once.
std::array<int, 4> LatinSquareRow(int row) {
  constexpr std::array<int, 4> kFirst = {0, 1, 3, 2};
  std::array<int, 4> out{};
  for (std::size_t j = 0; j < 4; ++j) out[j] = (kFirst[j] + row) % 4;
  return out;
}

void CheckParams(const TouchStudyParams& p) {
  const auto check_range = [](float min_value, float max_value, const char* min_name, const char* max_name) {
    Check(min_value <= max_value, std::string(min_name) + " " + Text(min_value) + " is more than " + max_name + " " +
                                      Text(max_value) + "; expected min ≤ max");
  };
  check_range(p.approach_speed_min_m_s, p.approach_speed_max_m_s, "approach_speed_min_m_s", "approach_speed_max_m_s");
  check_range(p.finger_radius_min_m, p.finger_radius_max_m, "finger_radius_min_m", "finger_radius_max_m");
  check_range(p.hover_height_min_m, p.hover_height_max_m, "hover_height_min_m", "hover_height_max_m");
  check_range(p.approach_elevation_min_deg, p.approach_elevation_max_deg, "approach_elevation_min_deg",
              "approach_elevation_max_deg");
  check_range(p.approach_swing_min_deg, p.approach_swing_max_deg, "approach_swing_min_deg", "approach_swing_max_deg");
  Check(p.n_participants >= 1, "n_participants " + Text(p.n_participants) + " is less than 1");
  Check(p.touches_per_zone >= 1, "touches_per_zone " + Text(p.touches_per_zone) + " is less than 1");
  Check(std::isfinite(p.rate_hz) && p.rate_hz > 0.0F, "rate_hz " + Text(p.rate_hz) + "; expected a positive rate");
  Check(p.approach_speed_min_m_s > 0.0F, "approach_speed_min_m_s " + Text(p.approach_speed_min_m_s) +
                                             "; expected a positive speed");
  Check(p.finger_radius_min_m > 0.0F, "finger_radius_min_m " + Text(p.finger_radius_min_m) +
                                          "; expected a positive radius");
  Check(p.hold_s > 0.0F, "hold_s " + Text(p.hold_s) + "; expected a positive duration");
  Check(p.condition_1_zone || p.condition_2_zones || p.condition_4_zones || p.condition_6_zones,
        "every condition is off; expected at least one of condition_1_zone, condition_2_zones, condition_4_zones, "
        "condition_6_zones");
}

int Frames(float seconds, float rate_hz, int at_least) {
  return std::max(at_least, static_cast<int>(std::lround(static_cast<double>(seconds) * rate_hz)));
}

}  // namespace

// ---- Public helpers.

ZoneSet MugStudyZones(int n_zones, const MugParams& mug, float facing_angle_rad, float radial_margin_m) {
  const Layout layout = LayoutFor(n_zones);
  const float radius = 0.5F * mug.outer_diameter_m;
  Check(kStudyZonesWidth_m <= kPi * radius,
        "the mug's half circumference " + Text(kPi * radius) + " m is less than the zones' width " +
            Text(kStudyZonesWidth_m) + " m; expected a mug at least " + Text(2.0F * kStudyZonesWidth_m / kPi) +
            " m across");
  Check(kStudyZonesHeight_m <= mug.height_m, "the mug's height " + Text(mug.height_m) +
                                                 " m is less than the zones' height " + Text(kStudyZonesHeight_m) +
                                                 " m; expected a taller mug");
  Check(std::isfinite(facing_angle_rad), "facing angle " + Text(facing_angle_rad) + " is not finite");
  Check(std::isfinite(radial_margin_m) && radial_margin_m >= 0.0F,
        "radial margin " + Text(radial_margin_m) + " m; expected a length ≥ 0");
  const float half_angle = 0.5F * kStudyZonesWidth_m / radius;
  const float z0 = 0.5F * (mug.height_m - kStudyZonesHeight_m);
  // Shared edges, so neighbouring zones meet exactly.
  std::vector<float> angle_edges;
  std::vector<float> height_edges;
  for (int c = 0; c <= layout.n_columns; ++c) {
    angle_edges.push_back(facing_angle_rad - half_angle +
                          2.0F * half_angle * static_cast<float>(c) / static_cast<float>(layout.n_columns));
  }
  for (int r = 0; r <= layout.n_rows; ++r) {
    height_edges.push_back(z0 + kStudyZonesHeight_m * static_cast<float>(r) / static_cast<float>(layout.n_rows));
  }
  std::vector<Zone> zones;
  for (int row = 0; row < layout.n_rows; ++row) {  // top first
    const auto top = static_cast<std::size_t>(layout.n_rows - row);
    for (int column = 0; column < layout.n_columns; ++column) {  // left (lower azimuth) first
      const auto left = static_cast<std::size_t>(column);
      CylinderSectorZone sector;
      sector.axis_point_m = Eigen::Vector3f::Zero();
      sector.axis_direction = Eigen::Vector3f::UnitZ();
      sector.reference_direction = Eigen::Vector3f::UnitX();
      sector.angle_min_rad = angle_edges[left];
      sector.angle_max_rad = angle_edges[left + 1];
      sector.height_min_m = height_edges[top - 1];
      sector.height_max_m = height_edges[top];
      sector.radius_min_m = radius - mug.wall_thickness_m;
      sector.radius_max_m = radius + radial_margin_m;
      const int id = row * layout.n_columns + column + 1;
      zones.push_back({id, "zone " + std::to_string(id), sector});
    }
  }
  return ZoneSet(std::move(zones));
}

MugDistanceField::MugDistanceField(const MugParams& params)
    : radius_m_(0.5F * params.outer_diameter_m), height_m_(params.height_m), tube_radius_m_(params.handle_tube_radius_m) {
  // The handle's centre line as MakeMug builds it: half an ellipse in the xz-plane.
  const float x0 = radius_m_ - 0.5F * params.wall_thickness_m;
  const float a = params.handle_reach_m + 0.5F * params.wall_thickness_m - tube_radius_m_;
  const float b = 0.5F * params.handle_height_m;
  constexpr int kSegments = 128;
  for (int i = 0; i <= kSegments; ++i) {
    const float t = -0.5F * kPi + kPi * static_cast<float>(i) / static_cast<float>(kSegments);
    handle_line_m_.emplace_back(x0 + a * std::cos(t), 0.0F, params.handle_centre_height_m + b * std::sin(t));
  }
  handle_box_m_ = BoundingBox(handle_line_m_);
  handle_box_m_.min.array() -= tube_radius_m_;
  handle_box_m_.max.array() += tube_radius_m_;
}

float MugDistanceField::operator()(const Eigen::Vector3f& p_model) const {
  // The cup: a solid capped cylinder.
  const float radial = std::hypot(p_model.x(), p_model.y()) - radius_m_;
  const float axial = std::abs(p_model.z() - 0.5F * height_m_) - 0.5F * height_m_;
  const float outside = std::hypot(std::max(radial, 0.0F), std::max(axial, 0.0F));
  float best = outside + std::min(std::max(radial, axial), 0.0F);
  // The handle, when it could be nearer.
  if (BoxDistance(handle_box_m_, p_model) < best) {
    float line = std::numeric_limits<float>::infinity();
    for (std::size_t i = 1; i < handle_line_m_.size(); ++i) {
      line = std::min(line, PointSegmentDistance(p_model, handle_line_m_[i - 1], handle_line_m_[i]));
    }
    best = std::min(best, line - tube_radius_m_);
  }
  return best;
}

// ---- The plan.

namespace {

struct TrialPlan {
  int zone_id = kNoZone;
  Eigen::Vector3f contact_model = Eigen::Vector3f::Zero();
  bool hovers = false;
  // Frames: [start, approach_start) pause, [approach_start, hover_start) approach,
  // [hover_start, press_start) hover, [press_start, hold_start) press,
  // [hold_start, retreat_start) hold, [retreat_start, end) retreat.
  int start = 0;
  int approach_start = 0;
  int hover_start = 0;
  int press_start = 0;
  int hold_start = 0;
  int retreat_start = 0;
  int end = 0;
  Pose world_T_model_before = Pose::Identity();  // the mug when the pause starts
  Pose world_T_model = Pose::Identity();         // the mug during the trial
  // Hand keys in the trial's model frame (model_T_hand).
  Pose rest = Pose::Identity();
  Pose touch = Pose::Identity();
  Eigen::Vector3f hover_centre = Eigen::Vector3f::Zero();
  Eigen::Vector3f approach_control = Eigen::Vector3f::Zero();
  Eigen::Vector3f retreat_control = Eigen::Vector3f::Zero();
};

struct ScenePlan {
  std::size_t participant = 0;  // index into participants
  int n_zones = 1;
  std::vector<TrialPlan> trials;
  int n_frames = 0;
};

// The state of a scene at one frame.
struct FrameState {
  Pose world_T_model = Pose::Identity();
  Pose world_T_hand = Pose::Identity();
  const TrialPlan* trial = nullptr;  // under way (approach to retreat), else nullptr
  int trial_index = -1;
  bool touching = false;
  bool hovering = false;
};

}  // namespace

struct TouchStudyScenario::Plan {
  TouchStudyParams params;
  MugParams mug;
  MugDistanceField mug_distance;
  std::vector<ScenarioModel> models;
  std::vector<ScenarioScene> scenes;
  std::vector<ScenePlan> scene_plans;
  std::vector<TouchStudyParticipant> participants;
  std::vector<HandParams> hands;                  // per participant
  std::vector<Mesh> hand_meshes;                  // per participant, built once
  std::vector<std::vector<Capsule>> capsules;     // per participant, hand frame
  std::vector<Pose> world_T_rest;                 // per participant: the hand at rest
  std::array<ZoneSet, 4> zone_sets;               // per condition index
  Pose world_T_camera = Pose::Identity();
  Pose camera_T_world = Pose::Identity();
  Pose world_T_model_base = Pose::Identity();
  GroundPlane table;
  float facing_angle_rad = 0.0F;
  Rgb8 mug_color;
  Rgb8 hand_color;

  Plan(const TouchStudyParams& p, const MugParams& mug_params) : params(p), mug(mug_params), mug_distance(mug_params) {}

  [[nodiscard]] FrameState StateAt(const ScenePlan& scene, int frame_index) const;
  [[nodiscard]] bool Acceptable(const TrialPlan& trial, std::size_t participant, float hover_height_m) const;
  [[nodiscard]] float VisibleShare(const std::vector<Capsule>& hand_model, const Eigen::Vector3f& camera_model) const;
  [[nodiscard]] bool FingertipVisible(const std::vector<Capsule>& hand_model, const Eigen::Vector3f& camera_model) const;
  [[nodiscard]] bool ClearOfMugAndTable(const std::vector<Capsule>& hand_model, float fingertip_min_m) const;
  void PlanTrial(Random& rng, std::size_t participant, int zone_id, const ZoneSet& zones, TrialPlan& trial) const;
};

FrameState TouchStudyScenario::Plan::StateAt(const ScenePlan& scene, int frame_index) const {
  FrameState state;
  const std::vector<TrialPlan>& trials = scene.trials;
  const Pose& rest_world = world_T_rest[scene.participant];
  // The last trial whose pause has started.
  const auto it = std::upper_bound(trials.begin(), trials.end(), frame_index,
                                   [](int index, const TrialPlan& trial) { return index < trial.start; });
  if (it == trials.begin()) {  // cannot happen: trial 0 starts at frame 0
    state.world_T_model = world_T_model_base;
    state.world_T_hand = rest_world;
    return state;
  }
  const TrialPlan& trial = *(it - 1);
  const int i = frame_index;
  state.world_T_model = trial.world_T_model;
  if (i >= trial.end) {  // the rest after the last trial
    state.world_T_hand = rest_world;
    return state;
  }
  if (i < trial.approach_start) {  // pause: the mug may be moving
    const float u = static_cast<float>(i - trial.start) / static_cast<float>(std::max(1, trial.approach_start - trial.start));
    state.world_T_model = Interpolate(trial.world_T_model_before, trial.world_T_model, SmoothStep(u));
    state.world_T_hand = rest_world;
    return state;
  }
  state.trial = &trial;
  state.trial_index = static_cast<int>(std::distance(trials.begin(), it - 1));
  Pose model_T_hand = trial.touch;
  const auto fraction = [i](int start, int stop, int shift) {
    return SmoothStep(static_cast<float>(i - start + shift) / static_cast<float>(std::max(1, stop - start)));
  };
  if (i < trial.hover_start) {
    const float s = fraction(trial.approach_start, trial.hover_start, 0);
    model_T_hand = Interpolate(trial.rest, trial.touch, s);
    model_T_hand.translation() = Bezier(trial.rest.translation(), trial.approach_control, trial.hover_centre, s);
  } else if (i < trial.press_start) {
    model_T_hand.translation() = trial.hover_centre;
    state.hovering = true;
  } else if (i < trial.hold_start) {
    const float s = fraction(trial.press_start, trial.hold_start, 0);
    model_T_hand.translation() = (1.0F - s) * trial.hover_centre + s * trial.touch.translation();
  } else if (i < trial.retreat_start) {
    state.touching = true;
  } else {
    const float s = fraction(trial.retreat_start, trial.end, 1);
    model_T_hand = Interpolate(trial.touch, trial.rest, s);
    model_T_hand.translation() = Bezier(trial.touch.translation(), trial.retreat_control, trial.rest.translation(), s);
  }
  state.world_T_hand = trial.world_T_model * model_T_hand;
  return state;
}

// Share of sample points on the mug's camera-facing side whose line of sight misses the hand.
float TouchStudyScenario::Plan::VisibleShare(const std::vector<Capsule>& hand_model,
                                             const Eigen::Vector3f& camera_model) const {
  constexpr int kAround = 10;
  constexpr int kUp = 4;
  const float radius = 0.5F * mug.outer_diameter_m + 0.001F;
  const float facing = std::atan2(camera_model.y(), camera_model.x());
  int visible = 0;
  for (int i = 0; i < kAround; ++i) {
    const float angle = facing + (static_cast<float>(i) + 0.5F) / kAround * (160.0F * kRadPerDeg) - 80.0F * kRadPerDeg;
    for (int j = 0; j < kUp; ++j) {
      const float z = mug.height_m * (0.15F + 0.7F * static_cast<float>(j) / static_cast<float>(kUp - 1));
      const Eigen::Vector3f point(radius * std::cos(angle), radius * std::sin(angle), z);
      bool blocked = false;
      for (const Capsule& capsule : hand_model) {
        if (SegmentSegmentDistanceSq(camera_model, point, capsule.a_m, capsule.b_m) < capsule.radius_m * capsule.radius_m) {
          blocked = true;
          break;
        }
      }
      if (!blocked) ++visible;
    }
  }
  return static_cast<float>(visible) / static_cast<float>(kAround * kUp);
}

// Whether most of the fingertip's camera-facing cap is seen past the rest of the hand.
bool TouchStudyScenario::Plan::FingertipVisible(const std::vector<Capsule>& hand_model,
                                                const Eigen::Vector3f& camera_model) const {
  const Capsule& tip = hand_model.front();
  const Eigen::Vector3f centre = tip.a_m;
  const Eigen::Vector3f towards_camera = (camera_model - centre).normalized();
  const Eigen::Vector3f side_a = towards_camera.unitOrthogonal();
  const Eigen::Vector3f side_b = towards_camera.cross(side_a);
  const std::array<Eigen::Vector3f, 5> directions = {
      towards_camera, (towards_camera + 0.6F * side_a).normalized(), (towards_camera - 0.6F * side_a).normalized(),
      (towards_camera + 0.6F * side_b).normalized(), (towards_camera - 0.6F * side_b).normalized()};
  int seen = 0;
  for (const Eigen::Vector3f& direction : directions) {
    const Eigen::Vector3f point = centre + (tip.radius_m + 0.0005F) * direction;
    bool blocked = false;
    for (std::size_t k = 1; k < hand_model.size(); ++k) {
      const Capsule& capsule = hand_model[k];
      if (SegmentSegmentDistanceSq(camera_model, point, capsule.a_m, capsule.b_m) < capsule.radius_m * capsule.radius_m) {
        blocked = true;
        break;
      }
    }
    if (!blocked) ++seen;
  }
  return seen >= 4;
}

// The hand's capsules (model frame) keep hand_clearance_m off the mug and the table (z = 0 in
// the model frame: the mug stands on it); the fingertip's capsule keeps fingertip_min_m off the mug.
bool TouchStudyScenario::Plan::ClearOfMugAndTable(const std::vector<Capsule>& hand_model, float fingertip_min_m) const {
  const float clearance = params.hand_clearance_m;
  const float reach = 0.5F * mug.outer_diameter_m + mug.handle_reach_m + 0.05F;  // beyond this nothing of the mug
  for (std::size_t k = 0; k < hand_model.size(); ++k) {
    const Capsule& capsule = hand_model[k];
    if (std::min(capsule.a_m.z(), capsule.b_m.z()) - capsule.radius_m < clearance) return false;
    const float required = k == 0 ? fingertip_min_m : clearance;
    // Far from the mug's axis (beyond its handle and the clearance) is clear.
    const float axis_distance = std::sqrt(SegmentSegmentDistanceSq(
        capsule.a_m, capsule.b_m, Eigen::Vector3f(0.0F, 0.0F, -1.0F), Eigen::Vector3f(0.0F, 0.0F, mug.height_m + 1.0F)));
    if (axis_distance - capsule.radius_m > reach) continue;
    if (CapsuleMugDistance(capsule, mug_distance) < required) return false;
  }
  return true;
}

bool TouchStudyScenario::Plan::Acceptable(const TrialPlan& trial, std::size_t participant, float hover_height_m) const {
  const std::vector<Capsule>& capsules_hand = capsules[participant];
  const Pose model_T_world = trial.world_T_model.inverse(Eigen::Isometry);
  const Eigen::Vector3f camera_model = model_T_world * world_T_camera.translation();
  const float min_visible = params.min_mug_visible_share;
  const float clearance = params.hand_clearance_m;

  // Touching: the fingertip on the mug, the rest clear, the fingertip and the mug in view.
  const std::vector<Capsule> touch = Transformed(capsules_hand, trial.touch);
  if (!ClearOfMugAndTable(touch, -kContactTolerance_m)) return false;
  if (!FingertipVisible(touch, camera_model)) return false;
  if (VisibleShare(touch, camera_model) < min_visible) return false;
  // Hovering: the fingertip's surface at least the hover height off the whole mug.
  Pose hover = trial.touch;
  hover.translation() = trial.hover_centre;
  const std::vector<Capsule> hover_hand = Transformed(capsules_hand, hover);
  if (!ClearOfMugAndTable(hover_hand, hover_height_m - kContactTolerance_m)) return false;
  if (VisibleShare(hover_hand, camera_model) < min_visible) return false;
  // Pressing: half way in.
  Pose press = trial.touch;
  press.translation() = 0.5F * (trial.hover_centre + trial.touch.translation());
  if (!ClearOfMugAndTable(Transformed(capsules_hand, press), 0.0F)) return false;
  // Along the approach and the retreat.
  for (int j = 1; j < kPathChecks; ++j) {
    const float s = SmoothStep(static_cast<float>(j) / static_cast<float>(kPathChecks));
    Pose approach = Interpolate(trial.rest, trial.touch, s);
    approach.translation() = Bezier(trial.rest.translation(), trial.approach_control, trial.hover_centre, s);
    const std::vector<Capsule> approach_hand = Transformed(capsules_hand, approach);
    if (!ClearOfMugAndTable(approach_hand, std::min(clearance, hover_height_m))) return false;
    if (VisibleShare(approach_hand, camera_model) < min_visible) return false;
    Pose retreat = Interpolate(trial.touch, trial.rest, s);
    retreat.translation() = Bezier(trial.touch.translation(), trial.retreat_control, trial.rest.translation(), s);
    const std::vector<Capsule> retreat_hand = Transformed(capsules_hand, retreat);
    if (!ClearOfMugAndTable(retreat_hand, 0.0F)) return false;
    if (VisibleShare(retreat_hand, camera_model) < min_visible) return false;
  }
  return true;
}

void TouchStudyScenario::Plan::PlanTrial(Random& rng, std::size_t participant, int zone_id, const ZoneSet& zones,
                                         TrialPlan& trial) const {
  const TouchStudyParticipant& who = participants[participant];
  const HandParams& hand = hands[participant];
  const float r = who.finger_radius_m;
  const float radius = 0.5F * mug.outer_diameter_m;
  const auto* sector = std::get_if<CylinderSectorZone>(&zones.Find(zone_id)->shape);
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  // The participant's side of the table: the world's −x (the camera's left) or +x.
  const float side = who.on_left ? -1.0F : 1.0F;
  const Pose model_T_world = trial.world_T_model.inverse(Eigen::Isometry);
  trial.rest = model_T_world * world_T_rest[participant];
  const Eigen::Vector3f towards_participant = model_T_world.linear() * Eigen::Vector3f(side, 0.0F, 0.0F);
  const Eigen::Vector3f camera_model = model_T_world * world_T_camera.translation();
  const Eigen::Vector3f to_camera_horizontal = Eigen::Vector3f(camera_model.x(), camera_model.y(), 0.0F).normalized();
  trial.zone_id = zone_id;
  const float spread = params.contact_spread;
  const float angle_centre = 0.5F * (sector->angle_min_rad + sector->angle_max_rad);
  const float angle_half = 0.5F * spread * (sector->angle_max_rad - sector->angle_min_rad);
  const float height_centre = 0.5F * (sector->height_min_m + sector->height_max_m);
  const float height_half = 0.5F * spread * (sector->height_max_m - sector->height_min_m);
  // The fingertip sphere must stay off the table and below the rim.
  const float low = r + params.hand_clearance_m + 0.001F;
  const float high = mug.height_m - r - 0.001F;

  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const float angle = angle_centre + rng.Symmetric(angle_half);
    const float height = std::clamp(height_centre + rng.Symmetric(height_half), std::min(low, high), high);
    // Each failed draw relaxes the participant's habit: the finger comes more from above
    // and turns less far from the surface normal.
    const float relax = static_cast<float>(attempt) / static_cast<float>(kMaxAttempts);
    const float habit_elevation_deg = who.approach_elevation_deg + rng.Symmetric(params.approach_jitter_deg);
    const float elevation_deg =
        std::clamp(habit_elevation_deg + relax * (kMaxElevationDeg - habit_elevation_deg), 0.0F, kMaxElevationDeg);
    const float swing_deg = std::clamp((1.0F - kSwingRelax * relax) *
                                           (who.approach_swing_deg + rng.Symmetric(params.approach_jitter_deg)),
                                       0.0F, kMaxSwingDeg);
    // The back of the hand up, turned some way towards the camera (the curled fingers behind the index).
    const float roll_towards_camera = rng.Uniform(0.0F, kMaxRollTowardsCamera);
    trial.hovers = rng.Chance(params.hover_probability);
    const Eigen::Vector3f normal(std::cos(angle), std::sin(angle), 0.0F);
    // Turned from the normal towards the participant, never past their direction.
    const Eigen::Vector3f across = towards_participant - towards_participant.dot(normal) * normal;
    const Eigen::Vector3f tangent =
        across.norm() > 1e-4F ? Eigen::Vector3f(across.normalized())
                              : Eigen::Vector3f(side * Eigen::Vector3f(-std::sin(angle), std::cos(angle), 0.0F));
    const float turn_rad =
        std::min(swing_deg * kRadPerDeg, std::acos(std::clamp(towards_participant.dot(normal), -1.0F, 1.0F)));
    const Eigen::Vector3f horizontal = std::cos(turn_rad) * normal + std::sin(turn_rad) * tangent;
    // From the fingertip towards the knuckle.
    const Eigen::Vector3f back =
        (std::cos(elevation_deg * kRadPerDeg) * horizontal + std::sin(elevation_deg * kRadPerDeg) * up).normalized();
    trial.contact_model = radius * normal + height * up;
    if (zones.ZoneIdAt(trial.contact_model) != zone_id) continue;  // pushed off the zone by the rim or the table
    // The fingertip sphere's centre on the surface normal, so its surface touches the contact.
    const Eigen::Vector3f centre = trial.contact_model + r * normal;
    const Eigen::Vector3f back_of_hand = up + roll_towards_camera * to_camera_horizontal;
    trial.touch = HandPoseForFingertip(centre - r * back, -back, 0.0F, hand, back_of_hand);
    trial.touch.translation() = centre;  // exactly (HandPoseForFingertip's arithmetic rounds)
    trial.hover_centre = centre + who.hover_height_m * normal;
    trial.approach_control = trial.hover_centre + params.approach_reach_m * back;
    trial.retreat_control = centre + params.approach_reach_m * back;
    if (Acceptable(trial, participant, who.hover_height_m)) return;
  }
  throw Error(std::string(TouchStudyParams::kStage) + ": participant " + std::to_string(who.participant) +
              ", zone " + std::to_string(zone_id) + ": no approach in " + std::to_string(kMaxAttempts) +
              " draws keeps the hand " + Text(params.hand_clearance_m) + " m off the mug and the table and " +
              Text(params.min_mug_visible_share) +
              " of the mug in view; expected a lower min_mug_visible_share or hand_clearance_m, or other approach angles");
}

// ---- The scenario.

TouchStudyScenario::TouchStudyScenario(const TouchStudyParams& params, const MugParams& mug, const HandParams& hand) {
  CheckParams(params);
  auto plan = std::make_unique<Plan>(params, mug);
  Plan& p = *plan;
  p.models.push_back({1, "mug", MakeMug(mug)});
  p.mug_color = Rgb8{static_cast<std::uint8_t>(std::clamp(mug.color_r, 0, 255)),
                     static_cast<std::uint8_t>(std::clamp(mug.color_g, 0, 255)),
                     static_cast<std::uint8_t>(std::clamp(mug.color_b, 0, 255))};
  p.hand_color = Rgb8{static_cast<std::uint8_t>(std::clamp(hand.color_r, 0, 255)),
                      static_cast<std::uint8_t>(std::clamp(hand.color_g, 0, 255)),
                      static_cast<std::uint8_t>(std::clamp(hand.color_b, 0, 255))};
  const float radius = 0.5F * mug.outer_diameter_m;

  // The handle must lie outside the zones.
  const float half_span_deg = 0.5F * kStudyZonesWidth_m / radius / kRadPerDeg;
  const float handle_half_deg = std::asin(std::min(1.0F, mug.handle_tube_radius_m / radius)) / kRadPerDeg;
  Check(std::abs(params.handle_side_deg) > half_span_deg + handle_half_deg,
        "handle_side_deg " + Text(params.handle_side_deg) + " puts the handle inside the zones, which span ±" +
            Text(half_span_deg) + "° of the camera-facing side; expected |handle_side_deg| > " +
            Text(half_span_deg + handle_half_deg));
  // Model-frame azimuth facing the camera: the handle (azimuth 0) is handle_side_deg from it,
  // counter-clockwise (the camera's right).
  p.facing_angle_rad = -params.handle_side_deg * kRadPerDeg;
  for (std::size_t c = 0; c < kConditions.size(); ++c) p.zone_sets[c] = MugStudyZones(kConditions[c], mug, p.facing_angle_rad);

  // The camera and the table as in the static scene; the mug turned so that its facing
  // azimuth points at the camera (world −y).
  StaticSceneParams placement;
  placement.distance_m = params.distance_m;
  placement.camera_height_m = params.camera_height_m;
  placement.yaw_deg = -90.0F + params.handle_side_deg;
  const StaticScene scene = MakeStaticScene(p.models.front().mesh_m, placement);
  p.world_T_camera = scene.world_T_camera;
  p.camera_T_world = scene.world_T_camera.inverse(Eigen::Isometry);
  p.world_T_model_base = scene.world_T_camera * scene.camera_T_model;
  p.table = scene.table;

  // Participants.
  const auto n_participants = static_cast<std::size_t>(params.n_participants);
  std::vector<std::size_t> seating(n_participants);
  for (std::size_t i = 0; i < n_participants; ++i) seating[i] = i;
  Random seating_rng(StreamKey(params.seed, 0, 1));
  seating_rng.Shuffle(seating);
  const auto n_left = static_cast<std::size_t>(std::lround(params.left_side_share * static_cast<float>(n_participants)));
  std::vector<bool> on_left(n_participants, false);
  for (std::size_t i = 0; i < n_left; ++i) on_left[seating[i]] = true;
  for (std::size_t i = 0; i < n_participants; ++i) {
    Random rng(StreamKey(params.seed, 1000 + i, 0));
    TouchStudyParticipant who;
    who.participant = static_cast<int>(i) + 1;
    who.on_left = on_left[i];
    who.finger_radius_m = rng.Uniform(params.finger_radius_min_m, params.finger_radius_max_m);
    who.hover_height_m = rng.Uniform(params.hover_height_min_m, params.hover_height_max_m);
    who.approach_speed_m_s = rng.Uniform(params.approach_speed_min_m_s, params.approach_speed_max_m_s);
    who.approach_elevation_deg = rng.Uniform(params.approach_elevation_min_deg, params.approach_elevation_max_deg);
    who.approach_swing_deg = rng.Uniform(params.approach_swing_min_deg, params.approach_swing_max_deg);
    const std::array<bool, 4> enabled = {params.condition_1_zone, params.condition_2_zones, params.condition_4_zones,
                                         params.condition_6_zones};
    for (const int c : LatinSquareRow(static_cast<int>(i % 4))) {
      if (enabled[static_cast<std::size_t>(c)]) who.condition_order.push_back(kConditions[static_cast<std::size_t>(c)]);
    }
    HandParams who_hand = hand;
    who_hand.finger_radius_m = who.finger_radius_m;
    p.hand_meshes.push_back(MakeHandMesh(who_hand));
    p.capsules.push_back(HandCapsules(who_hand));
    p.hands.push_back(who_hand);
    // At rest: the fingertip beside the mug on the participant's side, a little in front of
    // it, pointing at the mug, the back of the hand up.
    const float x_side = who.on_left ? -1.0F : 1.0F;
    const Eigen::Vector3f rest_centre(x_side * params.rest_side_m, -0.05F, params.rest_height_m);
    const Eigen::Vector3f towards_mug = (Eigen::Vector3f(0.0F, 0.0F, 0.5F * mug.height_m) - rest_centre).normalized();
    Pose rest = HandPoseForFingertip(rest_centre, towards_mug, -who_hand.finger_radius_m, who_hand, Eigen::Vector3f::UnitZ());
    rest.translation() = rest_centre;
    p.world_T_rest.push_back(rest);
    p.participants.push_back(std::move(who));
  }

  // Scenes: per participant, the conditions in their Latin-square order.
  const int n_pause = Frames(params.pause_s, params.rate_hz, 0);
  const int n_hover = Frames(params.hover_s, params.rate_hz, 0);
  const int n_press = Frames(params.press_s, params.rate_hz, 1);
  const int n_hold = Frames(params.hold_s, params.rate_hz, 1);
  for (std::size_t i = 0; i < n_participants; ++i) {
    const TouchStudyParticipant& who = p.participants[i];
    for (std::size_t order = 0; order < who.condition_order.size(); ++order) {
      const int n_zones = who.condition_order[order];
      const ZoneSet& zones = p.zone_sets[static_cast<std::size_t>(ConditionIndex(n_zones))];
      Random rng(StreamKey(params.seed, 1000 + i, static_cast<std::uint64_t>(n_zones)));
      std::vector<int> zone_order;
      for (const Zone& zone : zones.zones()) zone_order.insert(zone_order.end(), static_cast<std::size_t>(params.touches_per_zone), zone.id);
      rng.Shuffle(zone_order);

      ScenePlan scene_plan;
      scene_plan.participant = i;
      scene_plan.n_zones = n_zones;
      Pose mug_pose = p.world_T_model_base;
      int frame = 0;
      for (std::size_t k = 0; k < zone_order.size(); ++k) {
        TrialPlan trial;
        trial.world_T_model_before = mug_pose;
        if (k > 0 && rng.Chance(params.mug_move_probability)) {
          // Nudged: within mug_shift_m of the first place (uniform on the disc), turned ≤ mug_turn_deg.
          const float shift = params.mug_shift_m * std::sqrt(rng.Unit());
          const float direction = 2.0F * kPi * rng.Unit();
          const float turn = rng.Symmetric(params.mug_turn_deg) * kRadPerDeg;
          Pose nudge = Pose::Identity();
          nudge.translation() = Eigen::Vector3f(shift * std::cos(direction), shift * std::sin(direction), 0.0F);
          mug_pose = nudge * p.world_T_model_base * Pose(Eigen::AngleAxisf(turn, Eigen::Vector3f::UnitZ()));
        }
        trial.world_T_model = mug_pose;
        p.PlanTrial(rng, i, zone_order[k], zones, trial);
        const float speed = who.approach_speed_m_s;
        const float approach_length = BezierLength(trial.rest.translation(), trial.approach_control, trial.hover_centre);
        const float retreat_length =
            BezierLength(trial.touch.translation(), trial.retreat_control, trial.rest.translation());
        trial.start = frame;
        trial.approach_start = trial.start + n_pause;
        trial.hover_start = trial.approach_start + Frames(approach_length / speed, params.rate_hz, 1);
        trial.press_start = trial.hover_start + (trial.hovers ? n_hover : 0);
        trial.hold_start = trial.press_start + n_press;
        trial.retreat_start = trial.hold_start + n_hold;
        trial.end = trial.retreat_start + Frames(retreat_length / speed, params.rate_hz, 1);
        frame = trial.end;
        scene_plan.trials.push_back(std::move(trial));
      }
      scene_plan.n_frames = frame + n_pause;

      ScenarioScene info;
      info.scene_id = static_cast<int>(p.scenes.size()) + 1;
      info.n_frames = scene_plan.n_frames;
      info.rate_hz = params.rate_hz;
      info.description = "touch study: participant " + std::to_string(who.participant) + " of " +
                         std::to_string(n_participants) + " (camera's " + (who.on_left ? "left" : "right") + "), " +
                         std::to_string(n_zones) + (n_zones == 1 ? " zone" : " zones") + " (condition " +
                         std::to_string(order + 1) + " of " + std::to_string(who.condition_order.size()) + "), " +
                         std::to_string(zone_order.size()) + " touches";
      p.scenes.push_back(std::move(info));
      p.scene_plans.push_back(std::move(scene_plan));
    }
  }
  plan_ = std::move(plan);
}

TouchStudyScenario::~TouchStudyScenario() = default;

const std::vector<ScenarioModel>& TouchStudyScenario::models() const { return plan_->models; }
const std::vector<ScenarioScene>& TouchStudyScenario::scenes() const { return plan_->scenes; }
const std::vector<TouchStudyParticipant>& TouchStudyScenario::participants() const { return plan_->participants; }
const TouchStudyParticipant& TouchStudyScenario::participant_of(std::size_t scene) const {
  return plan_->participants[plan_->scene_plans.at(scene).participant];
}
int TouchStudyScenario::n_zones_of(std::size_t scene) const { return plan_->scene_plans.at(scene).n_zones; }
const ZoneSet& TouchStudyScenario::zones_of(std::size_t scene) const {
  return plan_->zone_sets[static_cast<std::size_t>(ConditionIndex(n_zones_of(scene)))];
}
const HandParams& TouchStudyScenario::hand_of(std::size_t scene) const {
  return plan_->hands[plan_->scene_plans.at(scene).participant];
}
float TouchStudyScenario::facing_angle_rad() const { return plan_->facing_angle_rad; }

void TouchStudyScenario::Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const {
  const Plan& p = *plan_;
  const ScenePlan& scene_plan = p.scene_plans.at(scene);
  const FrameState state = p.StateAt(scene_plan, frame_index);
  const Pose camera_T_model = p.camera_T_world * state.world_T_model;
  const Pose camera_T_hand = p.camera_T_world * state.world_T_hand;
  const ScenarioModel& mug = p.models.front();
  frame.timestamp_s = frame_index / static_cast<double>(p.params.rate_hz);
  frame.objects.assign({SceneObject{&mug.mesh_m, camera_T_model, p.mug_color, mug.obj_id},
                        SceneObject{&p.hand_meshes[scene_plan.participant], camera_T_hand, p.hand_color, kHandLabel}});
  frame.planes.assign({p.table});
  frame.truth.assign({GroundTruthPose{mug.obj_id, camera_T_model}});
  frame.light_camera_m.reset();
}

TouchTruthFrame TouchStudyScenario::TruthFrame(std::size_t scene, int frame_index) const {
  const Plan& p = *plan_;
  const ScenePlan& scene_plan = p.scene_plans.at(scene);
  const FrameState state = p.StateAt(scene_plan, frame_index);
  const HandParams& hand = p.hands[scene_plan.participant];
  const Pose model_T_hand = state.world_T_model.inverse(Eigen::Isometry) * state.world_T_hand;
  const Pose camera_T_hand = p.camera_T_world * state.world_T_hand;
  const Eigen::Vector3f tip_hand(0.0F, 0.0F, -hand.finger_radius_m);  // the finger points along −z_hand

  TouchTruthFrame truth;
  truth.im_id = frame_index;
  truth.timestamp_s = frame_index / static_cast<double>(p.params.rate_hz);
  truth.touching = state.touching;
  truth.hovering = state.hovering;
  truth.trial_index = state.trial_index;
  if (state.trial != nullptr) truth.instructed_zone_id = state.trial->zone_id;
  if (state.touching) {
    truth.contact_model_m = state.trial->contact_model;
    truth.touched_zone_id = zones_of(scene).ZoneIdAt(state.trial->contact_model);
  }
  truth.fingertip_centre_model_m = FingertipCentre(model_T_hand, hand);
  truth.fingertip_tip_model_m = model_T_hand * tip_hand;
  truth.fingertip_centre_camera_m = FingertipCentre(camera_T_hand, hand);
  truth.fingertip_tip_camera_m = camera_T_hand * tip_hand;
  truth.fingertip_distance_m = p.mug_distance(truth.fingertip_centre_model_m) - hand.finger_radius_m;
  return truth;
}

TouchTruth TouchStudyScenario::Truth(std::size_t scene) const {
  const Plan& p = *plan_;
  const ScenePlan& scene_plan = p.scene_plans.at(scene);
  const TouchStudyParticipant& who = p.participants[scene_plan.participant];
  TouchTruth truth;
  truth.participant = who.participant;
  truth.n_zones = scene_plan.n_zones;
  truth.description = p.scenes.at(scene).description;
  truth.finger_radius_m = who.finger_radius_m;
  truth.hover_height_m = who.hover_height_m;
  truth.zones = zones_of(scene);
  for (std::size_t k = 0; k < scene_plan.trials.size(); ++k) {
    const TrialPlan& trial = scene_plan.trials[k];
    truth.trials.push_back({static_cast<int>(k), trial.zone_id, trial.contact_model, trial.hovers, trial.approach_start,
                            trial.hold_start, trial.retreat_start, trial.end});
  }
  truth.frames.reserve(static_cast<std::size_t>(scene_plan.n_frames));
  for (int i = 0; i < scene_plan.n_frames; ++i) truth.frames.push_back(TruthFrame(scene, i));
  return truth;
}

void TouchStudyScenario::WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const {
  WriteTouchTruth(scene_folder / "touch_gt.json", Truth(scene));
}

std::unique_ptr<Scenario> MakeTouchStudyScenario(const TouchStudyParams& params, const MugParams& mug,
                                                 const HandParams& hand) {
  return std::make_unique<TouchStudyScenario>(params, mug, hand);
}

}  // namespace touchtrack
