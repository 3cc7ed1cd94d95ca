#include "touchtrack/sim/static_scene.h"

#include <memory>
#include <numbers>
#include <utility>

#include "touchtrack/core/error.h"

namespace touchtrack {

Pose LookAt(const Eigen::Vector3f& eye_world, const Eigen::Vector3f& target_world, const Eigen::Vector3f& up_world) {
  const Eigen::Vector3f forward = (target_world - eye_world).normalized();  // camera z
  Eigen::Vector3f right = forward.cross(up_world);                          // camera x
  if (right.squaredNorm() < 1e-12F) right = forward.unitOrthogonal();       // looking straight along up
  right.normalize();
  const Eigen::Vector3f down = forward.cross(right);  // camera y
  Pose world_T_camera = Pose::Identity();
  world_T_camera.linear().col(0) = right;
  world_T_camera.linear().col(1) = down;
  world_T_camera.linear().col(2) = forward;
  world_T_camera.translation() = eye_world;
  return world_T_camera;
}

StaticScene MakeStaticScene(const Mesh& model_m, const StaticSceneParams& params) {
  if (model_m.vertices.empty()) throw Error("static scene: the model has no vertices");
  const AxisAlignedBox box = BoundingBox(model_m.vertices);
  // World: the table is z = 0, the object stands at the origin, the camera looks at its middle.
  Pose world_T_model = Pose::Identity();
  world_T_model.linear() =
      Eigen::AngleAxisf(params.yaw_deg * std::numbers::pi_v<float> / 180.0F, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  world_T_model.translation() = Eigen::Vector3f(0.0F, 0.0F, -box.min.z());
  const Eigen::Vector3f target_world(0.0F, 0.0F, 0.5F * box.Size().z());
  const Eigen::Vector3f eye_world(0.0F, -params.distance_m, params.camera_height_m);

  StaticScene scene;
  scene.world_T_camera = LookAt(eye_world, target_world);
  const Pose camera_T_world = scene.world_T_camera.inverse();
  scene.camera_T_model = camera_T_world * world_T_model;
  // The table n · p = 0 in the world; in the camera p_camera = R p_world + t.
  scene.table.n_camera = camera_T_world.linear() * Eigen::Vector3f::UnitZ();
  scene.table.d_m = scene.table.n_camera.dot(camera_T_world.translation());
  return scene;
}

namespace {

class StaticScenario final : public Scenario {
 public:
  StaticScenario(ScenarioModel model, const StaticSceneParams& params)
      : models_{std::move(model)}, scene_(MakeStaticScene(models_.front().mesh_m, params)) {
    scenes_.push_back({1, params.n_frames, params.rate_hz, models_.front().name + " still on a table"});
  }
  [[nodiscard]] std::string_view name() const override { return "static"; }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return models_; }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return scenes_; }
  void Frame(std::size_t /*scene*/, int frame_index, ScenarioFrame& frame) const override {
    const ScenarioModel& model = models_.front();
    frame.timestamp_s = frame_index / scenes_.front().rate_hz;
    frame.objects.assign({SceneObject{&model.mesh_m, scene_.camera_T_model, Rgb8{128, 128, 128}, model.obj_id}});
    frame.planes.assign({scene_.table});
    frame.truth.assign({GroundTruthPose{model.obj_id, scene_.camera_T_model}});
    frame.light_camera_m.reset();
  }

 private:
  std::vector<ScenarioModel> models_;
  StaticScene scene_;
  std::vector<ScenarioScene> scenes_;
};

}  // namespace

std::unique_ptr<Scenario> MakeStaticScenario(ScenarioModel model, const StaticSceneParams& params) {
  return std::make_unique<StaticScenario>(std::move(model), params);
}

}  // namespace touchtrack
