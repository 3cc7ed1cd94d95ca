#include "touchtrack/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/track/known_pose_tracker.h"

namespace touchtrack {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

}  // namespace

std::string_view TrackerKindName(TrackerKind kind) {
  switch (kind) {
    case TrackerKind::kThesis: return "thesis";
    case TrackerKind::kTruth: return "truth";
    case TrackerKind::kDefault: break;
  }
  return "default";
}

TrackerKind ParseTrackerKind(std::string_view text, std::string_view flag) {
  if (text == "default") return TrackerKind::kDefault;
  if (text == "thesis") return TrackerKind::kThesis;
  if (text == "truth") return TrackerKind::kTruth;
  throw Error(std::string(flag) + ": '" + std::string(text) + "' is not a tracker; expected default, thesis or truth");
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
    } else if (params_.tracker_kind == TrackerKind::kTruth) {
      trackers_.push_back(std::make_unique<KnownPoseTracker>());
    } else {
      trackers_.push_back(std::make_unique<ObjectTracker>(*object.model, params_.tracker, params_.icp, detect));
    }
    interpreters_.emplace_back(params_.gestures, object.model->center_model);
    touches_.emplace_back();
    if (object.zones != nullptr) {
      touches_.back() = ObjectTouch{MakeTouchDetector(params_.touch_kind, params_.touch, params_.touch_thesis),
                                    TouchEventGenerator(params_.touch_events)};
    }
  }
}

void Pipeline::StartTracking(int id, const Pose& camera_T_model, double timestamp_s) {
  if (id < 1 || id > static_cast<int>(trackers_.size())) {
    throw Error("pipeline: no object of id " + std::to_string(id) + "; ids run from 1 to " + std::to_string(trackers_.size()));
  }
  trackers_[static_cast<std::size_t>(id - 1)]->Start(camera_T_model, timestamp_s);
}

std::vector<ObjectTrack> Pipeline::FinishTouches(double timestamp_s) {
  std::vector<ObjectTrack> finished;
  for (std::size_t i = 0; i < touches_.size(); ++i) {
    if (!touches_[i]) continue;
    std::vector<TouchEvent> events = touches_[i]->events.Finish(timestamp_s);
    if (events.empty()) continue;
    finished.push_back({static_cast<int>(i) + 1, objects_[i].name, TrackResult{}, std::nullopt, std::move(events), {}});
    GestureInput input;
    input.timestamp_s = timestamp_s;
    input.touch_events = &finished.back().touch_events;
    finished.back().gestures = interpreters_[i].Update(input);
  }
  return finished;
}

bool Pipeline::SupportsTrackedObjects(const Plane& plane, const std::vector<ObjectTrack>& objects) const {
  constexpr std::size_t kMaxSamples = 256;  // spread over the model's samples: the share, not every point
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i].track.valid) continue;
    const std::vector<Eigen::Vector3f>& points_model = objects_[i].model->points_model;
    const std::size_t stride = std::max<std::size_t>(1, points_model.size() / kMaxSamples);
    std::size_t n = 0;
    std::size_t n_sunk = 0;
    for (std::size_t k = 0; k < points_model.size(); k += stride, ++n) {
      if (plane.SignedDistanceM(objects[i].track.camera_T_model * points_model[k]) < -params_.sunk_tolerance_m) ++n_sunk;
    }
    if (n > 0 && static_cast<float>(n_sunk) > params_.max_sunk_share * static_cast<float>(n)) return false;
  }
  return true;
}

// Object i's gestures from its pose and touch events.
void Pipeline::Interpret(const RgbdFrame& frame, std::size_t i, ObjectTrack& object) {
  GestureInput input;
  input.timestamp_s = frame.timestamp_s;
  if (object.track.valid) input.camera_T_model = object.track.camera_T_model;
  input.turn_ambiguous = object.track.ambiguous;
  input.pose_jumped = object.track.detected || object.track.turned || object.track.jumped;
  input.ground_camera = last_ground_camera_;
  input.touch_events = &object.touch_events;
  object.gestures = interpreters_[i].Update(input);
}

// The touch on object i at its tracked pose. While it is not tracked nothing is looked for,
// and a touch under way survives as many frames as one whose finger is not seen
// (touch.max_missing_frames): the tracker loses the mug under the hand for a frame now and
// then, and a held touch must not end and start again for it.
void Pipeline::DetectTouch(const RgbdFrame& frame, std::size_t i, ObjectTrack& object) {
  ObjectTouch& touch = *touches_[i];
  TouchInput input;
  input.frame = &frame;
  input.model = objects_[i].model;
  input.mesh = objects_[i].mesh;
  input.tracked = object.track.valid;
  input.camera_T_model = object.track.camera_T_model;
  input.zones = objects_[i].zones;
  input.object_color = objects_[i].color;
  input.ground_camera = last_ground_camera_;
  TouchResult result = touch.detector->Update(input);
  object.touch_events = touch.events.Update(result, frame.timestamp_s);
  object.touch = std::move(result);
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
  if (ground) last_ground_camera_ = ground;
  const Clock::time_point planed = Clock::now();

  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    result.objects.push_back({static_cast<int>(i) + 1, objects_[i].name, trackers_[i]->Update(frame, ground), {}, {}, {}});
  }
  // A fitted plane that an object tracked now sinks into is not its support (seen along the
  // table, the sensor measures little of it, and RANSAC can fit the mug and the hand): touch
  // and gestures then go without a plane rather than cut the finger away with a wrong one.
  if (!params_.ground_camera && last_ground_camera_ && !SupportsTrackedObjects(*last_ground_camera_, result.objects)) {
    last_ground_camera_.reset();
  }
  result.has_ground_plane = last_ground_camera_.has_value();
  if (last_ground_camera_) result.ground_camera = *last_ground_camera_;
  const Clock::time_point tracked = Clock::now();
  for (std::size_t i = 0; i < trackers_.size(); ++i) {
    if (touches_[i]) DetectTouch(frame, i, result.objects[i]);
  }
  const Clock::time_point touched = Clock::now();
  for (std::size_t i = 0; i < trackers_.size(); ++i) Interpret(frame, i, result.objects[i]);
  const Clock::time_point end = Clock::now();
  result.timings.ground_plane_s = Seconds(start, planed);
  result.timings.track_s = Seconds(planed, tracked);
  result.timings.touch_s = Seconds(tracked, touched);
  result.timings.interpret_s = Seconds(touched, end);
  result.timings.total_s = Seconds(start, end);
  return result;
}

}  // namespace touchtrack
