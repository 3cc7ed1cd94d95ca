#include "touchtrack/sim/stress_scenarios.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/error.h"
#include "easing.h"
#include "touchtrack/sim/hand_model.h"
#include "touchtrack/sim/primitives.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDegToRad = kPi / 180.0F;

// 0 → 1 → 0 over [0, 1], smooth at both ends (sin²).
float Window(float f) { return f <= 0.0F || f >= 1.0F ? 0.0F : std::pow(std::sin(kPi * f), 2.0F); }
using sim_detail::Ease;

// A prop on the table: its mesh (owned by the scenario), pose and colour.
struct Prop {
  const Mesh* mesh = nullptr;
  Pose world_T_prop = Pose::Identity();
  Rgb8 albedo;
};

class StressScenario final : public Scenario {
 public:
  StressScenario(StressKind kind, ScenarioModel model, const StressParams& params)
      : kind_(kind), models_{std::move(model)}, params_(params) {
    const Mesh& mesh = models_.front().mesh_m;
    if (mesh.vertices.empty()) throw Error(std::string(StressScenarioName(kind)) + ": the object has no vertices");
    const AxisAlignedBox box = BoundingBox(mesh.vertices);
    model_bottom_m_ = box.min.z();
    model_height_m_ = box.Size().z();
    model_radius_m_ = 0.5F * box.Size().head<2>().norm();
    world_T_camera_ = LookAt(Eigen::Vector3f(0.0F, -params.distance_m, params.camera_height_m),
                             Eigen::Vector3f(0.0F, 0.0F, 0.5F * model_height_m_));
    camera_T_world_ = world_T_camera_.inverse();
    table_.n_camera = camera_T_world_.linear() * Eigen::Vector3f::UnitZ();
    table_.d_m = table_.n_camera.dot(camera_T_world_.translation());
    if (kind == StressKind::kFastMotion) CalibrateFigureOfEight();
    if (kind == StressKind::kHandOcclusion) hand_mesh_ = MakeHandMesh(hand_);
    if (kind == StressKind::kClutter) PlaceClutter();
    scenes_.push_back({1, params.n_frames, params.rate_hz,
                       models_.front().name + " under " + std::string(StressScenarioName(kind))});
  }

