#include "touchtrack/sim/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "point_triangle_distance.h"

#include "touchtrack/core/error.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

using Triangle = std::array<Eigen::Vector3d, 3>;

constexpr float kPi = std::numbers::pi_v<float>;

// The mug's axis up (−y in the camera), seen from `tilt_rad` above, turned by `yaw_rad`
// about its axis, its bottom centre at `t_camera`.
Pose MugPose(float tilt_rad, float yaw_rad, const Eigen::Vector3f& t_camera) {
  Pose camera_T_model = Pose::Identity();
  camera_T_model.linear() = (Eigen::AngleAxisf(0.5F * kPi + tilt_rad, Eigen::Vector3f::UnitX()) *
                             Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitZ()))
                                .toRotationMatrix();
  camera_T_model.translation() = t_camera;
  return camera_T_model;
}

std::vector<Triangle> CameraTriangles(const Mesh& mesh, const Pose& camera_T_model) {
  std::vector<Triangle> triangles;
  triangles.reserve(mesh.n_faces());
  for (const Eigen::Vector3i& f : mesh.faces) {
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      t[static_cast<std::size_t>(k)] =
          (camera_T_model * mesh.vertices[static_cast<std::size_t>(f[k])]).cast<double>();
    }
    triangles.push_back(t);
  }
  return triangles;
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Triangle& t) {
  return testing::PointTriangleDistance(p, t[0], t[1], t[2]);
}

// Möller–Trumbore: ray parameter t of origin + t · direction, or nullopt.
std::optional<double> RayTriangle(const Eigen::Vector3d& direction, const Triangle& t) {
  const Eigen::Vector3d e1 = t[1] - t[0];
  const Eigen::Vector3d e2 = t[2] - t[0];
  const Eigen::Vector3d h = direction.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return std::nullopt;
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d s = -t[0];  // origin at the camera centre
  const double u = inv_det * s.dot(h);
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = inv_det * direction.dot(q);
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  return inv_det * e2.dot(q);
}

Eigen::Vector3d RayDirection(const CameraIntrinsics& intrinsics, int x, int y) {
  return {(x - static_cast<double>(intrinsics.cx_px)) / intrinsics.fx_px,
          (y - static_cast<double>(intrinsics.cy_px)) / intrinsics.fy_px, 1.0};
}

// A mesh of the given camera-frame triangles (identity pose), unshared vertices.
Mesh TriangleMesh(const std::vector<std::array<Eigen::Vector3f, 3>>& triangles) {
  Mesh mesh;
  for (const auto& t : triangles) {
    const int base = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3f& p : t) mesh.vertices.push_back(p);
    mesh.faces.emplace_back(base, base + 1, base + 2);
  }
  return mesh;
}

// Intrinsics whose projection of the points below is exact: fx = fy = 256, z = 1.
CameraIntrinsics ExactIntrinsics() {
  CameraIntrinsics intrinsics;
  intrinsics.fx_px = 256.0F;
  intrinsics.fy_px = 256.0F;
  return intrinsics;
}
Eigen::Vector3f AtPixel(const CameraIntrinsics& intrinsics, float u_px, float v_px, float z_m = 1.0F) {
  return intrinsics.Unproject(u_px, v_px, z_m);
}

RenderedView RenderScene(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
                         const std::vector<GroundPlane>& planes = {}, const RenderParams& params = {}) {
  RenderedView view;
  Render(intrinsics, objects, planes, params, view);
  return view;
}

SceneObject Object(const Mesh& mesh, std::int32_t label, const Pose& camera_T_model = Pose::Identity()) {
  SceneObject object;
  object.mesh = &mesh;
  object.camera_T_model = camera_T_model;
  object.label = label;
  return object;
}

