#include <random>

#include <gtest/gtest.h>

#include "touchtrack/core/mesh.h"

namespace touchtrack {
namespace {

TEST(MeshGeometryTest, BoundingBoxSpansThePoints) {
  const AxisAlignedBox box = BoundingBox({{1.0F, -2.0F, 3.0F}, {-1.0F, 4.0F, 0.5F}, {0.0F, 0.0F, 0.0F}});
  EXPECT_EQ(box.min, Eigen::Vector3f(-1.0F, -2.0F, 0.0F));
  EXPECT_EQ(box.max, Eigen::Vector3f(1.0F, 4.0F, 3.0F));
  EXPECT_EQ(box.Size(), Eigen::Vector3f(2.0F, 6.0F, 3.0F));
  EXPECT_EQ(BoundingBox({}).Size(), Eigen::Vector3f::Zero());
}

TEST(MeshGeometryTest, DiameterOfLargeSetsMatchesBruteForce) {
  std::mt19937 rng(11);
  std::normal_distribution<float> gauss(0.0F, 1.0F);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 4500; ++i) {  // just past the exact-path limit of 4096
    // An anisotropic blob, so the diameter direction is not axis-aligned by construction.
    points.emplace_back(0.3F * gauss(rng), 0.1F * gauss(rng) + 0.05F * gauss(rng), 0.2F * gauss(rng));
  }
  float exact_sq = 0.0F;
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) exact_sq = std::max(exact_sq, (points[i] - points[j]).squaredNorm());
  }
  EXPECT_NEAR(Diameter(points), std::sqrt(exact_sq), 1e-3F * std::sqrt(exact_sq));
  // A small set takes the exact path.
  EXPECT_FLOAT_EQ(Diameter({{0.0F, 0.0F, 0.0F}, {3.0F, 4.0F, 0.0F}, {1.0F, 1.0F, 0.0F}}), 5.0F);
}

TEST(MeshGeometryTest, AreaWeightedNormalsOfATetrahedronPointOutwards) {
  Mesh tetra;
  tetra.vertices = {{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};  // counter-clockwise seen from outside
  const std::vector<Eigen::Vector3f> normals = AreaWeightedVertexNormals(tetra);
  const Eigen::Vector3f centroid(0.25F, 0.25F, 0.25F);
  ASSERT_EQ(normals.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(normals[i].norm(), 1.0F, 1e-6F);
    EXPECT_GT(normals[i].dot(tetra.vertices[i] - centroid), 0.0F) << "vertex " << i;
  }
  // Vertex 0 touches three unit right triangles of equal area: its normal is (-1,-1,-1)/√3.
  EXPECT_LT((normals[0] - Eigen::Vector3f(-1.0F, -1.0F, -1.0F).normalized()).norm(), 1e-6F);
}

TEST(MeshGeometryTest, FirstIndexAtSamePositionWeldsExactCopiesOnly) {
  const std::vector<Eigen::Vector3f> points = {
      {0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}, {-0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 1e-7F}, {1.0F, 0.0F, 0.0F}};
  const std::vector<std::uint32_t> first = FirstIndexAtSamePosition(points);
  EXPECT_EQ(first, (std::vector<std::uint32_t>{0, 1, 0, 3, 1}));  // -0 is 0; 1e-7 apart is another point
}

}  // namespace
}  // namespace touchtrack
