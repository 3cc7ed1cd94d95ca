#include "touchtrack/sim/track_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"
#include "touchtrack/io/atomic_file.h"
#include "touchtrack/sim/primitives.h"

namespace touchtrack {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kCurveSamples = 4096;
constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;
// Height of a tracked object's middle above the wagon, for the speed calibration.
constexpr float kTypicalObjectMiddleM = 0.05F;

// The thesis' space (§3.1) is the OpenCV camera frame turned 180° about x, in mm.
Eigen::Vector3d ThesisFromCameraMm(const Eigen::Vector3f& p_camera_m) {
  return 1000.0 * Eigen::Vector3d(p_camera_m.x(), -p_camera_m.y(), -p_camera_m.z());
}

void CheckParams(const TrackStudyParams& p) {
  if (!(p.far_m > p.near_m)) {
    throw Error("sim.track_study: far_m (" + std::to_string(p.far_m) + ") must be greater than near_m (" +
                std::to_string(p.near_m) + ")");
  }
}

}  // namespace

Pose ThesisMocapFromCamera() {
  // Eq. 4.3: p_vicon_mm = M p_thesis_mm.
  const float rotation_row_major[9] = {0.99944F, 0.02587F, 0.02136F,  0.01581F, 0.19823F,
                                       -0.98003F, -0.02959F, 0.97981F, 0.19771F};
  const Pose mocap_T_thesis = PoseFromRowMajor(rotation_row_major, Eigen::Vector3f(0.03109353F, -0.8286708F, 0.41931825F));
  Pose thesis_T_camera = Pose::Identity();
  thesis_T_camera.linear() = Eigen::Vector3f(1.0F, -1.0F, -1.0F).asDiagonal();
  return mocap_T_thesis * thesis_T_camera;
}

TrackCurve::TrackCurve(const TrackStudyParams& params) : params_(params) {
  CheckParams(params);
  s_of_phi_.resize(kCurveSamples + 1);
  s_of_phi_[0] = 0.0;
  Eigen::Vector2f previous = AtAngle(0.0);
  for (int i = 1; i <= kCurveSamples; ++i) {
    const Eigen::Vector2f p = AtAngle(kTwoPi * i / kCurveSamples);
    s_of_phi_[static_cast<std::size_t>(i)] = s_of_phi_[static_cast<std::size_t>(i - 1)] + (p - previous).norm();
    previous = p;
  }
  length_m_ = static_cast<float>(s_of_phi_.back());
  // The nearest point is at phi = 3π/2 (w smallest) whatever the bump does.
  start_s_m_ = static_cast<float>(s_of_phi_[kCurveSamples * 3 / 4]);
}

Eigen::Vector2f TrackCurve::AtAngle(double phi) const {
  const double a = std::min(params_.left_m, params_.right_m);
  const double bump = std::abs(params_.right_m - params_.left_m);
  const double bump_centre = params_.right_m >= params_.left_m ? 0.0 : std::numbers::pi;
  const double side = params_.right_m >= params_.left_m ? 1.0 : -1.0;
  const double delta = std::remainder(phi - bump_centre, kTwoPi);
  const double b = 0.5 * (params_.far_m - params_.near_m);
  const double w_centre = 0.5 * (params_.far_m + params_.near_m);
  const double u = a * std::cos(phi) + side * bump * std::exp(-(delta * delta) / (params_.bump_width_rad * params_.bump_width_rad));
  return {static_cast<float>(u), static_cast<float>(w_centre + b * std::sin(phi))};
}

double TrackCurve::AngleAt(float s_m) const {
  double s = std::fmod(static_cast<double>(s_m), static_cast<double>(length_m_));
  if (s < 0.0) s += length_m_;
  const auto after = std::upper_bound(s_of_phi_.begin(), s_of_phi_.end(), s);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(after - s_of_phi_.begin()), 1, kCurveSamples);
  const double s0 = s_of_phi_[i - 1];
  const double s1 = s_of_phi_[i];
  const double f = s1 > s0 ? (s - s0) / (s1 - s0) : 0.0;
  return kTwoPi * (static_cast<double>(i - 1) + f) / kCurveSamples;
}

Eigen::Vector2f TrackCurve::Position(float s_m) const { return AtAngle(AngleAt(s_m)); }

