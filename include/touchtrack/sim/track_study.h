// The thesis' tracking study (chapter 4, §4.2–4.3) as a scenario: objects ride a toy train
// on an oval track with a small outer bump, laid on the floor in front of a low Kinect;
// 6 starting orientations 60° apart × 2 directions × 3 laps per object; a motion-capture
// system (the thesis' VICON) records the ground truth in its own world frame, and 40
// calibration points are measured in both frames (Table 4.1) for absolute orientation.
//
// Frames: the motion-capture world ("mocap") has z up and the floor at z = 0. Its pose
// relative to the camera is the thesis' Eq. 4.3 (re-orthonormalised): a camera 0.42 m above
// the floor, tilted 11.4° down. The track's frame lies on the floor under the camera's
// optical axis: u to the camera's right, w away from the camera, both horizontal.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

struct TrackStudyParams {
  static constexpr std::string_view kStage = "sim.track_study";

  // The track (§4.2): horizontal distances from the point on the floor below the camera.
  float near_m = 0.60F;          // closest point of the track, along the optical axis
  float far_m = 1.22F;           // farthest point
  float left_m = 0.343F;         // extent to the camera's left (−X of the thesis' space)
  float right_m = 0.385F;        // extent to the right; the larger side carries the bump
  float bump_width_rad = 0.35F;  // angular width of the outer bump along the oval
  float wagon_height_m = 0.045F; // the train wagon the object stands on (0: on the floor)

  // The motion (§4.3): constant speed, so fast that the angular speed seen from the
  // camera peaks at max_angular_speed_rad_s (the thesis' fastest, Fig. 4.8).
  float max_angular_speed_rad_s = 0.18F;
  int n_orientations = 6;          // starting orientations, each orientation_step_deg clockwise of the last
  float orientation_step_deg = 60.0F;
  int n_directions = 2;            // 1: counter-clockwise (seen from above) only; 2: then clockwise
  float laps = 3.0F;               // per run
  float rate_hz = 30.0F;

  // The motion-capture system and its calibration (§4.2, Table 4.1).
  float mocap_sigma_mm = 0.3F;         // per-frame jitter of the reported position
  float mocap_sigma_deg = 0.1F;        // per-frame jitter of the reported orientation
  int n_calibration_points = 40;
  float calibration_camera_sigma_mm = 3.0F;  // a point measured with the camera (picked in depth)
  float calibration_mocap_sigma_mm = 0.5F;   // the same point measured by the motion capture
  std::uint64_t seed = 1;                    // motion-capture jitter and calibration noise

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("near_m", near_m, ParamRange{0.3, 5.0}, "closest point of the track from the camera (floor distance)");
    v("far_m", far_m, ParamRange{0.3, 6.0}, "farthest point of the track from the camera (floor distance)");
    v("left_m", left_m, ParamRange{0.05, 3.0}, "track extent to the camera's left");
    v("right_m", right_m, ParamRange{0.05, 3.0}, "track extent to the camera's right (larger side has the bump)");
    v("bump_width_rad", bump_width_rad, ParamRange{0.05, 1.5}, "angular width of the outer bump");
    v("wagon_height_m", wagon_height_m, ParamRange{0.0, 0.3}, "height of the wagon the object stands on");
    v("max_angular_speed_rad_s", max_angular_speed_rad_s, ParamRange{0.01, 5.0},
      "peak angular speed of the object seen from the camera (sets the train's speed)");
    v("n_orientations", n_orientations, ParamRange{1, 36}, "starting orientations per object");
    v("orientation_step_deg", orientation_step_deg, ParamRange{0.0, 360.0}, "clockwise turn between them");
    v("n_directions", n_directions, ParamRange{1, 2}, "1: counter-clockwise only; 2: both directions");
    v("laps", laps, ParamRange{0.01, 100.0}, "laps per run");
    v("rate_hz", rate_hz, ParamRange{1.0, 240.0}, "frame rate");
    v("mocap_sigma_mm", mocap_sigma_mm, ParamRange{0.0, 50.0}, "motion-capture position jitter");
    v("mocap_sigma_deg", mocap_sigma_deg, ParamRange{0.0, 10.0}, "motion-capture orientation jitter");
    v("n_calibration_points", n_calibration_points, ParamRange{3, 1000}, "points measured in both frames");
    v("calibration_camera_sigma_mm", calibration_camera_sigma_mm, ParamRange{0.0, 100.0},
      "noise of a calibration point measured with the camera");
    v("calibration_mocap_sigma_mm", calibration_mocap_sigma_mm, ParamRange{0.0, 100.0},
      "noise of a calibration point measured by the motion capture");
    v("seed", seed, ParamRange{}, "seed of the motion-capture jitter and the calibration noise");
  }
};

