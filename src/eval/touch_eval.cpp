#include "touchtrack/eval/touch_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr double kMetresPerMm = 0.001;
constexpr float kTwoPi = 2.0F * std::numbers::pi_v<float>;

// ---- Reading `track --out`.

// One JSON object of one line; every accessor names the line and the field in its error.
class LineFields {
 public:
  LineFields(const fs::path& file, std::size_t line, const json& object, std::string field)
      : file_(file), line_(line), object_(object), field_(std::move(field)) {}

  [[nodiscard]] Error Problem(const std::string& key, const std::string& what) const {
    std::string where = "line " + std::to_string(line_);
    if (!field_.empty()) where += ": " + field_;
    if (!key.empty()) where += ": " + key;
    return FieldError(file_, where, what);
  }

  [[nodiscard]] const json* Find(const char* key) const {
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  [[nodiscard]] const json& Get(const char* key, const std::string& expected) const {
    const json* value = Find(key);
    if (value == nullptr) throw Problem(key, "missing; expected " + expected);
    return *value;
  }

  [[nodiscard]] std::int64_t Integer(const char* key, std::int64_t min_value) const {
    const std::string expected = "an integer ≥ " + std::to_string(min_value);
    const json& value = Get(key, expected);
    if (!value.is_number_integer()) throw Problem(key, "expected " + expected);
    if (value.is_number_unsigned() &&
        value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw Problem(key, "is too large; expected " + expected);
    }
    const auto number = value.get<std::int64_t>();
    if (number < min_value) throw Problem(key, std::to_string(number) + " is out of range; expected " + expected);
    return number;
  }

  [[nodiscard]] int ZoneId(const char* key) const {
    const std::int64_t id = Integer(key, kNoZone);
    if (id > std::numeric_limits<int>::max()) throw Problem(key, "is too large; expected a zone id or -1");
    return static_cast<int>(id);
  }

  [[nodiscard]] bool Bool(const char* key) const {
    const json& value = Get(key, "true or false");
    if (!value.is_boolean()) throw Problem(key, "expected true or false");
    return value.get<bool>();
  }

  [[nodiscard]] double OptionalNumber(const char* key, double fallback) const {
    const json* value = Find(key);
    if (value == nullptr) return fallback;
    if (!value->is_number() || !std::isfinite(value->get<double>())) throw Problem(key, "expected a finite number");
    return value->get<double>();
  }

  // Absent or null: none; else three finite numbers in mm.
  [[nodiscard]] std::optional<Eigen::Vector3f> OptionalPointMm(const char* key) const {
    const json* value = Find(key);
    if (value == nullptr || value->is_null()) return std::nullopt;
    const char* expected = "expected an array of 3 finite numbers (mm) or null";
    if (!value->is_array() || value->size() != 3) throw Problem(key, expected);
    Eigen::Vector3f p_m;
    for (std::size_t i = 0; i < 3; ++i) {
      const json& element = (*value)[i];
      if (!element.is_number() || !std::isfinite(element.get<double>())) throw Problem(key, expected);
      p_m[static_cast<Eigen::Index>(i)] = static_cast<float>(element.get<double>() * kMetresPerMm);
    }
    return p_m;
  }

 private:
  const fs::path& file_;
  std::size_t line_;
  const json& object_;
  std::string field_;
};

TouchEventType EventType(const LineFields& f) {
  const json& value = f.Get("type", "touch_down, touch_hold or touch_up");
  const std::string type = value.is_string() ? value.get<std::string>() : value.dump();
  if (type == "touch_down") return TouchEventType::kDown;
  if (type == "touch_hold") return TouchEventType::kHold;
  if (type == "touch_up") return TouchEventType::kUp;
  throw f.Problem("type", "'" + type + "' is not a touch event; expected touch_down, touch_hold or touch_up");
}

void ReadObjectTouch(const fs::path& file, std::size_t line, const json& objects, int object_id, TouchFrameRecord& record) {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (!objects[i].is_object()) throw LineFields(file, line, objects[i], field).Problem("", "expected an object");
    const LineFields object(file, line, objects[i], field);
    if (object.Integer("id", 0) != object_id) continue;
    const json* touch = object.Find("touch");
    if (touch == nullptr || touch->is_null()) return;
    if (!touch->is_object()) throw object.Problem("touch", "expected an object or null");
    const LineFields t(file, line, *touch, field + ": touch");
    record.touching = t.Bool("touching");
    record.zone_id = t.ZoneId("zone_id");
    record.contact_model_m = t.OptionalPointMm("contact_model_mm");
    return;
  }
}

