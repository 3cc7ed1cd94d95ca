// The thesis' tracker (§3.2.2 "Object Tracking", §3.3.3, §3.3.4), as a baseline to measure
// ours against (`touchtrack track --tracker thesis`): the scene cropped to the model's
// bounding box at the last pose grown by the cropping tolerance (20 mm), the template the
// model's points whose normals face the camera (Eq. 3.3), point-to-point ICP between the
// two (nearest neighbours, closed-form rigid fit). No prediction, no occlusion handling;
// the initial pose from the detector, which is also asked again when the crop runs empty.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "touchtrack/core/params.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {

struct ThesisTrackerParams {
  static constexpr std::string_view kStage = "track.thesis";

  float crop_tolerance_m = 0.02F;     // the thesis' cropping tolerance (§3.3.4, default 20 mm)
  int max_iterations = 30;            // point-to-point ICP iterations at most
  float max_pair_distance_m = 0.05F;  // nearest neighbours farther apart are no pair
  float stop_translation_m = 1e-5F;   // an update smaller than this ends the iterations
  int min_points = 30;                // a crop with fewer points: the object is lost
  float inlier_distance_m = 0.005F;   // quality: share of template points with a scene point this near

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("crop_tolerance_m", crop_tolerance_m, ParamRange{0.0, 0.5},
      "the scene is cropped to the model's box at the last pose grown by this (thesis default 20 mm)");
    v("max_iterations", max_iterations, ParamRange{1, 1000}, "point-to-point ICP iterations at most");
    v("max_pair_distance_m", max_pair_distance_m, ParamRange{0.001, 1.0}, "farthest nearest-neighbour pair");
    v("stop_translation_m", stop_translation_m, ParamRange{0.0, 0.01}, "convergence: translation update");
    v("min_points", min_points, ParamRange{3, 1000000}, "fewer scene points in the crop: the object is lost");
    v("inlier_distance_m", inlier_distance_m, ParamRange{0.0001, 0.1},
      "quality: the share of template points with a scene point within this");
  }
};

class ThesisTracker final : public Tracker {
 public:
  // `model` is referenced and must outlive the tracker.
  ThesisTracker(const PreparedModel& model, const ThesisTrackerParams& params, const DetectParams& detect);

  [[nodiscard]] TrackResult Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) override;
  void Start(const Pose& camera_T_model, double timestamp_s) override;
  [[nodiscard]] TrackState state() const override { return state_; }

 private:
  [[nodiscard]] TrackResult Follow(const RgbdFrame& frame);

  const PreparedModel* model_;
  ThesisTrackerParams params_;
  Detector detector_;
  TrackState state_ = TrackState::kDetecting;
  Pose camera_T_model_ = Pose::Identity();
};

}  // namespace touchtrack
