#include "touchtrack/sim/static_scene.h"

#include <numbers>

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

}  // namespace touchtrack