void ReadEvents(const fs::path& file, std::size_t line, const json& events, int object_id, TouchFrameRecord& record) {
  for (std::size_t i = 0; i < events.size(); ++i) {
    const std::string field = "events[" + std::to_string(i) + "]";
    if (!events[i].is_object()) throw LineFields(file, line, events[i], field).Problem("", "expected an object");
    const LineFields e(file, line, events[i], field);
    TouchEventRecord event;
    event.type = EventType(e);
    if (e.Integer("object", 0) != object_id) continue;
    event.zone_id = e.ZoneId("zone_id");
    event.contact_model_m = e.OptionalPointMm("contact_model_mm");
    event.duration_s = e.OptionalNumber("duration_s", 0.0);
    record.events.push_back(event);
  }
}

// ---- Neighbours.

constexpr float kEdgeTolerance_m = 1e-5F;
constexpr float kAngleTolerance_rad = 1e-4F;

bool Near(float a, float b, float tolerance) { return std::abs(a - b) <= tolerance; }

// Intervals [a0, a1] and [b0, b1] overlap by more than the tolerance.
bool Overlap(float a0, float a1, float b0, float b1, float tolerance) {
  return std::min(a1, b1) - std::max(a0, b0) > tolerance;
}

// The start of b's angle range, as an offset from a's start in [0, 2π).
float AngleOffset(float a_min, float b_min) {
  float offset = std::fmod(b_min - a_min, kTwoPi);
  if (offset < 0.0F) offset += kTwoPi;
  return offset;
}

bool AnglesMeet(const CylinderSectorZone& a, const CylinderSectorZone& b) {
  const float a_to_b = AngleOffset(a.angle_max_rad, b.angle_min_rad);  // b starts where a ends
  const float b_to_a = AngleOffset(b.angle_max_rad, a.angle_min_rad);
  const auto zero_mod_turn = [](float x) { return x <= kAngleTolerance_rad || x >= kTwoPi - kAngleTolerance_rad; };
  return zero_mod_turn(a_to_b) || zero_mod_turn(b_to_a);
}

bool AnglesOverlap(const CylinderSectorZone& a, const CylinderSectorZone& b) {
  const float width_a = a.angle_max_rad - a.angle_min_rad;
  const float width_b = b.angle_max_rad - b.angle_min_rad;
  const float start = AngleOffset(a.angle_min_rad, b.angle_min_rad);  // b = [start, start + width_b] in a's frame
  return start < width_a - kAngleTolerance_rad || start + width_b > kTwoPi + kAngleTolerance_rad;
}

bool ShareEdge(const CylinderSectorZone& a, const CylinderSectorZone& b) {
  const bool same_axis = (a.axis_direction - b.axis_direction).norm() <= 1e-4F &&
                         (a.reference_direction - b.reference_direction).norm() <= 1e-4F &&
                         (a.axis_point_m - b.axis_point_m).norm() <= kEdgeTolerance_m;
  if (!same_axis) return false;
  if (!Overlap(a.radius_min_m, a.radius_max_m, b.radius_min_m, b.radius_max_m, 0.0F)) return false;
  const bool heights_overlap = Overlap(a.height_min_m, a.height_max_m, b.height_min_m, b.height_max_m, kEdgeTolerance_m);
  const bool heights_meet = Near(a.height_max_m, b.height_min_m, kEdgeTolerance_m) ||
                            Near(b.height_max_m, a.height_min_m, kEdgeTolerance_m);
  return (AnglesMeet(a, b) && heights_overlap) || (heights_meet && AnglesOverlap(a, b));
}