TEST(RendererTest, IdealDepthLiesOnTheMeshSurface) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Mesh mug = MakeMug();
  const std::array<Pose, 3> poses{MugPose(0.35F, 0.0F, {0.0F, 0.05F, 1.0F}),
                                  MugPose(0.9F, 2.0F, {0.05F, 0.0F, 0.6F}),
                                  MugPose(-0.2F, 4.0F, {-0.08F, 0.03F, 0.45F})};
  for (const Pose& pose : poses) {
    const RenderedView view = RenderScene(intrinsics, {Object(mug, 3, pose)});
    const std::vector<Triangle> triangles = CameraTriangles(mug, pose);
    std::vector<Eigen::AlignedBox3d> boxes;
    for (const Triangle& t : triangles) {
      Eigen::AlignedBox3d box(t[0]);
      box.extend(t[1]);
      box.extend(t[2]);
      boxes.push_back(box);
    }
    int n_hits = 0;
    double worst_m = 0.0;
    for (int y = 0; y < view.height_px; y += 2) {  // every other pixel keeps the brute force quick
      for (int x = 0; x < view.width_px; x += 2) {
        const float depth = view.depth_m[view.Index(x, y)];
        if (depth == 0.0F) continue;
        ++n_hits;
        ASSERT_EQ(view.labels[view.Index(x, y)], 3);
        ASSERT_NEAR(view.normals_camera[view.Index(x, y)].norm(), 1.0F, 1e-5F);
        const Eigen::Vector3d p = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), depth).cast<double>();
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < triangles.size(); ++i) {
          if (boxes[i].exteriorDistance(p) > 1e-3) continue;
          nearest = std::min(nearest, PointTriangleDistance(p, triangles[i]));
        }
        worst_m = std::max(worst_m, nearest);
      }
    }
    EXPECT_GT(n_hits, 300);
    EXPECT_LE(worst_m, 1e-4) << "a rendered point is off the surface";
  }
}

TEST(RendererTest, SilhouetteAndDepthMatchBruteForceRayCast) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Mesh mug = MakeMug();
  const Pose pose = MugPose(0.5F, 0.7F, {0.0F, 0.04F, 0.4F});
  const RenderedView view = RenderScene(intrinsics, {Object(mug, 1, pose)});
  const std::vector<Triangle> triangles = CameraTriangles(mug, pose);
  // Triangles bucketed by the 16 × 16 pixel tiles their image bounding box touches.
  constexpr int kTile = 16;
  const int n_tiles_x = (intrinsics.width_px + kTile - 1) / kTile;
  const int n_tiles_y = (intrinsics.height_px + kTile - 1) / kTile;
  std::vector<std::vector<std::size_t>> tiles(static_cast<std::size_t>(n_tiles_x * n_tiles_y));
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
    for (const Eigen::Vector3d& p : triangles[i]) {
      ASSERT_GT(p.z(), 0.1);
      const double u = intrinsics.fx_px * p.x() / p.z() + intrinsics.cx_px;
      const double v = intrinsics.fy_px * p.y() / p.z() + intrinsics.cy_px;
      min_x = std::min(min_x, u);
      max_x = std::max(max_x, u);
      min_y = std::min(min_y, v);
      max_y = std::max(max_y, v);
    }
    const int tx0 = std::clamp(static_cast<int>(std::floor(min_x - 1)) / kTile, 0, n_tiles_x - 1);
    const int tx1 = std::clamp(static_cast<int>(std::floor(max_x + 1)) / kTile, 0, n_tiles_x - 1);
    const int ty0 = std::clamp(static_cast<int>(std::floor(min_y - 1)) / kTile, 0, n_tiles_y - 1);
    const int ty1 = std::clamp(static_cast<int>(std::floor(max_y + 1)) / kTile, 0, n_tiles_y - 1);
    for (int ty = ty0; ty <= ty1; ++ty) {
      for (int tx = tx0; tx <= tx1; ++tx) tiles[static_cast<std::size_t>(ty * n_tiles_x + tx)].push_back(i);
    }
  }
  int n_samples = 0;
  int n_disagreements = 0;
  int n_mug_samples = 0;
  for (int y = 0; y < intrinsics.height_px; y += 3) {
    for (int x = 0; x < intrinsics.width_px; x += 3) {
      const Eigen::Vector3d direction = RayDirection(intrinsics, x, y);
      double nearest_t = std::numeric_limits<double>::infinity();
      for (const std::size_t i : tiles[static_cast<std::size_t>((y / kTile) * n_tiles_x + x / kTile)]) {
        const std::optional<double> t = RayTriangle(direction, triangles[i]);
        if (t && *t > 0.0) nearest_t = std::min(nearest_t, *t);
      }
      const float depth = view.depth_m[view.Index(x, y)];
      const bool ray_hit = std::isfinite(nearest_t);
      ++n_samples;
      n_mug_samples += ray_hit ? 1 : 0;
      if (ray_hit != (depth != 0.0F) || (ray_hit && std::abs(nearest_t - depth) > 1e-5)) ++n_disagreements;
    }
  }
  EXPECT_GT(n_mug_samples, 1000);
  EXPECT_LE(n_disagreements, n_samples / 1000) << n_disagreements << " of " << n_samples << " samples disagree";
}