Eigen::Vector2f TrackCurve::Tangent(float s_m) const {
  const double phi = AngleAt(s_m);
  constexpr double kStep = 1e-4;
  return (AtAngle(phi + kStep) - AtAngle(phi - kStep)).normalized();
}

TrackStudyScenario::TrackStudyScenario(std::vector<ScenarioModel> models, const TrackStudyParams& params)
    : models_(std::move(models)), params_(params), track_(params), mocap_T_camera_(ThesisMocapFromCamera()) {
  if (models_.empty()) throw Error("track-study: needs at least one object");
  // The track's floor frame: under the camera, w along the optical axis' horizontal part.
  const Eigen::Vector3f camera_m = mocap_T_camera_.translation();
  Eigen::Vector3f forward = mocap_T_camera_.linear().col(2);
  forward.z() = 0.0F;
  forward.normalize();
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ());
  mocap_T_track_ = Pose::Identity();
  mocap_T_track_.linear().col(0) = right;
  mocap_T_track_.linear().col(1) = forward;
  mocap_T_track_.linear().col(2) = Eigen::Vector3f::UnitZ();
  mocap_T_track_.translation() = Eigen::Vector3f(camera_m.x(), camera_m.y(), 0.0F);

  // The speed at which the angular speed seen from the camera peaks at the wanted value.
  double peak_per_unit_speed = 0.0;
  for (int i = 0; i < kCurveSamples; ++i) {
    const float s = track_.length_m() * static_cast<float>(i) / kCurveSamples;
    const Eigen::Vector2f p = track_.Position(s);
    const Eigen::Vector2f t = track_.Tangent(s);
    const Eigen::Vector3f r = mocap_T_track_ * Eigen::Vector3f(p.x(), p.y(), params_.wagon_height_m + kTypicalObjectMiddleM) - camera_m;
    const Eigen::Vector3f v = mocap_T_track_.linear() * Eigen::Vector3f(t.x(), t.y(), 0.0F);
    peak_per_unit_speed = std::max(peak_per_unit_speed, static_cast<double>(r.cross(v).norm() / r.squaredNorm()));
  }
  speed_m_s_ = static_cast<float>(params_.max_angular_speed_rad_s / peak_per_unit_speed);

  if (params_.wagon_height_m > 0.0F) {
    wagon_ = MakeBox(Eigen::Vector3f(0.12F, 0.065F, params_.wagon_height_m), Rgb8{70, 70, 76});
  }
  const int n_frames =
      static_cast<int>(std::ceil(params_.laps * track_.length_m() / speed_m_s_ * params_.rate_hz));
  for (const ScenarioModel& model : models_) {
    for (int orientation = 0; orientation < params_.n_orientations; ++orientation) {
      for (int d = 0; d < params_.n_directions; ++d) {
        const TrackRun run{model.obj_id, orientation, d == 0 ? +1 : -1};
        runs_.push_back(run);
        char description[160];
        std::snprintf(description, sizeof description, "%s, start turned %.0f° clockwise, %s, %.2g laps",
                      model.name.c_str(), static_cast<double>(static_cast<float>(orientation) * params_.orientation_step_deg),
                      run.direction > 0 ? "counter-clockwise" : "clockwise", static_cast<double>(params_.laps));
        scenes_.push_back({static_cast<int>(scenes_.size()) + 1, n_frames, params_.rate_hz, description});
      }
    }
  }
}

const ScenarioModel& TrackStudyScenario::ModelOf(std::size_t scene) const {
  const int obj_id = runs_.at(scene).obj_id;
  return *std::find_if(models_.begin(), models_.end(), [&](const ScenarioModel& m) { return m.obj_id == obj_id; });
}

