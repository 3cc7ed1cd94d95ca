// Touch evaluation (thesis chapter 5): detected touches, as `touchtrack track --out` writes
// them, against a scene's touch ground truth (io/touch_truth.h). Per condition (the number
// of zones): the contingency table of instructed zone × detected zone or none (Fig. 5.4),
// accuracy, false negatives and errors on neighbouring zones (Table 5.1); and what the
// thesis did not measure: hover false touches, spurious up/down pairs during a held touch,
// touch-down latency in frames and the contact point's error in mm.
//
// A trial's detected zone is the zone of the first touch_down event in its frames
// [start_im_id, end_im_id); no touch_down there is a false negative.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/zones.h"
#include "touchtrack/io/touch_truth.h"

namespace touchtrack {

enum class TouchEventType { kDown, kHold, kUp };

// One event of the tracked object, as `track --out` reports it in a frame's "events".
struct TouchEventRecord {
  TouchEventType type = TouchEventType::kDown;
  int zone_id = kNoZone;
  std::optional<Eigen::Vector3f> contact_model_m;
  double duration_s = 0.0;
};

// What `track --out` says about the object's touch in one frame.
struct TouchFrameRecord {
  std::int64_t frame = 0;  // the BOP im_id
  double timestamp_s = 0.0;
  bool touching = false;   // false too when the object has no "touch" (not tracked)
  int zone_id = kNoZone;
  std::optional<Eigen::Vector3f> contact_model_m;  // model frame, metres
  std::vector<TouchEventRecord> events;            // of this object, in the file's order
};

// Reads a `track --out` file (JSON lines) and keeps object `object_id`'s touch and events
// of every frame, in file order (increasing frames); the events of a last line
// {"end_of_sequence": true, "events": [...]} (touch_ups of touches still held) join the
// last frame's. Throws Error "<file>: line L: <field>:
// <what was expected>" for a line that is not JSON, a missing or malformed field, an
// unknown event type or a frame not after the previous one.
[[nodiscard]] std::vector<TouchFrameRecord> ReadTrackTouches(const std::filesystem::path& file, int object_id = 1);

// Whether two zones share an edge in their layout: cylinder sectors about one axis whose
// angle ranges meet and whose height ranges overlap, or whose height ranges meet and whose
// angle ranges overlap; boxes with a face in common; spheres or vertex sets that meet.
// Zones of different shapes never do.
[[nodiscard]] bool ZonesShareEdge(const ZoneShape& a, const ZoneShape& b);

// One scene: its detections and its ground truth.
struct TouchEvalScene {
  std::vector<TouchFrameRecord> detected;
  TouchTruth truth;
};

struct SummaryStats {
  std::size_t n = 0;
  double median = 0.0;  // 0 when n == 0
  double mean = 0.0;
  double max = 0.0;
};

// The figures of one condition (or of all of them together).
struct TouchConditionResult {
  int n_zones = 0;                // the condition; 0 for all conditions together
  std::size_t n_scenes = 0;
  std::vector<int> zone_ids;      // the layout's zones, in order: the contingency's rows and first columns
  std::vector<std::string> zone_names;
  // contingency[i][j]: trials instructed zone_ids[i] detected as zone_ids[j]; column
  // zone_ids.size() is a zone not in the layout ("other"), the last column is none.
  std::vector<std::vector<std::size_t>> contingency;

  std::size_t n_trials = 0;
  std::size_t n_correct = 0;
  std::size_t n_none = 0;         // false negatives
  std::size_t n_wrong_zone = 0;   // another zone detected
  std::size_t n_neighbour = 0;    //   of those, a neighbour of the instructed zone
  std::vector<double> scene_accuracies;  // one per scene with trials, for the ± SD of Table 5.1

  std::size_t n_hover_frames = 0;        // truth hovering
  std::size_t n_hover_false_touches = 0;  //   and detected touching
  std::size_t n_hover_early_touch_downs = 0;  //   of those, in a touch held on into the trial's contact (its
                                             //   touch_down early, not a touch that ends in the hover)
  std::size_t n_held_touches = 0;        // trials with touching frames
  std::size_t n_spurious_downs = 0;      // touch_downs inside a touch range after the trial's first
  std::size_t n_latency_missed = 0;      // held touches with no detected touching frame in their range
  std::vector<double> latencies_frames;  // first detected touching frame in [touch_start, touch_end) − touch_start
  std::vector<double> contact_errors_mm;  // |detected − truth contact|, frames both touching

  [[nodiscard]] double Accuracy() const;           // n_correct / n_trials (0 without trials)
  [[nodiscard]] double AccuracySdOverScenes() const;  // sample SD of scene_accuracies (0 below 2 scenes)
  [[nodiscard]] double FalseNegativeShare() const;     // n_none / n_trials
  [[nodiscard]] double WrongZoneShare() const;         // n_wrong_zone / n_trials
  [[nodiscard]] double NeighbourShare() const;         // n_neighbour / n_trials
  [[nodiscard]] std::optional<double> NeighbourShareOfWrong() const;  // n_neighbour / n_wrong_zone
  [[nodiscard]] std::optional<double> HoverFalseTouchShare() const;   // of hover frames
  [[nodiscard]] std::optional<double> HoverEarlyShareOfFalse() const;  // n_hover_early_touch_downs / n_hover_false_touches
  [[nodiscard]] std::optional<double> SpuriousPer100Held() const;
  [[nodiscard]] SummaryStats Latency() const;
  // Of the held touches, those detected touching within `frames` frames of contact (the
  // touch-down target; a touch never detected counts as late).
  [[nodiscard]] std::optional<double> OnTimeShare(int frames) const;
  [[nodiscard]] SummaryStats ContactError() const;
};

struct TouchEvaluation {
  std::vector<TouchConditionResult> conditions;  // by increasing n_zones
  TouchConditionResult overall;                  // every scene; contingency empty
  std::size_t n_truth_frames = 0;
  std::size_t n_frames_missing = 0;  // truth frames with no detected frame (counted as not touching)
};

// Evaluates every scene and aggregates them per condition (TouchTruth::n_zones). Scenes of
// one condition share the first scene's layout for the contingency and the neighbours.
[[nodiscard]] TouchEvaluation EvaluateTouches(const std::vector<TouchEvalScene>& scenes);

}  // namespace touchtrack