// Two triangles sharing an edge: rendered one at a time, each pixel of the quad is covered
// by exactly one of them. Exactly projected vertices put pixel centres on the edges, so the
// fill rule decides; the outer edges follow the top-left rule too.
TEST(RendererTest, TrianglesSharingAnEdgeCoverEachPixelOnce) {
  const CameraIntrinsics intrinsics = ExactIntrinsics();
  const Eigen::Vector3f a = AtPixel(intrinsics, 100.0F, 100.0F);
  const Eigen::Vector3f b = AtPixel(intrinsics, 200.0F, 100.0F);
  const Eigen::Vector3f c = AtPixel(intrinsics, 200.0F, 180.0F);
  const Eigen::Vector3f d = AtPixel(intrinsics, 100.0F, 180.0F);
  // Both windings, so that the rule does not depend on orientation.
  for (const bool flip : {false, true}) {
    const Mesh first = TriangleMesh({flip ? std::array{a, c, b} : std::array{a, b, c}});
    const Mesh second = TriangleMesh({flip ? std::array{a, c, d} : std::array{a, d, c}});
    const RenderedView view_first = RenderScene(intrinsics, {Object(first, 1)});
    const RenderedView view_second = RenderScene(intrinsics, {Object(second, 2)});
    int n_on_diagonal = 0;
    for (int y = 0; y < intrinsics.height_px; ++y) {
      for (int x = 0; x < intrinsics.width_px; ++x) {
        const std::size_t i = view_first.Index(x, y);
        const int n_covering = (view_first.depth_m[i] != 0.0F ? 1 : 0) + (view_second.depth_m[i] != 0.0F ? 1 : 0);
        const bool in_quad = x >= 100 && x < 200 && y >= 100 && y < 180;  // top-left rule on the outer edges
        ASSERT_EQ(n_covering, in_quad ? 1 : 0) << "pixel (" << x << ", " << y << ")";
        if (in_quad && 5 * (y - 100) == 4 * (x - 100)) ++n_on_diagonal;
      }
    }
    EXPECT_EQ(n_on_diagonal, 20);  // pixel centres exactly on the shared edge were decided by the rule
  }
  // A tilted quad of random vertices: no overlap anywhere, no gap inside.
  std::mt19937 random(7);
  std::uniform_real_distribution<float> jitter(-30.0F, 30.0F);
  std::uniform_real_distribution<float> depth(0.5F, 2.0F);
  const CameraIntrinsics kinect = CameraIntrinsics::KinectV1();
  for (int trial = 0; trial < 8; ++trial) {
    const std::array<Eigen::Vector2f, 4> corners{
        Eigen::Vector2f(200.0F + jitter(random), 150.0F + jitter(random)),
        Eigen::Vector2f(420.0F + jitter(random), 150.0F + jitter(random)),
        Eigen::Vector2f(420.0F + jitter(random), 330.0F + jitter(random)),
        Eigen::Vector2f(200.0F + jitter(random), 330.0F + jitter(random))};
    // A plane through the corners' rays: z varies across the quad.
    const Eigen::Vector3f n = Eigen::Vector3f(0.3F * jitter(random) / 30.0F, 0.3F * jitter(random) / 30.0F, 1.0F);
    const float offset = depth(random);
    std::array<Eigen::Vector3f, 4> p;
    for (std::size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3f ray = kinect.Unproject(corners[k].x(), corners[k].y(), 1.0F);
      p[k] = ray * (offset / n.dot(ray));
    }
    const Mesh first = TriangleMesh({std::array{p[0], p[1], p[2]}});
    const Mesh second = TriangleMesh({std::array{p[0], p[2], p[3]}});
    const RenderedView view_first = RenderScene(kinect, {Object(first, 1)});
    const RenderedView view_second = RenderScene(kinect, {Object(second, 2)});
    std::array<Eigen::Vector2d, 4> image;
    for (std::size_t k = 0; k < 4; ++k) image[k] = kinect.Project(p[k]).cast<double>();
    for (int y = 0; y < kinect.height_px; ++y) {
      for (int x = 0; x < kinect.width_px; ++x) {
        const std::size_t i = view_first.Index(x, y);
        const int n_covering = (view_first.depth_m[i] != 0.0F ? 1 : 0) + (view_second.depth_m[i] != 0.0F ? 1 : 0);
        ASSERT_LE(n_covering, 1) << "trial " << trial << ": pixel (" << x << ", " << y << ") drawn twice";
        // Signed distances to the quad's outer edges (the corners are clockwise on screen).
        double inside_margin = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < 4; ++k) {
          const Eigen::Vector2d e = image[(k + 1) % 4] - image[k];
          const Eigen::Vector2d q = Eigen::Vector2d(x, y) - image[k];
          inside_margin = std::min(inside_margin, (e.x() * q.y() - e.y() * q.x()) / e.norm());
        }
        if (inside_margin > 1e-3) {
          ASSERT_EQ(n_covering, 1) << "trial " << trial << ": gap at (" << x << ", " << y << ")";
        }
        if (inside_margin < -1e-3) {
          ASSERT_EQ(n_covering, 0) << "trial " << trial << ": outside drawn at (" << x << ", " << y << ")";
        }
      }
    }
  }
}