Pose TrackStudyScenario::MocapFromModel(std::size_t scene, int frame_index) const {
  const TrackRun& run = runs_.at(scene);
  const float t_s = static_cast<float>(frame_index) / params_.rate_hz;
  const float s_m = track_.start_s_m() + static_cast<float>(run.direction) * speed_m_s_ * t_s;
  const Eigen::Vector2f p = track_.Position(s_m);
  const Eigen::Vector2f travel = static_cast<float>(run.direction) * track_.Tangent(s_m);
  const Eigen::Vector3f travel_mocap = mocap_T_track_.linear() * Eigen::Vector3f(travel.x(), travel.y(), 0.0F);
  const float heading_rad = std::atan2(travel_mocap.y(), travel_mocap.x());
  const float yaw_rad = heading_rad - static_cast<float>(run.orientation_index) * params_.orientation_step_deg * kDegToRad;
  const float model_bottom_m = BoundingBox(ModelOf(scene).mesh_m.vertices).min.z();
  Pose mocap_T_model = Pose::Identity();
  mocap_T_model.linear() = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  mocap_T_model.translation() = mocap_T_track_ * Eigen::Vector3f(p.x(), p.y(), params_.wagon_height_m - model_bottom_m);
  return mocap_T_model;
}

void TrackStudyScenario::Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const {
  const ScenarioModel& model = ModelOf(scene);
  const Pose camera_T_mocap = mocap_T_camera_.inverse();
  const Pose mocap_T_model = MocapFromModel(scene, frame_index);
  const Pose camera_T_model = camera_T_mocap * mocap_T_model;
  frame.timestamp_s = static_cast<double>(frame_index) / params_.rate_hz;
  frame.objects.clear();
  frame.objects.push_back(SceneObject{&model.mesh_m, camera_T_model, Rgb8{128, 128, 128}, model.obj_id});
  if (!wagon_.vertices.empty()) {
    // The wagon heads along the travel direction: the model's yaw without the start turn.
    const TrackRun& run = runs_.at(scene);
    Pose mocap_T_wagon = mocap_T_model;
    mocap_T_wagon.linear() = mocap_T_model.linear() *
                             Eigen::AngleAxisf(static_cast<float>(run.orientation_index) * params_.orientation_step_deg * kDegToRad,
                                               Eigen::Vector3f::UnitZ()).toRotationMatrix();
    mocap_T_wagon.translation().z() = 0.0F;
    frame.objects.push_back(SceneObject{&wagon_, camera_T_mocap * mocap_T_wagon, Rgb8{70, 70, 76}, kClutterLabel});
  }
  GroundPlane floor;
  floor.n_camera = camera_T_mocap.linear() * Eigen::Vector3f::UnitZ();
  floor.d_m = floor.n_camera.dot(camera_T_mocap.translation());
  frame.planes.assign({floor});
  frame.truth.assign({GroundTruthPose{model.obj_id, camera_T_model}});
  frame.light_camera_m.reset();
}

std::vector<TumPose> TrackStudyScenario::MocapRecording(std::size_t scene) const {
  std::mt19937_64 random(params_.seed * 0x9E3779B97F4A7C15ULL + scene);
  std::normal_distribution<float> position_noise(0.0F, params_.mocap_sigma_mm * 1e-3F);
  std::normal_distribution<float> angle_noise(0.0F, params_.mocap_sigma_deg * kDegToRad);
  std::vector<TumPose> recording;
  const int n_frames = scenes_.at(scene).n_frames;
  recording.reserve(static_cast<std::size_t>(n_frames));
  for (int i = 0; i < n_frames; ++i) {
    Pose reported = MocapFromModel(scene, i);
    const Eigen::Vector3f rotation_noise(angle_noise(random), angle_noise(random), angle_noise(random));
    const Eigen::Vector3f translation_noise(position_noise(random), position_noise(random), position_noise(random));
    reported.linear() = reported.linear() * ExpSO3(rotation_noise);
    reported.translation() += translation_noise;
    recording.push_back(TumPose::FromPose(static_cast<double>(i) / params_.rate_hz, reported));
  }
  return recording;
}

