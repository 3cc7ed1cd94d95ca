#include "touchtrack/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/unproject.h"

namespace touchtrack {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

}  // namespace

std::string_view TrackerKindName(TrackerKind kind) { return kind == TrackerKind::kThesis ? "thesis" : "default"; }

TrackerKind ParseTrackerKind(std::string_view text, std::string_view flag) {
  if (text == "default") return TrackerKind::kDefault;
  if (text == "thesis") return TrackerKind::kThesis;
  throw Error(std::string(flag) + ": '" + std::string(text) + "' is not a tracker; expected default or thesis");
}

Pipeline::Pipeline(std::vector<PipelineObject> objects, const PipelineParams& params)
    : objects_(std::move(objects)), params_(params) {
  if (objects_.empty()) throw Error("pipeline: no object to track; expected at least one model");
  DetectParams detect = params_.detect;
  detect.fit_ground_plane = false;  // the pipeline fits it once per frame, for every object
  for (const PipelineObject& object : objects_) {
    if (object.model == nullptr) throw Error("pipeline: object '" + object.name + "' has no prepared model");
    if (params_.tracker_kind == TrackerKind::kThesis) {
      trackers_.push_back(std::make_unique<ThesisTracker>(*object.model, params_.thesis, detect));
    } else {
      trackers_.push_back(std::make_unique<ObjectTracker>(*object.model, params_.tracker, params_.icp, detect));
    }
  }
}

void Pipeline::StartTracking(int id, const Pose& camera_T_model, double timestamp_s) {
  if (id < 1 || id > static_cast<int>(trackers_.size())) {
    throw Error("pipeline: no object of id " + std::to_string(id) + "; ids run from 1 to " + std::to_string(trackers_.size()));
  }
  trackers_[static_cast<std::size_t>(id - 1)]->Start(camera_T_model, timestamp_s);
}

FrameResult Pipeline::Process(const RgbdFrame& frame) {
  const Clock::time_point start = Clock::now();
  FrameResult result;
  result.frame_index = frame.frame_index;
  result.timestamp_s = frame.timestamp_s;

  // The ground plane, only when some object is to be searched for.
  std::optional<Plane> ground = params_.ground_camera;
  const bool searching = std::any_of(trackers_.begin(), trackers_.end(),
                                     [](const std::unique_ptr<Tracker>& t) { return t->state() != TrackState::kTracking; });
  if (!ground && searching && params_.fit_ground_plane) {
    UnprojectParams unproject;
    unproject.compute_normals = false;
    unproject.min_depth_m = params_.detect.min_depth_m;
    unproject.max_depth_m = params_.detect.max_depth_m;
    const GroundPlaneResult fitted = FitGroundPlane(Unproject(frame, unproject).cloud_camera, params_.ground);
    if (fitted.valid) ground = fitted.plane;
  }
  const Clock::time_point planed = Clock::now();
  result.has_ground_plane = ground.has_value();
  if (ground) result.ground_camera = *ground;

  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    result.objects.push_back({static_cast<int>(i) + 1, objects_[i].name, trackers_[i]->Update(frame, ground)});
  }
  const Clock::time_point end = Clock::now();
  result.timings.ground_plane_s = Seconds(start, planed);
  result.timings.track_s = Seconds(planed, end);
  result.timings.total_s = Seconds(start, end);
  return result;
}

}  // namespace touchtrack