bool ShareEdge(const BoxZone& a, const BoxZone& b) {
  for (int k = 0; k < 3; ++k) {
    const bool meet = Near(a.max_m[k], b.min_m[k], kEdgeTolerance_m) || Near(b.max_m[k], a.min_m[k], kEdgeTolerance_m);
    if (!meet) continue;
    bool others_overlap = true;
    for (int j = 0; j < 3; ++j) {
      if (j != k) others_overlap = others_overlap && Overlap(a.min_m[j], a.max_m[j], b.min_m[j], b.max_m[j], kEdgeTolerance_m);
    }
    if (others_overlap) return true;
  }
  return false;
}

bool ShareEdge(const SphereZone& a, const SphereZone& b) {
  return (a.centre_m - b.centre_m).norm() <= a.radius_m + b.radius_m + kEdgeTolerance_m;
}

bool ShareEdge(const VertexSetZone& a, const VertexSetZone& b) {
  const float reach = a.max_distance_m + b.max_distance_m + kEdgeTolerance_m;
  for (const Eigen::Vector3f& p : a.points_model_m) {
    for (const Eigen::Vector3f& q : b.points_model_m) {
      if ((p - q).squaredNorm() <= reach * reach) return true;
    }
  }
  return false;
}

// ---- Evaluation.

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

SummaryStats Summarise(const std::vector<double>& values) {
  SummaryStats stats;
  stats.n = values.size();
  if (values.empty()) return stats;
  stats.median = Median(values);
  stats.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  stats.max = *std::max_element(values.begin(), values.end());
  return stats;
}

std::optional<double> Share(std::size_t part, std::size_t whole) {
  if (whole == 0) return std::nullopt;
  return static_cast<double>(part) / static_cast<double>(whole);
}

TouchConditionResult EmptyCondition(int n_zones, const ZoneSet& layout) {
  TouchConditionResult result;
  result.n_zones = n_zones;
  for (const Zone& zone : layout.zones()) {
    result.zone_ids.push_back(zone.id);
    result.zone_names.push_back(zone.name);
  }
  result.contingency.assign(result.zone_ids.size(), std::vector<std::size_t>(result.zone_ids.size() + 2, 0));
  return result;
}

std::size_t ColumnOf(const TouchConditionResult& result, int zone_id) {
  if (zone_id == kNoZone) return result.zone_ids.size() + 1;
  const auto it = std::find(result.zone_ids.begin(), result.zone_ids.end(), zone_id);
  return static_cast<std::size_t>(it - result.zone_ids.begin());  // zone_ids.size() when not in the layout: "other"
}

// The detected frames of one scene by im_id.
using FrameIndex = std::unordered_map<std::int64_t, const TouchFrameRecord*>;

// A touch_down: its frame and zone.
struct Down {
  std::int64_t frame = 0;
  int zone_id = kNoZone;
};

std::vector<Down> DownsOf(const std::vector<TouchFrameRecord>& frames) {
  std::vector<Down> downs;
  for (const TouchFrameRecord& frame : frames) {
    for (const TouchEventRecord& event : frame.events) {
      if (event.type == TouchEventType::kDown) downs.push_back({frame.frame, event.zone_id});
    }
  }
  return downs;
}

// Whether frame f was detected and touching.
bool DetectedTouching(const FrameIndex& index, std::int64_t f) {
  const auto it = index.find(f);
  return it != index.end() && it->second->touching;
}

