// Synthetic scenes shared by the benchmarks.
#include "bench_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Geometry>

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

}  // namespace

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
