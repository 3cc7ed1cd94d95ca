#include "touchtrack/scene/normal_estimation.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

// Points on a sphere (Fibonacci lattice) with their analytic outward normals.
void Sphere(int n, float radius_m, const Eigen::Vector3f& centre, std::vector<Eigen::Vector3f>& points,
            std::vector<Eigen::Vector3f>& normals) {
  const float golden = kPi * (3.0F - std::sqrt(5.0F));
  for (int i = 0; i < n; ++i) {
    const float z = 1.0F - 2.0F * (static_cast<float>(i) + 0.5F) / static_cast<float>(n);
    const float r = std::sqrt(1.0F - z * z);
    const float phi = golden * static_cast<float>(i);
    const Eigen::Vector3f n_unit(r * std::cos(phi), r * std::sin(phi), z);
    points.push_back(centre + radius_m * n_unit);
    normals.push_back(n_unit);
  }
}

TEST(NormalEstimationTest, SphereNormalsAreRadialAndOutward) {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> truth;
  const Eigen::Vector3f centre(0.1F, -0.2F, 0.7F);
  Sphere(3000, 0.05F, centre, points, truth);
  const std::vector<Eigen::Vector3f> normals = EstimateNormalsPca(points);
  ASSERT_EQ(normals.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_NEAR(normals[i].norm(), 1.0F, 1e-4F);
    EXPECT_GT(normals[i].dot(truth[i]), 0.99F) << "point " << i;
  }
}

// Points on the six faces of a cube (a grid per face, edges shared) with the face normal;
// points on an edge get the sum of their faces' normals, normalised (any outward blend).
TEST(NormalEstimationTest, CubeNormalsAreOutwardAndFlatAwayFromEdges) {
  const int n_per_side = 25;
  const float half_m = 0.05F;
  const float spacing_m = 2.0F * half_m / static_cast<float>(n_per_side - 1);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < n_per_side; ++i) {
    for (int j = 0; j < n_per_side; ++j) {
      for (int l = 0; l < n_per_side; ++l) {
        const bool on_surface = i == 0 || j == 0 || l == 0 || i == n_per_side - 1 || j == n_per_side - 1 ||
                                l == n_per_side - 1;
        if (!on_surface) continue;
        points.emplace_back(-half_m + spacing_m * static_cast<float>(i), -half_m + spacing_m * static_cast<float>(j),
                            -half_m + spacing_m * static_cast<float>(l));
      }
    }
  }
  const std::vector<Eigen::Vector3f> normals = EstimateNormalsPca(points);
  ASSERT_EQ(normals.size(), points.size());
  const float near_edge_m = half_m - 2.5F * spacing_m;
  int n_flat = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    // Outward: away from the cube's centre (true for every outward normal of a convex body).
    EXPECT_GT(normals[i].dot(p), 0.0F) << "point " << i << " (" << p.transpose() << ")";
    // Far from every edge, the normal is the face normal.
    const Eigen::Vector3f a = p.cwiseAbs();
    int n_at_face = 0;
    int axis = 0;
    for (int d = 0; d < 3; ++d) {
      if (a[d] > half_m - 1e-6F) {
        ++n_at_face;
        axis = d;
      }
    }
    if (n_at_face != 1) continue;
    bool far_from_edges = true;
    for (int d = 0; d < 3; ++d) {
      if (d != axis && a[d] > near_edge_m) far_from_edges = false;
    }
    if (!far_from_edges) continue;
    Eigen::Vector3f face_normal = Eigen::Vector3f::Zero();
    face_normal[axis] = p[axis] > 0.0F ? 1.0F : -1.0F;
    EXPECT_GT(normals[i].dot(face_normal), 0.999F) << "point " << i;
    ++n_flat;
  }
  EXPECT_GT(n_flat, 6 * 300);
}

// A torus is concave on its inside (around the hole): there the outward normal points
// towards the axis, i.e. towards the centroid, so only propagation gets it right.
TEST(NormalEstimationTest, TorusConcaveSideKeepsOutwardNormals) {
  const float major_m = 0.06F;
  const float minor_m = 0.02F;
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> truth;
  const int n_around = 120;
  const int n_tube = 40;
  for (int i = 0; i < n_around; ++i) {
    const float theta = 2.0F * kPi * static_cast<float>(i) / static_cast<float>(n_around);
    const Eigen::Vector3f radial(std::cos(theta), std::sin(theta), 0.0F);
    for (int j = 0; j < n_tube; ++j) {
      const float phi = 2.0F * kPi * (static_cast<float>(j) + 0.5F * static_cast<float>(i % 2)) /
                        static_cast<float>(n_tube);
      const Eigen::Vector3f n_unit = std::cos(phi) * radial + std::sin(phi) * Eigen::Vector3f::UnitZ();
      points.push_back(major_m * radial + minor_m * n_unit);
      truth.push_back(n_unit);
    }
  }
  const std::vector<Eigen::Vector3f> normals = EstimateNormalsPca(points);
  int n_inner = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_GT(normals[i].dot(truth[i]), 0.98F) << "point " << i << " (" << points[i].transpose() << ")";
    if (points[i].head<2>().norm() < major_m - 0.5F * minor_m) ++n_inner;  // the concave side
  }
  EXPECT_GT(n_inner, 0);
}

TEST(NormalEstimationTest, DisconnectedPartsAreEachOrientedOutward) {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> truth;
  Sphere(800, 0.03F, Eigen::Vector3f(-0.2F, 0.0F, 0.0F), points, truth);
  Sphere(800, 0.03F, Eigen::Vector3f(0.2F, 0.0F, 0.0F), points, truth);
  const std::vector<Eigen::Vector3f> normals = EstimateNormalsPca(points);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_GT(normals[i].dot(truth[i]), 0.98F) << "point " << i;
}

TEST(NormalEstimationTest, FewerThanThreePointsIsAnError) {
  const std::vector<Eigen::Vector3f> two = {Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitX()};
  try {
    (void)EstimateNormalsPca(two);
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "fewer than 3 points; expected at least 3 to estimate normals");
  }
}

TEST(NormalEstimationTest, ThreePointsGiveThePlaneNormal) {
  const std::vector<Eigen::Vector3f> three = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0),
                                              Eigen::Vector3f(-1, -1, 0)};
  const std::vector<Eigen::Vector3f> normals = EstimateNormalsPca(three);
  ASSERT_EQ(normals.size(), 3U);
  for (const Eigen::Vector3f& n : normals) EXPECT_NEAR(std::abs(n.z()), 1.0F, 1e-5F);
  // Consistent with each other.
  EXPECT_GT(normals[0].dot(normals[1]), 0.0F);
  EXPECT_GT(normals[0].dot(normals[2]), 0.0F);
}

TEST(NormalEstimationTest, DeterministicAcrossRuns) {
  std::mt19937 rng(4);
  std::normal_distribution<float> noise(0.0F, 1.0F);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 1000; ++i) {
    points.push_back(Eigen::Vector3f(noise(rng), noise(rng), noise(rng)).normalized() * 0.04F);
  }
  EXPECT_EQ(EstimateNormalsPca(points), EstimateNormalsPca(points));
}

}  // namespace
}  // namespace touchtrack
