// The frame loop (../shared/design/ARCHITECTURE.md, thesis Figure 3.3): every object's
// tracker on each frame, sharing the frame's preprocessing, then, for the objects given
// zones, the touch on them (touch/touch.h) and its events, and every object's gestures
// (interpret/gestures.h), with per-stage timings. What leaves the process (JSON lines,
// OSC) is the caller's choice (output/).
//
//   Pipeline pipeline({{&mug_model, "mug"}}, PipelineParams{});
//   while (auto frame = reader->Next()) FrameResult r = pipeline.Process(*frame);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/core/zones.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/interpret/gestures.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/track/icp.h"
#include "touchtrack/track/thesis_tracker.h"
#include "touchtrack/touch/touch.h"
#include "touchtrack/touch/touch_events.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {

struct PipelineObject {
  PipelineObject(const PreparedModel* model_in, std::string name_in, const Mesh* mesh_in = nullptr,
                 const ZoneSet* zones_in = nullptr, std::optional<Rgb8> color_in = std::nullopt)
      : model(model_in), name(std::move(name_in)), mesh(mesh_in), zones(zones_in), color(color_in) {}

  const PreparedModel* model = nullptr;  // must outlive the pipeline
  std::string name;                      // "mug", a model file's stem
  const Mesh* mesh = nullptr;            // for touch: rendered at the pose (none: the model's samples are)
  const ZoneSet* zones = nullptr;        // touch zones; touch is detected on objects that have them (may be empty)
  std::optional<Rgb8> color;             // the object's solid colour (the thesis' touch segments by it)
};

enum class TrackerKind {
  kDefault,  // ObjectTracker: ours
  kThesis,   // ThesisTracker: the thesis' crop, normal-test template and point-to-point ICP
  kTruth,    // KnownPoseTracker: the pose given by StartTracking before each frame (ground truth)
};
// "default", "thesis" or "truth"; Parse throws Error naming `flag` for anything else.
[[nodiscard]] std::string_view TrackerKindName(TrackerKind kind);
[[nodiscard]] TrackerKind ParseTrackerKind(std::string_view text, std::string_view flag);

struct PipelineParams {
  TrackerKind tracker_kind = TrackerKind::kDefault;
  TrackerParams tracker;
  ThesisTrackerParams thesis;
  IcpParams icp;
  DetectParams detect;
  GroundPlaneParams ground;             // the automatic fit, when no plane is given
  std::optional<Plane> ground_camera;   // the supporting plane, when known (three clicked pixels)
  bool fit_ground_plane = true;         // without a given plane, fit one whenever an object is searched for
  // A fitted plane into which a tracked object sinks (more than this share of its model's
  // samples deeper than sunk_tolerance_m below it) is not what it stands on: it is dropped.
  float max_sunk_share = 0.1F;
  float sunk_tolerance_m = 0.01F;
  TouchKind touch_kind = TouchKind::kDefault;
  TouchParams touch;
  ThesisTouchParams touch_thesis;
  TouchEventParams touch_events;
  GestureParams gestures;
};

struct ObjectTrack {
  int id = 0;           // 1, 2, … in the order the objects were given
  std::string name;
  TrackResult track;
  std::optional<TouchResult> touch;       // objects with zones: this frame's touch (while not tracked, a held
                                          //   touch survives touch.max_missing_frames frames)
  std::vector<TouchEvent> touch_events;   // touch_down, touch_hold, touch_up of this frame
  std::vector<GestureEvent> gestures;     // this frame's gestures (the touch events among them)
};

struct FrameTimings {
  double ground_plane_s = 0.0;  // unprojection and the plane fit (only on frames where an object is searched for)
  double track_s = 0.0;         // every object's tracker (ICP, or detection when not tracking)
  double touch_s = 0.0;         // touch detection on the objects with zones
  double interpret_s = 0.0;     // gestures
  double total_s = 0.0;
};

struct FrameResult {
  std::int64_t frame_index = 0;
  double timestamp_s = 0.0;
  std::vector<ObjectTrack> objects;
  bool has_ground_plane = false;
  Plane ground_camera;          // the plane in use (given, or fitted and not dropped), when has_ground_plane
  FrameTimings timings;
};

class Pipeline {
 public:
  Pipeline(std::vector<PipelineObject> objects, const PipelineParams& params);

  [[nodiscard]] FrameResult Process(const RgbdFrame& frame);

  // The supporting plane from now on (three clicked pixels); none: fitted when needed.
  void set_ground_camera(const std::optional<Plane>& ground_camera) { params_.ground_camera = ground_camera; }

  // Starts object `id`'s tracker from a known pose (its state becomes tracking).
  void StartTracking(int id, const Pose& camera_T_model, double timestamp_s);

  // The touch_up (event and gesture) of every touch still under way (the sequence ended),
  // as of `timestamp_s`.
  [[nodiscard]] std::vector<ObjectTrack> FinishTouches(double timestamp_s);

 private:
  struct ObjectTouch {
    std::unique_ptr<TouchDetector> detector;
    TouchEventGenerator events;
  };
  void DetectTouch(const RgbdFrame& frame, std::size_t i, ObjectTrack& object);
  void Interpret(const RgbdFrame& frame, std::size_t i, ObjectTrack& object);
  [[nodiscard]] bool SupportsTrackedObjects(const Plane& plane, const std::vector<ObjectTrack>& objects) const;

  std::vector<PipelineObject> objects_;
  PipelineParams params_;
  std::vector<std::unique_ptr<Tracker>> trackers_;
  std::vector<std::optional<ObjectTouch>> touches_;  // per object: present when it has zones
  std::vector<GestureInterpreter> interpreters_;     // per object
  std::optional<Plane> last_ground_camera_;           // the plane in use: given, or the last fitted one that the
                                                      //   tracked objects stand on (touch and gestures use it between fits)
};

}  // namespace touchtrack