std::vector<PointPair> TrackStudyScenario::CalibrationPairs() const {
  // As in Table 4.1: a calibration object's four corners (150 mm apart, at 5 mm and 120 mm
  // above the floor, facing the camera) measured at sites spread along the track.
  std::mt19937_64 random(params_.seed * 0x2545F4914F6CDD1DULL + 7);
  std::normal_distribution<double> camera_noise(0.0, params_.calibration_camera_sigma_mm);
  std::normal_distribution<double> mocap_noise(0.0, params_.calibration_mocap_sigma_mm);
  std::uniform_real_distribution<float> jitter(-0.05F, 0.05F);
  const Pose camera_T_mocap = mocap_T_camera_.inverse();
  const int n_sites = (params_.n_calibration_points + 3) / 4;
  std::vector<PointPair> pairs;
  for (int site = 0; site < n_sites; ++site) {
    const float s = track_.start_s_m() + track_.length_m() * static_cast<float>(site) / static_cast<float>(n_sites);
    const Eigen::Vector2f centre = track_.Position(s) + Eigen::Vector2f(jitter(random), jitter(random));
    for (const float du : {-0.075F, 0.075F}) {
      for (const float height : {0.005F, 0.120F}) {
        if (static_cast<int>(pairs.size()) == params_.n_calibration_points) break;
        const Eigen::Vector3f p_mocap = mocap_T_track_ * Eigen::Vector3f(centre.x() + du, centre.y(), height);
        PointPair pair;
        pair.a = ThesisFromCameraMm(camera_T_mocap * p_mocap) +
                 Eigen::Vector3d(camera_noise(random), camera_noise(random), camera_noise(random));
        pair.b = 1000.0 * p_mocap.cast<double>() + Eigen::Vector3d(mocap_noise(random), mocap_noise(random), mocap_noise(random));
        pairs.push_back(pair);
      }
    }
  }
  return pairs;
}

void TrackStudyScenario::WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const {
  WriteTumTrajectory(scene_folder / "mocap_groundtruth.txt", MocapRecording(scene),
                     "touchtrack simulate track-study: the motion capture's recording of obj_id " +
                         std::to_string(runs_.at(scene).obj_id) +
                         ": mocap_T_model (its world frame: z up, floor z = 0), metres, one line per camera frame");
}

void TrackStudyScenario::WriteDatasetExtras(const std::filesystem::path& dataset_folder) const {
  WritePointPairs(dataset_folder / "calibration_pairs.tsv", CalibrationPairs(),
                  "touchtrack simulate track-study: calibration points (thesis Table 4.1 procedure)\n"
                  "camera_x_mm camera_y_mm camera_z_mm (the thesis' space: X right, Y up, Z back) "
                  "mocap_x_mm mocap_y_mm mocap_z_mm (the motion capture's world)");
  nlohmann::json setup;
  setup["format"] = "touchtrack track-study";
  setup["version"] = 1;
  setup["calibration_pairs"] = "calibration_pairs.tsv";
  setup["mocap_recording"] = "test/NNNNNN/mocap_groundtruth.txt (TUM: mocap_T_model, metres)";
  const Pose thesis_T_camera_mm = [] {
    Pose pose = Pose::Identity();
    pose.linear() = Eigen::Vector3f(1.0F, -1.0F, -1.0F).asDiagonal();
    return pose;
  }();
  // The true transform the calibration estimates: p_mocap_mm = T p_thesis_mm (Eq. 4.3's form).
  const Pose mocap_T_thesis = mocap_T_camera_ * thesis_T_camera_mm.inverse();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) {
      const float value = mocap_T_thesis.matrix()(r, c);
      row.push_back(c == 3 && r < 3 ? 1000.0 * static_cast<double>(value) : static_cast<double>(value));
    }
    rows.push_back(row);
  }
  setup["true_mocap_T_thesis_mm"] = rows;
  setup["track"] = {{"near_m", params_.near_m},        {"far_m", params_.far_m},
                    {"left_m", params_.left_m},        {"right_m", params_.right_m},
                    {"length_m", track_.length_m()},   {"wagon_height_m", params_.wagon_height_m},
                    {"speed_m_s", speed_m_s_},         {"max_angular_speed_rad_s", params_.max_angular_speed_rad_s}};
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    runs.push_back({{"scene_id", scenes_[i].scene_id},
                    {"obj_id", runs_[i].obj_id},
                    {"object", ModelOf(i).name},
                    {"start_turn_deg", static_cast<float>(runs_[i].orientation_index) * params_.orientation_step_deg},
                    {"direction", runs_[i].direction > 0 ? "counter-clockwise" : "clockwise"},
                    {"laps", params_.laps},
                    {"n_frames", scenes_[i].n_frames}});
  }
  setup["runs"] = runs;
  WriteFileAtomically(dataset_folder / "track_study.json", setup.dump(2) + "\n", FileSync::kToDisk);
}

}  // namespace touchtrack