// The first frame of [from, to) (from <= to) detected as touching. Looked up frame by frame
// when the range is no longer than the detection, otherwise over the detected frames: a range
// of 10^18 frames in a ground-truth file must not stall the evaluation (fuzz/touch_truth).
std::optional<std::int64_t> FirstTouchingFrame(const std::vector<TouchFrameRecord>& detected, const FrameIndex& index,
                                               std::int64_t from, std::int64_t to) {
  const auto touching = [&index](std::int64_t f) { return DetectedTouching(index, f); };
  if (static_cast<std::uint64_t>(to) - static_cast<std::uint64_t>(from) <= detected.size()) {
    for (std::int64_t f = from; f < to; ++f) {
      if (touching(f)) return f;
    }
    return std::nullopt;
  }
  std::optional<std::int64_t> first;
  for (const TouchFrameRecord& record : detected) {
    if (record.frame >= from && record.frame < to && (!first || record.frame < *first) && touching(record.frame)) {
      first = record.frame;
    }
  }
  return first;
}

void AddTrials(const TouchEvalScene& scene, const ZoneSet& layout, const FrameIndex& index, TouchConditionResult& result) {
  const std::vector<Down> downs = DownsOf(scene.detected);
  std::size_t n_scene_trials = 0, n_scene_correct = 0;
  for (const TouchTrial& trial : scene.truth.trials) {
    const auto in = [](std::int64_t f, std::int64_t from, std::int64_t to) { return f >= from && f < to; };
    const Down* first = nullptr;
    std::size_t n_downs_in_touch = 0;
    for (const Down& down : downs) {
      if (first == nullptr && in(down.frame, trial.start_im_id, trial.end_im_id)) first = &down;
      if (in(down.frame, trial.touch_start_im_id, trial.touch_end_im_id)) ++n_downs_in_touch;
    }
    const int detected = first != nullptr ? first->zone_id : kNoZone;
    const std::size_t row = ColumnOf(result, trial.zone_id);
    if (row < result.zone_ids.size()) ++result.contingency[row][ColumnOf(result, detected)];
    ++result.n_trials;
    ++n_scene_trials;
    if (detected == kNoZone) {
      ++result.n_none;
    } else if (detected == trial.zone_id) {
      ++result.n_correct;
      ++n_scene_correct;
    } else {
      ++result.n_wrong_zone;
      const Zone* instructed = layout.Find(trial.zone_id);
      const Zone* found = layout.Find(detected);
      if (instructed != nullptr && found != nullptr && ZonesShareEdge(instructed->shape, found->shape)) ++result.n_neighbour;
    }
    if (trial.touch_end_im_id <= trial.touch_start_im_id) continue;
    ++result.n_held_touches;
    const bool first_in_touch = first != nullptr && in(first->frame, trial.touch_start_im_id, trial.touch_end_im_id);
    result.n_spurious_downs += first_in_touch ? n_downs_in_touch - 1 : n_downs_in_touch;
    if (const std::optional<std::int64_t> f =
            FirstTouchingFrame(scene.detected, index, trial.touch_start_im_id, trial.touch_end_im_id)) {
      result.latencies_frames.push_back(static_cast<double>(*f - trial.touch_start_im_id));
    } else {
      ++result.n_latency_missed;
    }
  }
  if (n_scene_trials > 0) {
    result.scene_accuracies.push_back(static_cast<double>(n_scene_correct) / static_cast<double>(n_scene_trials));
  }
}

// Per trial (by trial_index): the first frame of the detected touch still held when the
// trial's touch starts, when there is one (its touch_down came before contact). The walk back
// stops at the first frame not detected touching, so it is no longer than the detection.
std::unordered_map<int, std::int64_t> HeldIntoTouchFrom(const TouchEvalScene& scene, const FrameIndex& index) {
  std::unordered_map<int, std::int64_t> from;
  for (const TouchTrial& trial : scene.truth.trials) {
    std::int64_t f = trial.touch_start_im_id;
    if (!DetectedTouching(index, f)) continue;
    while (f > trial.start_im_id && DetectedTouching(index, f - 1)) --f;
    from[trial.trial_index] = f;
  }
  return from;
}

