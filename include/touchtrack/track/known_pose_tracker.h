// A tracker that is told the pose (`track --tracker truth`): an oracle in place of tracking,
// to measure the stages after it (touch, gestures) on a sequence's ground truth, apart from
// tracking errors. Each Start gives the pose of the next Update, which reports it as tracked
// (quality 1, never ambiguous or jumped); an Update without one reports the object lost.
//
//   KnownPoseTracker oracle;
//   for (frame : frames) { oracle.Start(truth.at(frame), frame.timestamp_s); oracle.Update(frame, {}); }
#pragma once

#include <optional>

#include "touchtrack/track/tracker.h"

namespace touchtrack {

class KnownPoseTracker final : public Tracker {
 public:
  [[nodiscard]] TrackResult Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) override;
  void Start(const Pose& camera_T_model, double timestamp_s) override;
  [[nodiscard]] TrackState state() const override { return state_; }

 private:
  std::optional<Pose> next_camera_T_model_;
  TrackState state_ = TrackState::kDetecting;
};

}  // namespace touchtrack