TEST(RendererTest, NearPlaneClipsTrianglesAndKeepsTheFarPart) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  RenderParams params;
  params.near_m = 0.2F;
  // One corner nearer than the near plane (clipped to a quad), or two, one of them behind
  // the camera (clipped to a triangle).
  const std::array<std::array<Eigen::Vector3f, 3>, 2> cases{
      std::array{Eigen::Vector3f(-0.05F, -0.05F, 0.05F), Eigen::Vector3f(0.3F, 0.0F, 0.6F), Eigen::Vector3f(0.0F, 0.3F, 0.6F)},
      std::array{Eigen::Vector3f(-0.1F, -0.1F, -0.5F), Eigen::Vector3f(0.1F, -0.05F, -0.2F), Eigen::Vector3f(0.05F, 0.1F, 0.8F)}};
  for (const auto& corners : cases) {
    for (int rotation = 0; rotation < 3; ++rotation) {  // every corner order: every clip path
      std::array<Eigen::Vector3f, 3> t = corners;
      std::rotate(t.begin(), t.begin() + rotation, t.end());
      const Mesh mesh = TriangleMesh({t});
      const RenderedView view = RenderScene(intrinsics, {Object(mesh, 5)}, {}, params);
      const Triangle triangle{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>()};
      int n_hits = 0;
      int n_samples = 0;
      int n_disagreements = 0;
      for (int y = 0; y < view.height_px; ++y) {
        for (int x = 0; x < view.width_px; ++x) {
          const float depth = view.depth_m[view.Index(x, y)];
          if (depth != 0.0F) {
            ++n_hits;
            ASSERT_GE(depth, params.near_m * (1.0F - 1e-5F));
          }
          const std::optional<double> ray_t = RayTriangle(RayDirection(intrinsics, x, y), triangle);
          const bool expected = ray_t && *ray_t >= params.near_m;
          ++n_samples;
          if (expected != (depth != 0.0F) || (expected && std::abs(*ray_t - depth) > 1e-5 * *ray_t)) {
            ++n_disagreements;
          }
        }
      }
      EXPECT_GT(n_hits, 100);
      EXPECT_LE(n_disagreements, n_samples / 1000);
    }
  }
  // Entirely nearer than the near plane: nothing.
  const Mesh near_mesh = TriangleMesh({std::array{Eigen::Vector3f(-0.1F, 0.0F, 0.1F), Eigen::Vector3f(0.1F, 0.0F, 0.1F),
                                                  Eigen::Vector3f(0.0F, 0.1F, 0.15F)}});
  const RenderedView view = RenderScene(intrinsics, {Object(near_mesh, 5)}, {}, params);
  EXPECT_TRUE(std::all_of(view.depth_m.begin(), view.depth_m.end(), [](float d) { return d == 0.0F; }));
}

