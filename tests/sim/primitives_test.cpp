#include "touchtrack/sim/primitives.h"

#include <cmath>
#include <cstddef>
#include <numbers>

#include <gtest/gtest.h>

#include "closed_surface.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

TEST(PrimitivesTest, BoxIsClosedOutwardAndStandsOnZZero) {
  const Eigen::Vector3f size(0.12F, 0.065F, 0.045F);
  const Mesh box = MakeBox(size, Rgb8{1, 2, 3});
  const testing::WeldedEdges edges = testing::CountWeldedEdges(box);
  EXPECT_EQ(edges.n_vertices, 8U);
  EXPECT_EQ(edges.n_not_once_each_way, 0);
  EXPECT_NEAR(testing::SignedVolume(box), size.prod(), 1e-9);
  const AxisAlignedBox bounds = BoundingBox(box.vertices);
  EXPECT_TRUE(bounds.min.isApprox(Eigen::Vector3f(-0.06F, -0.0325F, 0.0F)));
  EXPECT_TRUE(bounds.max.isApprox(Eigen::Vector3f(0.06F, 0.0325F, 0.045F)));
  // Each face's normal points away from the box' centre and agrees with its winding.
  const Eigen::Vector3f centre(0.0F, 0.0F, 0.0225F);
  for (const Eigen::Vector3i& f : box.faces) {
    const Eigen::Vector3f a = box.vertices[f[0]], b = box.vertices[f[1]], c = box.vertices[f[2]];
    const Eigen::Vector3f winding = (b - a).cross(c - a).normalized();
    EXPECT_TRUE(winding.isApprox(box.normals[f[0]], 1e-5F));
    EXPECT_GT(winding.dot(a - centre), 0.0F);
  }
  EXPECT_EQ(box.colors.size(), box.vertices.size());
  EXPECT_THROW((void)MakeBox(Eigen::Vector3f(0.1F, 0.0F, 0.1F), Rgb8{}), Error);
}

TEST(PrimitivesTest, CylinderIsClosedOutwardAndHasItsVolume) {
  constexpr int kSegments = 24;
  const Mesh can = MakeCylinder(0.03F, 0.1F, Rgb8{1, 2, 3}, kSegments);
  const testing::WeldedEdges edges = testing::CountWeldedEdges(can);
  EXPECT_EQ(edges.n_vertices, 2U * kSegments + 2U);
  EXPECT_EQ(edges.n_not_once_each_way, 0);
  // The inscribed prism's volume: n/2 r² sin(2π/n) h.
  const double prism = 0.5 * kSegments * 0.03 * 0.03 * std::sin(2.0 * std::numbers::pi / kSegments) * 0.1;
  EXPECT_NEAR(testing::SignedVolume(can), prism, 1e-9);
  const AxisAlignedBox bounds = BoundingBox(can.vertices);
  EXPECT_NEAR(bounds.min.z(), 0.0F, 1e-7F);
  EXPECT_NEAR(bounds.max.z(), 0.1F, 1e-7F);
  for (std::size_t i = 0; i < can.vertices.size(); ++i) {
    const Eigen::Vector3f& p = can.vertices[i];
    const Eigen::Vector3f& n = can.normals[i];
    EXPECT_NEAR(n.norm(), 1.0F, 1e-6F);
    // Outward: radial on the side, along ±z on the caps.
    EXPECT_GE(n.dot(p - Eigen::Vector3f(0.0F, 0.0F, 0.05F)), 0.0F);
  }
  EXPECT_EQ(can.colors.size(), can.vertices.size());
  EXPECT_THROW((void)MakeCylinder(0.0F, 0.1F, Rgb8{}), Error);
  EXPECT_THROW((void)MakeCylinder(0.03F, 0.1F, Rgb8{}, 2), Error);
}

}  // namespace
}  // namespace touchtrack
