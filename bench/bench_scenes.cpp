// Synthetic scenes shared by the benchmarks.
#include "bench_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack::bench {
namespace {

struct Box {
  Eigen::Vector3f min_world;
  Eigen::Vector3f max_world;
};

// Ray parameter of the nearest hit with an axis-aligned box (slab method), or +inf.
float HitBox(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, const Box& box) {
  float t_near = 0.0F;
  float t_far = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    const float inverse = 1.0F / direction[a];
    float t0 = (box.min_world[a] - origin[a]) * inverse;
    float t1 = (box.max_world[a] - origin[a]) * inverse;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far ? t_near : std::numeric_limits<float>::infinity();
}

// The world's camera of TabletopFrame: 0.9 m above the table, 0.8 m in front of it,
// looking at the table centre. Columns: camera x (right), y (down), z (forward).
Pose TabletopWorldFromCamera() {
  const Eigen::Vector3f eye_world(0.0F, -0.8F, 0.9F);
  const Eigen::Vector3f forward = (Eigen::Vector3f::Zero() - eye_world).normalized();
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  Pose world_T_camera = Pose::Identity();
  world_T_camera.linear().col(0) = right;
  world_T_camera.linear().col(1) = down;
  world_T_camera.linear().col(2) = forward;
  world_T_camera.translation() = eye_world;
  return world_T_camera;
}

// A closed box mesh from min to max (12 triangles, counter-clockwise from outside).
Mesh BoxMesh(const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) != 0 ? max.x() : min.x(), (i & 2) != 0 ? max.y() : min.y(),
                               (i & 4) != 0 ? max.z() : min.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.emplace_back(q[0], q[1], q[2]);
    mesh.faces.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

// The plane n · p = d of the world plane n_world · p = d_world, in the camera frame.
GroundPlane PlaneInCamera(const Pose& camera_T_world, const Eigen::Vector3f& n_world, float d_world) {
  GroundPlane plane;
  plane.n_camera = camera_T_world.linear() * n_world;
  plane.d_m = d_world + plane.n_camera.dot(camera_T_world.translation());
  return plane;
}

}  // namespace

TabletopScene::TabletopScene() {
  const Pose camera_T_world = TabletopWorldFromCamera().inverse();
  const std::array<Box, 4> boxes = {{
      {{-0.30F, -0.10F, 0.00F}, {-0.15F, 0.05F, 0.20F}},
      {{-0.05F, -0.05F, 0.00F}, {0.08F, 0.10F, 0.10F}},
      {{0.15F, 0.05F, 0.00F}, {0.25F, 0.30F, 0.15F}},
      {{0.05F, -0.30F, 0.00F}, {0.12F, -0.22F, 0.25F}},
  }};
  meshes.reserve(boxes.size() + 1);
  for (const Box& box : boxes) meshes.push_back(BoxMesh(box.min_world, box.max_world));
  meshes.push_back(MakeMug());
  const std::array<Rgb8, 4> box_colors{{{200, 60, 50}, {60, 160, 70}, {220, 200, 60}, {90, 90, 200}}};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    objects.push_back(SceneObject{&meshes[i], camera_T_world, box_colors[i], static_cast<std::int32_t>(i + 1)});
  }
  Pose world_T_mug = Pose::Identity();
  world_T_mug.translation() = Eigen::Vector3f(-0.12F, -0.22F, 0.0F);
  objects.push_back(SceneObject{&meshes.back(), camera_T_world * world_T_mug, Rgb8{}, 5});
  planes.push_back(PlaneInCamera(camera_T_world, Eigen::Vector3f::UnitZ(), 0.0F));  // the table top, z = 0
  GroundPlane wall = PlaneInCamera(camera_T_world, -Eigen::Vector3f::UnitY(), -1.5F);  // y = 1.5
  wall.albedo_a = Rgb8{200, 200, 190};
  wall.albedo_b = Rgb8{180, 180, 175};
  wall.checker_size_m = 0.5F;
  wall.label = -3;
  planes.push_back(wall);
}

MugOnTableScene::MugOnTableScene() : mug(MakeMug()) {
  // Camera 1 m from the mug, looking 20° down at it; the mug's +z axis is the world's up.
  Pose camera_T_model = Pose::Identity();
  camera_T_model.linear() =
      Eigen::AngleAxisf(0.5F * 3.14159265F + 0.35F, Eigen::Vector3f::UnitX()).toRotationMatrix();
  camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.05F, 1.0F);
  objects.push_back(SceneObject{&mug, camera_T_model, Rgb8{128, 128, 128}, 1});
  // The table: the plane through the mug's bottom with its normal along the mug's axis.
  GroundPlane table;
  table.n_camera = camera_T_model.linear() * Eigen::Vector3f::UnitZ();
  table.d_m = table.n_camera.dot(camera_T_model.translation());
  planes.push_back(table);
}

// World: table top at z = 0 (1.2 m × 0.8 m, centred at the origin), a wall at y = 1.5 m;
// the camera 0.9 m above the table, 0.8 m in front of it, looking at the table centre.
// Depth in mm (Kinect quantisation), about 2 % dropouts, no data beyond 4.5 m.
RgbdFrame TabletopFrame() {
  RgbdFrame frame;
  frame.intrinsics = CameraIntrinsics::KinectV1();
  frame.depth = DepthImage(640, 480);
  frame.depth_unit_m = 0.001F;

  const Eigen::Vector3f eye_world(0.0F, -0.8F, 0.9F);
  const Eigen::Vector3f forward = (Eigen::Vector3f::Zero() - eye_world).normalized();  // camera z
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();  // camera x
  const Eigen::Vector3f down = forward.cross(right);                                   // camera y
  Eigen::Matrix3f world_R_camera;
  world_R_camera << right, down, forward;

  const std::array<Box, 4> boxes = {{
      {{-0.30F, -0.10F, 0.00F}, {-0.15F, 0.05F, 0.20F}},
      {{-0.05F, -0.05F, 0.00F}, {0.08F, 0.10F, 0.10F}},
      {{0.15F, 0.05F, 0.00F}, {0.25F, 0.30F, 0.15F}},
      {{0.05F, -0.30F, 0.00F}, {0.12F, -0.22F, 0.25F}},
  }};
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3f ray_camera = frame.intrinsics.Unproject(static_cast<float>(u), static_cast<float>(v), 1.0F);
      const Eigen::Vector3f direction = world_R_camera * ray_camera;
      float t = std::numeric_limits<float>::infinity();
      if (direction.z() < 0.0F) {  // the table top
        const float t_table = -eye_world.z() / direction.z();
        const Eigen::Vector3f hit = eye_world + t_table * direction;
        if (std::abs(hit.x()) <= 0.6F && std::abs(hit.y()) <= 0.4F) t = t_table;
        else if (hit.z() > -0.75F) t = std::min(t, (-0.75F - eye_world.z()) / direction.z());  // floor
      }
      if (direction.y() > 0.0F) t = std::min(t, (1.5F - eye_world.y()) / direction.y());  // wall
      for (const Box& box : boxes) t = std::min(t, HitBox(eye_world, direction, box));
      const float z_m = t;  // ray_camera has z = 1, so the ray parameter is the depth
      if (!std::isfinite(z_m) || z_m > 4.5F || uniform(rng) < 0.02F) continue;
      frame.depth.at(u, v) = static_cast<std::uint16_t>(std::lround(z_m * 1000.0F));
    }
  }
  return frame;
}

}  // namespace touchtrack::bench