TEST(RendererTest, TiltedPlaneDepthIsTheRayPlaneIntersection) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  GroundPlane plane;
  plane.n_camera = Eigen::Vector3f(0.2F, -1.0F, -0.4F).normalized();
  plane.d_m = -0.4F;
  plane.label = -2;
  const RenderedView view = RenderScene(intrinsics, {}, {plane});
  const RenderParams params;
  const Eigen::Vector3d n = plane.n_camera.cast<double>();
  int n_hits = 0;
  std::array<int, 2> n_albedo{0, 0};
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const std::size_t i = view.Index(x, y);
      const Eigen::Vector3d ray = RayDirection(intrinsics, x, y);
      const double t = plane.d_m / n.dot(ray);
      // Float round-off of n · r grows as the ray grazes the plane (its condition number);
      // at the horizon itself hit or miss is round-off.
      const double condition = (std::abs(n.x() * ray.x()) + std::abs(n.y() * ray.y()) + std::abs(n.z())) /
                               std::abs(n.dot(ray));
      if (condition > 1e4) continue;
      if (t > 0.0 && t >= params.near_m) {
        ++n_hits;
        ASSERT_NEAR(view.depth_m[i], t, 1e-6 * t * condition) << "pixel (" << x << ", " << y << ")";
        ASSERT_EQ(view.labels[i], -2);
        const Eigen::Vector3f& normal = view.normals_camera[i];
        ASSERT_NEAR(normal.norm(), 1.0F, 1e-6F);
        ASSERT_LT(normal.cast<double>().dot(ray), 0.0) << "normal faces away from the camera";
        n_albedo[0] += view.color.pixels[i].r > 0 ? 1 : 0;
      } else {
        ASSERT_EQ(view.depth_m[i], 0.0F);
        ASSERT_EQ(view.labels[i], -1);
        ASSERT_EQ(view.color.pixels[i], (Rgb8{0, 0, 0}));
        ASSERT_EQ(view.normals_camera[i], Eigen::Vector3f::Zero());
      }
    }
  }
  EXPECT_GT(n_hits, 10000);
  EXPECT_LT(n_hits, view.width_px * view.height_px);  // the horizon is in view
  // Both checker albedos appear: shaded with the same normal and nearly the same light, the
  // two tiles differ in colour along a row.
  std::vector<Rgb8> row_colors;
  for (int x = 0; x < view.width_px; ++x) row_colors.push_back(view.color.pixels[view.Index(x, view.height_px - 1)]);
  const auto [lo, hi] = std::minmax_element(row_colors.begin(), row_colors.end(),
                                            [](Rgb8 l, Rgb8 r) { return l.r < r.r; });
  EXPECT_GT(hi->r - lo->r, 10);
  (void)n_albedo;
}

