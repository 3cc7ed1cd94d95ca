#include "touchtrack/sim/procedural_mug.h"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "closed_surface.h"

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::SignedVolume;  // closed_surface.h: the tests' own oracle

// Arc length of the half ellipse (a cos t, b sin t), t in [-pi/2, pi/2] (midpoint rule).
double HalfEllipseLength(double a, double b) {
  const int n = 100000;
  double length = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = -0.5 * kPi + kPi * (i + 0.5) / n;
    length += std::hypot(a * std::sin(t), b * std::cos(t)) * kPi / n;
  }
  return length;
}

TEST(ProceduralMugTest, EveryEdgeHasExactlyTwoFacesOnceCreasesAreWelded) {
  const Mesh mug = MakeMug();
  ASSERT_TRUE(mug.HasFaces());
  const testing::WeldedEdges edges = testing::CountWeldedEdges(mug);
  EXPECT_EQ(edges.n_degenerate_faces, 0);
  EXPECT_EQ(edges.n_not_once_each_way, 0) << "edges not used exactly once in each direction";
  EXPECT_GT(edges.n_edges(), 0U);
}

TEST(ProceduralMugTest, SignedVolumeMatchesTheShellPlusTheHandle) {
  const MugParams params;
  const Mesh mug = MakeMug(params);
  const double r = 0.5 * params.outer_diameter_m;
  const double ri = r - params.wall_thickness_m;
  const double h = params.height_m;
  const double b = params.bottom_thickness_m;
  const double shell = kPi * (r * r * h - ri * ri * (h - b));
  const double tube = params.handle_tube_radius_m;
  const double a_handle = params.handle_reach_m + 0.5 * params.wall_thickness_m - tube;
  const double handle = kPi * tube * tube * HalfEllipseLength(a_handle, 0.5 * params.handle_height_m);  // Pappus
  const double volume = SignedVolume(mug);
  EXPECT_GT(volume, 0.0);  // outward winding
  EXPECT_NEAR(volume / (shell + handle), 1.0, 0.03) << "volume " << volume << " expected " << shell + handle;
}

TEST(ProceduralMugTest, BoundingBoxIsTheMugWithItsHandleOnPlusX) {
  const MugParams params;
  const AxisAlignedBox box = BoundingBox(MakeMug(params).vertices);
  EXPECT_NEAR(box.min.x(), -0.040F, 1e-4F);
  EXPECT_NEAR(box.max.x(), 0.040F + params.handle_reach_m, 2e-4F);  // 80 mm + 30 mm of handle
  EXPECT_NEAR(box.min.y(), -0.040F, 1e-4F);
  EXPECT_NEAR(box.max.y(), 0.040F, 1e-4F);
  EXPECT_NEAR(box.min.z(), 0.0F, 1e-6F);  // origin at the bottom's centre
  EXPECT_NEAR(box.max.z(), 0.095F, 1e-6F);
}

TEST(ProceduralMugTest, NormalsAreUnitAndAgreeWithTheWinding) {
  const Mesh mug = MakeMug();
  ASSERT_EQ(mug.normals.size(), mug.vertices.size());
  for (const Eigen::Vector3f& n : mug.normals) EXPECT_NEAR(n.norm(), 1.0F, 1e-5F);
  // Each face's geometric normal agrees with its vertices' normals (sharp creases keep
  // them equal on flat parts, close on curved ones).
  for (const Eigen::Vector3i& f : mug.faces) {
    const Eigen::Vector3f& a = mug.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3f& b = mug.vertices[static_cast<std::size_t>(f[1])];
    const Eigen::Vector3f& c = mug.vertices[static_cast<std::size_t>(f[2])];
    const Eigen::Vector3f face_normal = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(face_normal.dot(mug.normals[static_cast<std::size_t>(f[k])]), 0.9F);
    }
  }
}