// mocap_T_camera (OpenCV camera frame, metres) from the thesis' Eq. 4.3.
[[nodiscard]] Pose ThesisMocapFromCamera();

// The oval with its bump, on the floor, parametrised by arc length.
class TrackCurve {
 public:
  explicit TrackCurve(const TrackStudyParams& params);
  [[nodiscard]] float length_m() const { return length_m_; }
  // Position on the floor (u right, w away from the camera, metres) and unit tangent of
  // increasing arc length (counter-clockwise seen from above) at arc length s (any real; wraps).
  [[nodiscard]] Eigen::Vector2f Position(float s_m) const;
  [[nodiscard]] Eigen::Vector2f Tangent(float s_m) const;
  // Arc length of the point nearest the camera (the runs start there).
  [[nodiscard]] float start_s_m() const { return start_s_m_; }

 private:
  [[nodiscard]] Eigen::Vector2f AtAngle(double phi) const;
  [[nodiscard]] double AngleAt(float s_m) const;
  TrackStudyParams params_;
  std::vector<double> s_of_phi_;  // cumulative arc length at uniform phi samples
  float length_m_ = 0.0F;
  float start_s_m_ = 0.0F;
};

// One run: which object, its starting orientation and direction.
struct TrackRun {
  int obj_id = 1;
  int orientation_index = 0;   // 0 … n_orientations − 1
  int direction = +1;          // +1 counter-clockwise seen from above, −1 clockwise
};

// The scenario; `models` are the objects (the thesis: mug and duck), one run set each.
// Writes per scene mocap_groundtruth.txt (TUM format: mocap_T_model, metres, with jitter),
// and at the dataset root calibration_pairs.tsv (camera point in the thesis' space, mm;
// mocap point, mm) and track_study.json (the set-up, the true mocap_T_camera, the runs).
class TrackStudyScenario final : public Scenario {
 public:
  TrackStudyScenario(std::vector<ScenarioModel> models, const TrackStudyParams& params);

  [[nodiscard]] std::string_view name() const override { return "track-study"; }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return models_; }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return scenes_; }
  void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const override;
  void WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const override;
  void WriteDatasetExtras(const std::filesystem::path& dataset_folder) const override;

  [[nodiscard]] const TrackRun& run(std::size_t scene) const { return runs_.at(scene); }
  [[nodiscard]] const TrackCurve& track() const { return track_; }
  [[nodiscard]] float speed_m_s() const { return speed_m_s_; }
  [[nodiscard]] const Pose& mocap_T_camera() const { return mocap_T_camera_; }
  // The true mocap_T_model of a scene's frame (no jitter), and what the motion capture reports.
  [[nodiscard]] Pose MocapFromModel(std::size_t scene, int frame_index) const;
  [[nodiscard]] std::vector<TumPose> MocapRecording(std::size_t scene) const;
  // The calibration points: a = camera measurement (thesis' space, mm), b = mocap (mm).
  [[nodiscard]] std::vector<PointPair> CalibrationPairs() const;

 private:
  [[nodiscard]] const ScenarioModel& ModelOf(std::size_t scene) const;

  std::vector<ScenarioModel> models_;
  TrackStudyParams params_;
  TrackCurve track_;
  Pose mocap_T_camera_;
  Pose mocap_T_track_;     // the track's floor frame: x = u, y = w, z up
  float speed_m_s_ = 0.0F;
  Mesh wagon_;
  std::vector<TrackRun> runs_;
  std::vector<ScenarioScene> scenes_;
};

}  // namespace touchtrack