TEST(RendererTest, NearerObjectHidesFartherOneWhateverTheOrder) {
  const CameraIntrinsics intrinsics = ExactIntrinsics();
  const auto quad = [&](float u0, float v0, float u1, float v1, float z) {
    const Eigen::Vector3f a = AtPixel(intrinsics, u0, v0, z);
    const Eigen::Vector3f b = AtPixel(intrinsics, u1, v0, z);
    const Eigen::Vector3f c = AtPixel(intrinsics, u1, v1, z);
    const Eigen::Vector3f d = AtPixel(intrinsics, u0, v1, z);
    return TriangleMesh({std::array{a, b, c}, std::array{a, c, d}});
  };
  const Mesh near_quad = quad(100.0F, 100.0F, 300.0F, 300.0F, 1.0F);
  const Mesh far_quad = quad(200.0F, 200.0F, 400.0F, 400.0F, 2.0F);
  GroundPlane wall;
  wall.n_camera = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  wall.d_m = 3.0F;
  wall.label = -2;
  const RenderedView near_first = RenderScene(intrinsics, {Object(near_quad, 1), Object(far_quad, 2)}, {wall});
  const RenderedView far_first = RenderScene(intrinsics, {Object(far_quad, 2), Object(near_quad, 1)}, {wall});
  EXPECT_EQ(near_first.depth_m, far_first.depth_m);
  EXPECT_EQ(near_first.labels, far_first.labels);
  EXPECT_EQ(near_first.color, far_first.color);
  for (int y = 0; y < intrinsics.height_px; ++y) {
    for (int x = 0; x < intrinsics.width_px; ++x) {
      const std::size_t i = near_first.Index(x, y);
      const bool in_near = x >= 100 && x < 300 && y >= 100 && y < 300;
      const bool in_far = x >= 200 && x < 400 && y >= 200 && y < 400;
      const int label = in_near ? 1 : (in_far ? 2 : -2);
      const float depth = in_near ? 1.0F : (in_far ? 2.0F : 3.0F);
      ASSERT_EQ(near_first.labels[i], label) << "pixel (" << x << ", " << y << ")";
      ASSERT_NEAR(near_first.depth_m[i], depth, 1e-6F) << "pixel (" << x << ", " << y << ")";
    }
  }
  // The view is reused: a second render into it equals a fresh one.
  RenderedView reused = near_first;
  Render(intrinsics, {Object(far_quad, 2)}, {}, RenderParams{}, reused);
  const RenderedView fresh = RenderScene(intrinsics, {Object(far_quad, 2)});
  EXPECT_EQ(reused.depth_m, fresh.depth_m);
  EXPECT_EQ(reused.labels, fresh.labels);
  EXPECT_EQ(reused.normals_camera, fresh.normals_camera);
  EXPECT_EQ(reused.color, fresh.color);
}