// Per frame: hover false touches and the contact error. Returns the truth frames with no detected frame.
std::size_t AddFrames(const TouchEvalScene& scene, const FrameIndex& index, TouchConditionResult& result) {
  const std::unordered_map<int, std::int64_t> held_into_touch_from = HeldIntoTouchFrom(scene, index);
  std::size_t n_missing = 0;
  for (const TouchTruthFrame& truth : scene.truth.frames) {
    const auto it = index.find(truth.im_id);
    if (it == index.end()) ++n_missing;
    const TouchFrameRecord* detected = it != index.end() ? it->second : nullptr;
    const bool touching = detected != nullptr && detected->touching;
    if (truth.hovering) {
      ++result.n_hover_frames;
      if (touching) {
        ++result.n_hover_false_touches;
        const auto early = held_into_touch_from.find(truth.trial_index);
        if (early != held_into_touch_from.end() && truth.im_id >= early->second) ++result.n_hover_early_touch_downs;
      }
    }
    if (truth.touching && touching && truth.contact_model_m && detected->contact_model_m) {
      result.contact_errors_mm.push_back(1000.0 *
                                         static_cast<double>((*detected->contact_model_m - *truth.contact_model_m).norm()));
    }
  }
  return n_missing;
}

// Everything but the contingency (and the layout) of `from` added to `into`.
void AddCounts(const TouchConditionResult& from, TouchConditionResult& into) {
  into.n_scenes += from.n_scenes;
  into.n_trials += from.n_trials;
  into.n_correct += from.n_correct;
  into.n_none += from.n_none;
  into.n_wrong_zone += from.n_wrong_zone;
  into.n_neighbour += from.n_neighbour;
  into.scene_accuracies.insert(into.scene_accuracies.end(), from.scene_accuracies.begin(), from.scene_accuracies.end());
  into.n_hover_frames += from.n_hover_frames;
  into.n_hover_false_touches += from.n_hover_false_touches;
  into.n_hover_early_touch_downs += from.n_hover_early_touch_downs;
  into.n_held_touches += from.n_held_touches;
  into.n_spurious_downs += from.n_spurious_downs;
  into.n_latency_missed += from.n_latency_missed;
  into.latencies_frames.insert(into.latencies_frames.end(), from.latencies_frames.begin(), from.latencies_frames.end());
  into.contact_errors_mm.insert(into.contact_errors_mm.end(), from.contact_errors_mm.begin(), from.contact_errors_mm.end());
}

}  // namespace

std::vector<TouchFrameRecord> ReadTrackTouches(const fs::path& file, int object_id) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot open the file for reading");
  std::vector<TouchFrameRecord> records;
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const json root = json::parse(text, nullptr, false);
    if (root.is_discarded() || !root.is_object()) {
      throw FileError(file, "line " + std::to_string(line) + ": expected one JSON object per line (track --out)");
    }
    const LineFields f(file, line, root, "");
    if (const json* type = f.Find("type"); type != nullptr && type->is_string() && type->get<std::string>() == "frame_skipped") {
      continue;  // a frame the reader could not read (docs/formats.md): no touch was looked for
    }
    if (const json* end = f.Find("end_of_sequence"); end != nullptr && end->is_boolean() && end->get<bool>()) {
      // The touch_ups of touches still held at the end: they belong after the last frame.
      if (records.empty()) throw f.Problem("end_of_sequence", "before any frame; expected it on the last line");
      if (const json* events = f.Find("events"); events != nullptr && !events->is_null()) {
        if (!events->is_array()) throw f.Problem("events", "expected an array");
        ReadEvents(file, line, *events, object_id, records.back());
      }
      continue;
    }
    TouchFrameRecord record;
    record.frame = f.Integer("frame", 0);
    if (!records.empty() && record.frame <= records.back().frame) {
      throw f.Problem("frame", std::to_string(record.frame) + " is not after the previous line's " +
                                   std::to_string(records.back().frame) + "; expected increasing frames");
    }
    record.timestamp_s = f.OptionalNumber("timestamp_s", 0.0);
    const json& objects = f.Get("objects", "an array");
    if (!objects.is_array()) throw f.Problem("objects", "expected an array");
    ReadObjectTouch(file, line, objects, object_id, record);
    if (const json* events = f.Find("events"); events != nullptr && !events->is_null()) {
      if (!events->is_array()) throw f.Problem("events", "expected an array");
      ReadEvents(file, line, *events, object_id, record);
    }
    records.push_back(std::move(record));
  }
  return records;
}

