// The frame loop (../shared/design/ARCHITECTURE.md, thesis Figure 3.3): every object's
// tracker on each frame, sharing the frame's preprocessing, with per-stage timings.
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

#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/track/icp.h"
#include "touchtrack/track/thesis_tracker.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {

struct PipelineObject {
  const PreparedModel* model = nullptr;  // must outlive the pipeline
  std::string name;                      // "mug", a model file's stem
};

enum class TrackerKind {
  kDefault,  // ObjectTracker: ours
  kThesis,   // ThesisTracker: the thesis' crop, normal-test template and point-to-point ICP
};
// "default" or "thesis"; Parse throws Error naming `flag` for anything else.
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
};

struct ObjectTrack {
  int id = 0;           // 1, 2, … in the order the objects were given
  std::string name;
  TrackResult track;
};

struct FrameTimings {
  double ground_plane_s = 0.0;  // unprojection and the plane fit (only on frames where an object is searched for)
  double track_s = 0.0;         // every object's tracker (ICP, or detection when not tracking)
  double total_s = 0.0;
};

struct FrameResult {
  std::int64_t frame_index = 0;
  double timestamp_s = 0.0;
  std::vector<ObjectTrack> objects;
  bool has_ground_plane = false;
  Plane ground_camera;          // the plane used, when has_ground_plane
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

 private:
  std::vector<PipelineObject> objects_;
  PipelineParams params_;
  std::vector<std::unique_ptr<Tracker>> trackers_;
};

}  // namespace touchtrack