TEST(RendererTest, FacesTowardsTheLightAreBrighterAndVertexColoursAreUsed) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  RenderParams params;
  params.light_x_m = 0.0F;
  params.light_y_m = 0.0F;
  params.light_z_m = 0.0F;  // at the camera
  params.ambient = 0.2F;
  params.light_intensity = 0.8F;
  // A square facing the camera (and the light) and one turned 75° away from it.
  const auto square = [](const Eigen::Vector3f& centre, float yaw_rad) {
    const Eigen::Matrix3f rotation = Eigen::AngleAxisf(yaw_rad, Eigen::Vector3f::UnitY()).toRotationMatrix();
    const float h = 0.05F;
    const Eigen::Vector3f a = centre + rotation * Eigen::Vector3f(-h, -h, 0.0F);
    const Eigen::Vector3f b = centre + rotation * Eigen::Vector3f(h, -h, 0.0F);
    const Eigen::Vector3f c = centre + rotation * Eigen::Vector3f(h, h, 0.0F);
    const Eigen::Vector3f d = centre + rotation * Eigen::Vector3f(-h, h, 0.0F);
    return TriangleMesh({std::array{a, b, c}, std::array{a, c, d}});
  };
  const Mesh facing = square({-0.15F, 0.0F, 1.0F}, 0.0F);
  const Mesh turned = square({0.15F, 0.0F, 1.0F}, 1.3F);
  SceneObject facing_object = Object(facing, 1);
  SceneObject turned_object = Object(turned, 2);
  facing_object.albedo = turned_object.albedo = Rgb8{200, 200, 200};
  const RenderedView view = RenderScene(intrinsics, {facing_object, turned_object}, {}, params);
  const Eigen::Vector2f facing_px = intrinsics.Project({-0.15F, 0.0F, 1.0F});
  const Eigen::Vector2f turned_px = intrinsics.Project({0.15F, 0.0F, 1.0F});
  const std::size_t facing_i = view.Index(static_cast<int>(std::lround(facing_px.x())), static_cast<int>(std::lround(facing_px.y())));
  const std::size_t turned_i = view.Index(static_cast<int>(std::lround(turned_px.x())), static_cast<int>(std::lround(turned_px.y())));
  ASSERT_EQ(view.labels[facing_i], 1);
  ASSERT_EQ(view.labels[turned_i], 2);
  EXPECT_GT(view.color.pixels[facing_i].r, view.color.pixels[turned_i].r + 50);
  // Analytic Lambert at the facing square's centre pixel: n = −z, l towards the camera.
  const float depth = view.depth_m[facing_i];
  const Eigen::Vector3f p = intrinsics.Unproject(std::round(facing_px.x()), std::round(facing_px.y()), depth);
  const float cos_incidence = (-p).normalized().dot(Eigen::Vector3f(0.0F, 0.0F, -1.0F));
  const float expected = 200.0F * (params.ambient + params.light_intensity * cos_incidence);
  EXPECT_NEAR(view.color.pixels[facing_i].r, expected, 1.0F);
  EXPECT_NEAR(view.normals_camera[facing_i].z(), -1.0F, 1e-6F);

  // Vertex colours, when present, replace the albedo (and are interpolated).
  Mesh red = facing;
  red.colors.assign(red.n_vertices(), Rgb8{250, 10, 10});
  const RenderedView red_view = RenderScene(intrinsics, {Object(red, 1)}, {}, params);
  const Rgb8 c = red_view.color.pixels[facing_i];
  EXPECT_GT(c.r, 150);
  EXPECT_LT(c.g, 15);
  EXPECT_EQ(c.g, c.b);
  // Light clamps to 255.
  params.ambient = 1.0F;
  params.light_intensity = 2.0F;
  const RenderedView bright = RenderScene(intrinsics, {Object(red, 1)}, {}, params);
  EXPECT_EQ(bright.color.pixels[facing_i].r, 255);
}

TEST(RendererTest, VertexNormalsAreInterpolatedAndFaceTheCamera) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  // The mug has vertex normals: at every hit pixel the normal is unit and faces the camera.
  const Mesh mug = MakeMug();
  ASSERT_TRUE(mug.HasNormals());
  const RenderedView view = RenderScene(intrinsics, {Object(mug, 1, MugPose(0.4F, 1.0F, {0.0F, 0.03F, 0.5F}))});
  int n_hits = 0;
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const std::size_t i = view.Index(x, y);
      if (view.depth_m[i] == 0.0F) continue;
      ++n_hits;
      const Eigen::Vector3f p = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), view.depth_m[i]);
      ASSERT_NEAR(view.normals_camera[i].norm(), 1.0F, 1e-5F);
      ASSERT_LE(view.normals_camera[i].dot(p), 0.0F);
    }
  }
  EXPECT_GT(n_hits, 1000);
}