bool ZonesShareEdge(const ZoneShape& a, const ZoneShape& b) {
  if (a.index() != b.index()) return false;
  return std::visit(
      [&b](const auto& shape_a) {
        using Shape = std::decay_t<decltype(shape_a)>;
        return ShareEdge(shape_a, std::get<Shape>(b));
      },
      a);
}

double TouchConditionResult::Accuracy() const { return Share(n_correct, n_trials).value_or(0.0); }
double TouchConditionResult::FalseNegativeShare() const { return Share(n_none, n_trials).value_or(0.0); }
double TouchConditionResult::WrongZoneShare() const { return Share(n_wrong_zone, n_trials).value_or(0.0); }
double TouchConditionResult::NeighbourShare() const { return Share(n_neighbour, n_trials).value_or(0.0); }
std::optional<double> TouchConditionResult::NeighbourShareOfWrong() const { return Share(n_neighbour, n_wrong_zone); }
std::optional<double> TouchConditionResult::HoverFalseTouchShare() const {
  return Share(n_hover_false_touches, n_hover_frames);
}

std::optional<double> TouchConditionResult::HoverEarlyShareOfFalse() const {
  return Share(n_hover_early_touch_downs, n_hover_false_touches);
}
std::optional<double> TouchConditionResult::SpuriousPer100Held() const {
  const std::optional<double> share = Share(n_spurious_downs, n_held_touches);
  if (!share) return std::nullopt;
  return 100.0 * *share;
}
SummaryStats TouchConditionResult::Latency() const { return Summarise(latencies_frames); }
std::optional<double> TouchConditionResult::OnTimeShare(int frames) const {
  const auto on_time = static_cast<std::size_t>(std::count_if(latencies_frames.begin(), latencies_frames.end(),
                                                              [frames](double f) { return f <= frames; }));
  return Share(on_time, n_held_touches);
}
SummaryStats TouchConditionResult::ContactError() const { return Summarise(contact_errors_mm); }

double TouchConditionResult::AccuracySdOverScenes() const {
  if (scene_accuracies.size() < 2) return 0.0;
  const double mean =
      std::accumulate(scene_accuracies.begin(), scene_accuracies.end(), 0.0) / static_cast<double>(scene_accuracies.size());
  double sum_sq = 0.0;
  for (const double a : scene_accuracies) sum_sq += (a - mean) * (a - mean);
  return std::sqrt(sum_sq / static_cast<double>(scene_accuracies.size() - 1));
}

TouchEvaluation EvaluateTouches(const std::vector<TouchEvalScene>& scenes) {
  TouchEvaluation evaluation;
  std::map<int, TouchConditionResult> by_condition;
  std::map<int, ZoneSet> layouts;
  for (const TouchEvalScene& scene : scenes) {
    const int n_zones = scene.truth.n_zones;
    if (by_condition.find(n_zones) == by_condition.end()) {
      by_condition.emplace(n_zones, EmptyCondition(n_zones, scene.truth.zones));
      layouts.emplace(n_zones, scene.truth.zones);
    }
    TouchConditionResult& result = by_condition.at(n_zones);
    FrameIndex index;
    for (const TouchFrameRecord& frame : scene.detected) index.emplace(frame.frame, &frame);
    ++result.n_scenes;
    AddTrials(scene, layouts.at(n_zones), index, result);
    evaluation.n_frames_missing += AddFrames(scene, index, result);
    evaluation.n_truth_frames += scene.truth.frames.size();
  }
  for (auto& [n_zones, result] : by_condition) {
    AddCounts(result, evaluation.overall);
    evaluation.conditions.push_back(std::move(result));
  }
  return evaluation;
}

}  // namespace touchtrack