TEST(ProceduralMugTest, NormalsPointOutOfTheSolid) {
  // Just outside each vertex along its normal is outside the mug's material; just inside
  // is inside it. The material: the cup's shell, or the handle's tube.
  const MugParams params;
  const Mesh mug = MakeMug(params);
  const float r = 0.5F * params.outer_diameter_m;
  const float ri = r - params.wall_thickness_m;
  const float x0 = r - 0.5F * params.wall_thickness_m;
  const float a = params.handle_reach_m + 0.5F * params.wall_thickness_m - params.handle_tube_radius_m;
  const float b = 0.5F * params.handle_height_m;
  // The shell grown by `slack` (shrunk when negative), so that probes from vertices on a
  // crease, exactly on the boundary of the other face, do not hinge on round-off.
  const auto in_shell = [&](const Eigen::Vector3f& p, float slack) {
    const float rho = p.head<2>().norm();
    if (p.z() < -slack || p.z() > params.height_m + slack || rho > r + slack) return false;
    return p.z() < params.bottom_thickness_m + slack || rho > ri - slack;
  };
  const auto in_handle = [&](const Eigen::Vector3f& p) {
    // Distance to the centre line, sampled densely (enough for a 0.5 mm probe).
    float best = 1e9F;
    for (int i = 0; i <= 2000; ++i) {
      const float t = -0.5F * std::numbers::pi_v<float> + std::numbers::pi_v<float> * static_cast<float>(i) / 2000.0F;
      const Eigen::Vector3f c(x0 + a * std::cos(t), 0.0F, params.handle_centre_height_m + b * std::sin(t));
      best = std::min(best, (p - c).norm());
    }
    return best < params.handle_tube_radius_m && p.x() > x0;
  };
  const float probe_m = 0.0005F;
  int n_checked = 0;
  for (std::size_t i = 0; i < mug.vertices.size(); i += 7) {
    const Eigen::Vector3f& p = mug.vertices[i];
    const Eigen::Vector3f& n = mug.normals[i];
    const Eigen::Vector3f inside = p - probe_m * n;
    const Eigen::Vector3f outside = p + probe_m * n;
    // Skip the handle's joints with the wall, where the two parts overlap.
    if (p.x() > ri - 0.001F && p.x() < r + 0.002F && std::abs(p.y()) < 0.008F &&
        std::abs(std::abs(p.z() - params.handle_centre_height_m) - b) < 0.008F) {
      continue;
    }
    EXPECT_TRUE(in_shell(inside, 1e-5F) || in_handle(inside)) << "vertex " << i << " at " << p.transpose();
    EXPECT_FALSE(in_shell(outside, -1e-5F) || in_handle(outside)) << "vertex " << i << " at " << p.transpose();
    ++n_checked;
  }
  EXPECT_GT(n_checked, 500);
}

TEST(ProceduralMugTest, HandleStaysOutOfTheCup) {
  const MugParams params;
  const Mesh mug = MakeMug(params);
  const float ri = 0.5F * params.outer_diameter_m - params.wall_thickness_m;
  for (const Eigen::Vector3f& p : mug.vertices) {
    if (p.z() > params.bottom_thickness_m + 1e-6F && p.z() < params.height_m - 1e-6F) {
      EXPECT_GE(p.head<2>().norm(), ri - 1e-5F) << "vertex in the cup's cavity: " << p.transpose();
    }
  }
}

TEST(ProceduralMugTest, EveryVertexIsDarkBlue) {
  const Mesh mug = MakeMug();
  ASSERT_EQ(mug.colors.size(), mug.vertices.size());
  for (const Rgb8& c : mug.colors) {
    EXPECT_EQ(c, (Rgb8{25, 40, 110}));
    EXPECT_GT(c.b, 2 * c.r);
  }
}

TEST(ProceduralMugTest, ImpossibleDimensionsAreAnError) {
  MugParams thick;
  thick.wall_thickness_m = 0.05F;
  EXPECT_THROW((void)MakeMug(thick), Error);
  MugParams tall_handle;
  tall_handle.handle_height_m = 0.09F;
  EXPECT_THROW((void)MakeMug(tall_handle), Error);
}

TEST(ProceduralMugTest, ParametersDescribeThemselves) {
  const std::vector<ParamInfo> info = DescribeParams<MugParams>();
  EXPECT_EQ(info.size(), 14U);
  for (const ParamInfo& field : info) {
    EXPECT_EQ(field.stage, "sim.mug");
    EXPECT_FALSE(field.doc.empty());
  }
  MugParams params;
  SetParam(params, "n_segments", "32", "test");
  EXPECT_EQ(params.n_segments, 32);
  const Mesh coarse = MakeMug(params);
  EXPECT_LT(coarse.n_vertices(), MakeMug().n_vertices());
}

}  // namespace
}  // namespace touchtrack
