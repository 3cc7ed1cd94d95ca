#include "touchtrack/track/known_pose_tracker.h"

namespace touchtrack {

TrackResult KnownPoseTracker::Update(const RgbdFrame& /*frame*/, const std::optional<Plane>& /*ground_camera*/) {
  TrackResult result;
  if (next_camera_T_model_) {
    state_ = TrackState::kTracking;
    result.valid = true;
    result.camera_T_model = *next_camera_T_model_;
    result.quality = 1.0F;
  } else if (state_ == TrackState::kTracking) {
    state_ = TrackState::kLost;
  }
  result.state = state_;
  next_camera_T_model_.reset();
  return result;
}

void KnownPoseTracker::Start(const Pose& camera_T_model, double /*timestamp_s*/) { next_camera_T_model_ = camera_T_model; }

}  // namespace touchtrack
