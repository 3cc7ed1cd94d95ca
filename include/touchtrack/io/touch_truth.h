// Touch ground truth of one scene (`touch_gt.json` beside a BOP scene's scene_gt.json):
// the zone layout, the trials (which zone was to be touched, where the finger touched it)
// and, per frame, whether the finger touches or hovers, the zone and the contact point in
// the model frame, and the fingertip in the model and camera frames. docs/formats.md has
// the file's layout. In memory everything is in metres like the rest of touchtrack; the
// file holds millimetres like BOP's files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/zones.h"

namespace touchtrack {

inline constexpr const char* kTouchTruthFormat = "touchtrack-touch-gt";
inline constexpr int kTouchTruthVersion = 1;

// One instructed touch: the participant is told a zone, reaches, touches, holds, retreats.
// Image ids are of the scene's frames; the ranges are half-open [start, end).
struct TouchTrial {
  int trial_index = 0;                 // 0, 1, ... in the order performed
  int zone_id = kNoZone;               // the instructed zone
  Eigen::Vector3f contact_model_m = Eigen::Vector3f::Zero();  // where the fingertip touches, model frame
  bool hovers = false;                 // the finger pauses at the hover height before touching
  std::int64_t start_im_id = 0;        // the hand leaves its rest position
  std::int64_t touch_start_im_id = 0;  // first touching frame
  std::int64_t touch_end_im_id = 0;    // one past the last touching frame
  std::int64_t end_im_id = 0;          // one past the frame where the hand is back at rest
};

struct TouchTruthFrame {
  std::int64_t im_id = 0;
  double timestamp_s = 0.0;
  bool touching = false;               // the fingertip's surface is on the object's surface
  bool hovering = false;               // the finger waits at the hover height above the target
  int instructed_zone_id = kNoZone;    // the zone of the trial under way; kNoZone between trials
  int touched_zone_id = kNoZone;       // the zone containing the contact point; kNoZone when not touching
  int trial_index = -1;                // the trial under way, or -1 between trials
  std::optional<Eigen::Vector3f> contact_model_m;  // when touching: the contact point, model frame
  Eigen::Vector3f fingertip_centre_model_m = Eigen::Vector3f::Zero();   // centre of the fingertip's end sphere
  Eigen::Vector3f fingertip_tip_model_m = Eigen::Vector3f::Zero();      // the finger's end point along its axis
  Eigen::Vector3f fingertip_centre_camera_m = Eigen::Vector3f::Zero();  // OpenCV camera frame
  Eigen::Vector3f fingertip_tip_camera_m = Eigen::Vector3f::Zero();
  float fingertip_distance_m = 0.0F;   // from the fingertip sphere's surface to the object's surface (0 touching)
};

// The whole file: one scene, one participant, one condition.
struct TouchTruth {
  int participant = 0;          // 1, 2, ...
  int n_zones = 0;              // the condition: how many zones the object is divided into
  std::string description;      // one line, as the scene's
  float finger_radius_m = 0.0F; // the participant's fingertip sphere
  float hover_height_m = 0.0F;  // the participant's hover height (fingertip surface above the object)
  ZoneSet zones;                // the layout used, model frame
  std::vector<TouchTrial> trials;
  std::vector<TouchTruthFrame> frames;  // increasing im_id
};

// Writes `truth` as JSON to `file`, atomically (a reader never sees half a file). Throws
// Error naming the file when it cannot be written.
void WriteTouchTruth(const std::filesystem::path& file, const TouchTruth& truth);

// Reads a file written by WriteTouchTruth. Throws Error "<file>: <field>: <what was
// expected>" (e.g. "<file>: frames[3]: touching: expected true or false") for a missing or
// malformed field, an unknown format or a newer version.
[[nodiscard]] TouchTruth ReadTouchTruth(const std::filesystem::path& file);

}  // namespace touchtrack