  [[nodiscard]] std::string_view name() const override { return StressScenarioName(kind_); }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return models_; }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return scenes_; }

  [[nodiscard]] KinectSensorParams SensorFor(std::size_t scene, const KinectSensorParams& sensor) const override {
    KinectSensorParams scene_sensor = Scenario::SensorFor(scene, sensor);
    if (kind_ == StressKind::kLighting) {
      scene_sensor.lighting_change = true;
      scene_sensor.lighting_gain_sigma = params_.lighting_gain_sigma;
    }
    return scene_sensor;
  }

  void Frame(std::size_t /*scene*/, int frame_index, ScenarioFrame& frame) const override {
    const float t_s = static_cast<float>(frame_index) / params_.rate_hz;
    const ScenarioModel& model = models_.front();
    const Pose camera_T_model = camera_T_world_ * WorldFromModel(t_s);
    frame.timestamp_s = static_cast<double>(frame_index) / static_cast<double>(params_.rate_hz);
    frame.objects.assign({SceneObject{&model.mesh_m, camera_T_model, Rgb8{128, 128, 128}, model.obj_id}});
    frame.planes.assign({table_});
    frame.truth.assign({GroundTruthPose{model.obj_id, camera_T_model}});
    frame.light_camera_m.reset();
    switch (kind_) {
      case StressKind::kHandOcclusion:
        frame.objects.push_back(SceneObject{&hand_mesh_, camera_T_world_ * WorldFromHand(t_s),
                                            Rgb8{static_cast<std::uint8_t>(hand_.color_r), static_cast<std::uint8_t>(hand_.color_g),
                                                 static_cast<std::uint8_t>(hand_.color_b)},
                                            kHandLabel});
        break;
      case StressKind::kClutter:
        for (const Prop& prop : props_) {
          frame.objects.push_back(SceneObject{prop.mesh, camera_T_world_ * prop.world_T_prop, prop.albedo, kClutterLabel});
        }
        break;
      case StressKind::kLighting: {
        const float angle = 2.0F * kPi * t_s / params_.light_period_s;
        frame.light_camera_m = Eigen::Vector3f(0.8F * std::cos(angle), -0.6F, params_.distance_m + 0.8F * std::sin(angle));
        break;
      }
      case StressKind::kFastMotion:
      case StressKind::kLeaveView:
        break;
    }
  }

  // The object's pose at time t: sliding, turning and (fast motion) lifted and tilted.
  [[nodiscard]] Pose WorldFromModel(float t_s) const {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();
    float yaw_rad = 0.5F;
    float tilt_rad = 0.0F;
    const float duration_s = static_cast<float>(params_.n_frames) / params_.rate_hz;
    switch (kind_) {
      case StressKind::kFastMotion: {
        const float phase = figure_omega_rad_s_ * t_s;
        position.head<2>() = Eigen::Vector2f(kFigureAmplitudeM * std::sin(phase), 0.5F * kFigureAmplitudeM * std::sin(2.0F * phase));
        constexpr float kSpinOmega = 2.0F * kPi / 2.0F;  // the spin swings back and forth every 2 s
        yaw_rad += params_.peak_spin_rad_s / kSpinOmega * std::sin(kSpinOmega * t_s);
        const float lifted = Window((t_s / duration_s - 1.0F / 3.0F) * 3.0F);  // the middle third
        position.z() = params_.lift_m * lifted;
        tilt_rad = params_.tilt_deg * kDegToRad * lifted;
        break;
      }
      case StressKind::kLeaveView: {
        // Out to the right, out of view for out_of_view_s, back from the left turned by 90°.
        constexpr float kSlideS = 1.5F;
        const float out_x = 0.6F * params_.distance_m + 0.4F;
        const float away = Ease((t_s - 0.5F) / kSlideS);
        const float back_start_s = 0.5F + kSlideS + params_.out_of_view_s;
        const float back = Ease((t_s - back_start_s) / kSlideS);
        position.x() = t_s < back_start_s ? out_x * away : -out_x * (1.0F - back);
        if (t_s >= back_start_s) yaw_rad += 0.5F * kPi;
        break;
      }
      case StressKind::kHandOcclusion:
      case StressKind::kClutter:
        position.x() = 0.08F * std::sin(2.0F * kPi * t_s / 8.0F);
        yaw_rad += 0.2F * t_s;
        break;
      case StressKind::kLighting:
        yaw_rad += 0.3F * t_s;
        break;
    }
    Pose world_T_model = Pose::Identity();
    world_T_model.translation() = position;
    world_T_model.rotate(Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()));
    world_T_model.rotate(Eigen::AngleAxisf(tilt_rad, Eigen::Vector3f::UnitX()));
    world_T_model.translate(Eigen::Vector3f(0.0F, 0.0F, -model_bottom_m_));
    return world_T_model;
  }

  // The hand comes down from above the view, finger first, between the camera and the
  // object, until its palm's lower edge (the knuckles) is at occluded_share of the object's
  // image height from its top (the finger reaches further down), then goes back up; one sweep per sweep_period_s. (The scenario renders at the
  // Kinect v1's intrinsics, WriteScenario's.)
  [[nodiscard]] Pose WorldFromHand(float t_s) const {
    const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
    const Pose camera_T_model = camera_T_world_ * WorldFromModel(t_s);
    float top_px = 1e9F, bottom_px = -1e9F;
    for (const Eigen::Vector3f& v : models_.front().mesh_m.vertices) {
      const float y_px = camera.Project(camera_T_model * v).y();
      top_px = std::min(top_px, y_px);
      bottom_px = std::max(bottom_px, y_px);
    }
    const Eigen::Vector3f centre_camera = camera_T_model * Eigen::Vector3f(0.0F, 0.0F, model_bottom_m_ + 0.5F * model_height_m_);
    const Eigen::Vector2f centre_px = camera.Project(centre_camera);
    constexpr float kFromObject = 0.4F;  // the hand's depth: this share of the way from the object to the camera
    const float depth_m = (1.0F - kFromObject) * centre_camera.z();
    const Eigen::Vector3f knuckles_camera =
        camera.Unproject(centre_px.x(), top_px + params_.occluded_share * (bottom_px - top_px), depth_m);
    const float phase = std::fmod(t_s, params_.sweep_period_s) / params_.sweep_period_s;
    const float raised_m = 0.6F * (1.0F - Window(phase));
    const Eigen::Vector3f fingertip_m =
        world_T_camera_ * knuckles_camera + Eigen::Vector3f(0.0F, 0.0F, raised_m - hand_.finger_length_m);
    // Pointing down; the back of the hand towards the camera.
    return HandPoseForFingertip(fingertip_m, -Eigen::Vector3f::UnitZ(), 0.0F, hand_,
                                world_T_camera_.translation() - fingertip_m);
  }

 private:
  static constexpr float kFigureAmplitudeM = 0.15F;

  // The angular rate of the figure of eight whose peak speed is peak_speed_m_s.
  void CalibrateFigureOfEight() {
    float peak_unit = 0.0F;  // peak speed at 1 rad/s
    for (int i = 0; i < 1000; ++i) {
      const float phase = 2.0F * kPi * static_cast<float>(i) / 1000.0F;
      const Eigen::Vector2f velocity(kFigureAmplitudeM * std::cos(phase), kFigureAmplitudeM * std::cos(2.0F * phase));
      peak_unit = std::max(peak_unit, velocity.norm());
    }
    figure_omega_rad_s_ = params_.peak_speed_m_s / peak_unit;
  }

  // Boxes of random sizes and colours, and the other built-in object, around the object's
  // path (it slides ±8 cm along x), never in its way.
  void PlaceClutter() {
    std::mt19937_64 random(params_.seed);
    std::uniform_real_distribution<float> size(0.04F, 0.14F);
    std::uniform_real_distribution<float> angle(0.0F, 2.0F * kPi);
    std::uniform_real_distribution<float> radius(0.12F, 0.4F);
    std::uniform_int_distribution<int> channel(30, 230);
    const bool object_is_duck = models_.front().name == "duck";
    other_object_ = object_is_duck ? MakeMug() : MakeDuck();
    props_meshes_.reserve(static_cast<std::size_t>(params_.n_clutter));
    for (int attempt = 0; static_cast<int>(props_.size()) < params_.n_clutter && attempt < 1000; ++attempt) {
      const bool other = props_.empty();  // the first prop is the other object
      const Mesh candidate = other ? Mesh{} : MakeBox(Eigen::Vector3f(size(random), size(random), size(random)),
                                                      Rgb8{static_cast<std::uint8_t>(channel(random)),
                                                           static_cast<std::uint8_t>(channel(random)),
                                                           static_cast<std::uint8_t>(channel(random))});
      const Mesh& mesh = other ? other_object_ : candidate;
      const AxisAlignedBox box = BoundingBox(mesh.vertices);
      const float prop_radius = 0.5F * box.Size().head<2>().norm();
      const float a = angle(random);
      const Eigen::Vector2f xy = radius(random) * Eigen::Vector2f(std::cos(a), std::sin(a));
      // Clear of the object's path (a segment along x) and of the other props.
      const float path_gap = Eigen::Vector2f(std::max(0.0F, std::abs(xy.x()) - 0.08F), xy.y()).norm();
      bool clear = path_gap > prop_radius + model_radius_m_ + 0.01F;
      for (std::size_t i = 0; clear && i < props_.size(); ++i) {
        clear = (props_[i].world_T_prop.translation().head<2>() - xy).norm() > prop_radius + prop_radii_[i] + 0.01F;
      }
      if (!clear) continue;
      if (!other) props_meshes_.push_back(candidate);
      Prop prop;
      prop.mesh = other ? &other_object_ : &props_meshes_.back();
      prop.world_T_prop = Pose::Identity();
      prop.world_T_prop.translation() = Eigen::Vector3f(xy.x(), xy.y(), -box.min.z());
      prop.world_T_prop.rotate(Eigen::AngleAxisf(angle(random), Eigen::Vector3f::UnitZ()));
      prop.albedo = Rgb8{128, 128, 128};
      props_.push_back(prop);
      prop_radii_.push_back(prop_radius);
    }
    if (static_cast<int>(props_.size()) < params_.n_clutter) {
      throw Error("stress-clutter: found room for only " + std::to_string(props_.size()) + " of n_clutter = " +
                  std::to_string(params_.n_clutter) + " props on the table; expected fewer props");
    }
  }

  StressKind kind_;
  std::vector<ScenarioModel> models_;
  StressParams params_;
  std::vector<ScenarioScene> scenes_;
  Pose world_T_camera_;
  Pose camera_T_world_;
  GroundPlane table_;
  float model_bottom_m_ = 0.0F;
  float model_height_m_ = 0.0F;
  float model_radius_m_ = 0.0F;
  float figure_omega_rad_s_ = 1.0F;
  HandParams hand_;
  Mesh hand_mesh_;
  Mesh other_object_;
  std::vector<Mesh> props_meshes_;  // reserved up front: props point into it
  std::vector<Prop> props_;
  std::vector<float> prop_radii_;
};

}  // namespace

std::string_view StressScenarioName(StressKind kind) {
  switch (kind) {
    case StressKind::kFastMotion: return "stress-fast";
    case StressKind::kHandOcclusion: return "stress-occlusion";
    case StressKind::kLeaveView: return "stress-leave";
    case StressKind::kClutter: return "stress-clutter";
    case StressKind::kLighting: return "stress-lighting";
  }
  return "stress";
}

const std::vector<StressKind>& AllStressKinds() {
  static const std::vector<StressKind> kinds = {StressKind::kFastMotion, StressKind::kHandOcclusion,
                                                StressKind::kLeaveView, StressKind::kClutter, StressKind::kLighting};
  return kinds;
}

std::unique_ptr<Scenario> MakeStressScenario(StressKind kind, ScenarioModel model, const StressParams& params) {
  return std::make_unique<StressScenario>(kind, std::move(model), params);
}

}  // namespace touchtrack