TEST(RendererTest, DepthOnlyRenderEqualsTheFullRendersDepth) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Mesh mug = MakeMug();
  // A triangle through the near plane (clipped), the mug, a table and a wall.
  const Mesh clipped = TriangleMesh({std::array{Eigen::Vector3f(-0.3F, 0.1F, 0.02F), Eigen::Vector3f(0.3F, 0.1F, 0.9F),
                                                Eigen::Vector3f(0.0F, 0.3F, 0.9F)}});
  GroundPlane table;  // below the mug, not in the top rows
  table.n_camera = Eigen::Vector3f(0.0F, -0.9F, -0.3F).normalized();
  table.d_m = -0.5F;
  GroundPlane wall;  // x + 0.2 z = 0.3: in front of the camera right of x = −0.2 z only
  wall.n_camera = Eigen::Vector3f(1.0F, 0.0F, 0.2F);
  wall.d_m = 0.3F;
  wall.label = -3;
  const std::vector<SceneObject> objects{Object(mug, 1, MugPose(0.35F, 0.5F, {0.0F, 0.05F, 0.7F})), Object(clipped, 2)};
  const std::vector<GroundPlane> planes{table, wall};
  RenderedView full;
  Render(intrinsics, objects, planes, RenderParams{}, full);
  RenderedView depth_only = full;  // reused: stale attributes must go, depth must be rewritten
  std::fill(depth_only.depth_m.begin(), depth_only.depth_m.end(), 7.0F);
  RenderDepth(intrinsics, objects, planes, RenderParams{}, depth_only);
  EXPECT_EQ(depth_only.width_px, intrinsics.width_px);
  EXPECT_EQ(depth_only.height_px, intrinsics.height_px);
  EXPECT_EQ(depth_only.depth_m, full.depth_m);  // bit for bit
  EXPECT_TRUE(depth_only.normals_camera.empty());
  EXPECT_TRUE(depth_only.labels.empty());
  EXPECT_TRUE(depth_only.color.empty());
  // Every kind of pixel is there: mug, clipped triangle, both planes, nothing.
  std::set<std::int32_t> labels(full.labels.begin(), full.labels.end());
  EXPECT_EQ(labels, (std::set<std::int32_t>{-3, -2, -1, 1, 2}));
  // A full render into the depth-only view gives the full view again.
  Render(intrinsics, objects, planes, RenderParams{}, depth_only);
  EXPECT_EQ(depth_only.labels, full.labels);
  EXPECT_EQ(depth_only.normals_camera, full.normals_camera);
  EXPECT_EQ(depth_only.color, full.color);
}

TEST(RendererTest, RejectsNullMeshesBadFaceIndicesAndBadIntrinsics) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  RenderedView view;
  const Mesh good = TriangleMesh({std::array{Eigen::Vector3f(0.0F, 0.0F, 1.0F), Eigen::Vector3f(0.1F, 0.0F, 1.0F),
                                             Eigen::Vector3f(0.0F, 0.1F, 1.0F)}});
  const auto message = [&](const std::vector<SceneObject>& objects, const CameraIntrinsics& k) -> std::string {
    try {
      Render(k, objects, {}, RenderParams{}, view);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  SceneObject null_object;
  EXPECT_EQ(message({null_object}, intrinsics), "render: object 0: SceneObject::mesh is null; expected a mesh");
  Mesh bad = good;
  bad.faces.emplace_back(0, 1, 3);
  EXPECT_EQ(message({Object(good, 1), Object(bad, 2)}, intrinsics),
            "render: object 1: face 1 has vertex index 3; expected an index in [0, 3)");
  bad.faces.back() = Eigen::Vector3i(-1, 1, 2);
  EXPECT_EQ(message({Object(bad, 2)}, intrinsics),
            "render: object 0: face 1 has vertex index -1; expected an index in [0, 3)");
  Mesh bad_normals = good;
  bad_normals.normals.assign(2, Eigen::Vector3f::UnitZ());
  EXPECT_EQ(message({Object(bad_normals, 2)}, intrinsics),
            "render: object 0: the mesh has 2 normals for 3 vertices; expected none or one per vertex");
  CameraIntrinsics bad_intrinsics = intrinsics;
  bad_intrinsics.fx_px = -1.0F;
  const std::optional<std::string> problem = bad_intrinsics.Problem();
  ASSERT_TRUE(problem.has_value());
  std::string expected = "render: intrinsics: ";
  expected += *problem;
  EXPECT_EQ(message({Object(good, 1)}, bad_intrinsics), expected);
}

}  // namespace
}  // namespace touchtrack
