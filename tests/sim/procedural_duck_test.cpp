#include "touchtrack/sim/procedural_duck.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "closed_surface.h"

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr double kPi = std::numbers::pi;

const Mesh& DefaultDuck() {
  static const Mesh duck = MakeDuck();
  return duck;
}

Eigen::Vector3d Vertex(const Mesh& mesh, int i) { return mesh.vertices[static_cast<std::size_t>(i)].cast<double>(); }

using testing::SignedVolume;  // closed_surface.h: the tests' own oracle

// Centroid of the enclosed solid (signed tetrahedra from the origin).
Eigen::Vector3d SolidCentroid(const Mesh& mesh) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double volume = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d a = Vertex(mesh, f[0]);
    const Eigen::Vector3d b = Vertex(mesh, f[1]);
    const Eigen::Vector3d c = Vertex(mesh, f[2]);
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  return moment / volume;
}

TEST(ProceduralDuckTest, EveryEdgeHasExactlyTwoOppositelyWoundFacesAfterWelding) {
  const Mesh& duck = DefaultDuck();
  ASSERT_TRUE(duck.HasFaces());
  const testing::WeldedEdges edges = testing::CountWeldedEdges(duck);
  EXPECT_EQ(edges.n_degenerate_faces, 0);
  EXPECT_EQ(edges.n_not_once_each_way, 0) << "edges not used exactly once in each direction";
  // One sphere topology: V - E + F = 2.
  EXPECT_EQ(static_cast<long>(edges.n_vertices) - static_cast<long>(edges.n_edges()) + static_cast<long>(duck.n_faces()), 2);
}

TEST(ProceduralDuckTest, SignedVolumeIsPositiveAndBetweenTheBodyAndTheBoundingBox) {
  const DuckParams params;
  const Mesh& duck = DefaultDuck();
  const double a = 0.5 * params.body_length_m;
  const double b = 0.5 * params.body_width_m;
  const double c = 0.5 * (params.body_height_m + params.bottom_cut_m);
  const double h = params.bottom_cut_m;
  const double body = 4.0 / 3.0 * kPi * a * b * c - kPi * a * b * h * h * (3.0 * c - h) / (3.0 * c * c);  // minus the cut cap
  const Eigen::Vector3f size = BoundingBox(duck.vertices).Size();
  const double volume = SignedVolume(duck);
  EXPECT_GT(volume, 0.0);  // outward winding
  EXPECT_GT(volume, 0.98 * body) << "the body alone is " << body << " m^3";
  EXPECT_LT(volume, 0.75 * static_cast<double>(size.prod())) << "a duck fills less of its box than that";
}

TEST(ProceduralDuckTest, BoundingBoxMatchesTheParts) {
  const DuckParams params;
  const AxisAlignedBox box = BoundingBox(DefaultDuck().vertices);
  // Forward: the beak's tip, beak_length_m beyond the head's front.
  EXPECT_NEAR(box.max.x(), params.head_forward_m + params.head_radius_m + params.beak_length_m, 0.002F);
  // Backward: the tail's tip, from its root at 80 % of the body's half length.
  const double angle = params.tail_angle_deg * kPi / 180.0;
  const double root_x = -0.4 * params.body_length_m;
  const double tail_centre_x = root_x - 0.5 * params.tail_length_m * std::cos(angle);
  const double tail_half_x = std::hypot(0.5 * params.tail_length_m * std::cos(angle), 0.5 * params.tail_thickness_m * std::sin(angle));
  EXPECT_NEAR(box.min.x(), std::min(tail_centre_x - tail_half_x, -0.5 * params.body_length_m), 0.002);
  EXPECT_NEAR(box.max.y(), 0.5F * params.body_width_m, 0.002F);
  EXPECT_NEAR(box.min.y(), -0.5F * params.body_width_m, 0.002F);
  EXPECT_NEAR(box.max.z(), params.head_centre_height_m + params.head_radius_m, 0.002F);  // top of the head
  EXPECT_EQ(box.min.z(), 0.0F);  // rests on z = 0
  // Like the LineMOD duck (104 x 77 x 86 mm): a little over 0.1 m long, 86 mm tall.
  EXPECT_GT(box.Size().x(), 0.10F);
  EXPECT_LT(box.Size().x(), 0.14F);
  EXPECT_NEAR(box.Size().z(), 0.085F, 0.003F);
}

TEST(ProceduralDuckTest, RestsOnAFlatBottomCentredOnTheOrigin) {
  const DuckParams params;
  const Mesh& duck = DefaultDuck();
  // The body ellipsoid cut at the floor: an ellipse of these semi-axes.
  const double c = 0.5 * (params.body_height_m + params.bottom_cut_m);
  const double fraction = std::sqrt(1.0 - std::pow((c - params.bottom_cut_m) / c, 2.0));
  const double floor_a = 0.5 * params.body_length_m * fraction;
  const double floor_b = 0.5 * params.body_width_m * fraction;
  int n_floor = 0;
  int n_flat_normals = 0;
  double x_lo = 1.0;
  double x_hi = -1.0;
  double y_hi = -1.0;
  for (std::size_t i = 0; i < duck.vertices.size(); ++i) {
    const Eigen::Vector3f& p = duck.vertices[i];
    ASSERT_GE(p.z(), 0.0F);
    if (p.z() != 0.0F) continue;
    ++n_floor;
    if (duck.normals[i].z() < -0.999F) ++n_flat_normals;
    x_lo = std::min(x_lo, static_cast<double>(p.x()));
    x_hi = std::max(x_hi, static_cast<double>(p.x()));
    y_hi = std::max(y_hi, static_cast<double>(p.y()));
  }
  EXPECT_GT(n_floor, 100);
  EXPECT_GT(n_flat_normals, n_floor / 2) << "the inside of the floor faces straight down";
  EXPECT_NEAR(x_hi, floor_a, 0.003);
  EXPECT_NEAR(x_lo, -floor_a, 0.003);
  EXPECT_NEAR(y_hi, floor_b, 0.003);
}

TEST(ProceduralDuckTest, HasNoRotationalSymmetryButIsMirrorSymmetricAcrossItsMiddle) {
  const Mesh& duck = DefaultDuck();
  const Eigen::Vector3d centroid = SolidCentroid(duck);
  const AxisAlignedBox box = BoundingBox(duck.vertices);
  // Head and beak forward: the centroid is forward of the bottom's centre, so a half turn
  // about z (or a reflection through x = 0) moves it by more than 6 mm.
  EXPECT_GT(centroid.x(), 0.003);
  EXPECT_GT(box.max.x() - -box.min.x(), 0.005F) << "the beak reaches further forward than the tail back";
  // A quarter turn would swap x and y extents, which differ by far more than a few mm.
  EXPECT_GT(box.Size().x() - box.Size().y(), 0.03F);
  // The head is up front: the centroid of the upper part lies well forward.
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  int n_upper = 0;
  for (const Eigen::Vector3f& p : duck.vertices) {
    if (p.z() > 0.07F) {
      upper += p.cast<double>();
      ++n_upper;
    }
  }
  ASSERT_GT(n_upper, 0);
  EXPECT_GT(upper.x() / n_upper, 0.015);
  // Mirror symmetric across y = 0 (like a toy duck).
  EXPECT_NEAR(centroid.y(), 0.0, 1e-4);
  EXPECT_NEAR(box.max.y(), -box.min.y(), 1e-4F);
}

TEST(ProceduralDuckTest, NormalsAreUnitAndPointOutward) {
  const DuckParams params;
  const Mesh& duck = DefaultDuck();
  ASSERT_EQ(duck.normals.size(), duck.vertices.size());
  for (const Eigen::Vector3f& n : duck.normals) ASSERT_NEAR(n.norm(), 1.0F, 1e-4F);
  // Away from a point inside the body (its centre) nearly everywhere (a few concave spots
  // at the neck and under the beak may face back).
  const Eigen::Vector3f interior(0.0F, 0.0F, 0.5F * (params.body_height_m - params.bottom_cut_m));
  int n_out = 0;
  for (std::size_t i = 0; i < duck.vertices.size(); ++i) {
    if (duck.normals[i].dot(duck.vertices[i] - interior) > 0.0F) ++n_out;
  }
  EXPECT_GT(n_out, static_cast<int>(0.97 * static_cast<double>(duck.vertices.size())));
  // And each face's winding agrees with its vertices' normals.
  int n_agree = 0;
  for (const Eigen::Vector3i& f : duck.faces) {
    const Eigen::Vector3f& a = duck.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3f face_normal = (duck.vertices[static_cast<std::size_t>(f[1])] - a)
                                            .cross(duck.vertices[static_cast<std::size_t>(f[2])] - a);
    const Eigen::Vector3f vertex_normals = duck.normals[static_cast<std::size_t>(f[0])] +
                                           duck.normals[static_cast<std::size_t>(f[1])] +
                                           duck.normals[static_cast<std::size_t>(f[2])];
    if (face_normal.dot(vertex_normals) > 0.0F) ++n_agree;
  }
  EXPECT_GT(n_agree, static_cast<int>(0.995 * static_cast<double>(duck.n_faces())));
}

TEST(ProceduralDuckTest, TheBeakIsOrangeTheEyesDarkTheRestYellow) {
  const DuckParams params;
  const Mesh& duck = DefaultDuck();
  ASSERT_EQ(duck.colors.size(), duck.vertices.size());
  const Rgb8 yellow{230, 190, 40};
  const Rgb8 orange{240, 120, 20};
  int n_yellow = 0;
  int n_orange = 0;
  int n_dark = 0;
  for (std::size_t i = 0; i < duck.vertices.size(); ++i) {
    const Eigen::Vector3f& p = duck.vertices[i];
    const Rgb8& color = duck.colors[i];
    if (color == yellow) ++n_yellow;
    else if (color == orange) ++n_orange;
    else if (color.r < 60 && color.g < 60 && color.b < 60) ++n_dark;
    // The beak's front half is orange; the back and the bottom are yellow.
    if (p.x() > params.head_forward_m + params.head_radius_m + 0.5F * params.beak_length_m) {
      EXPECT_EQ(color, orange) << "at " << p.transpose();
    }
    if (p.x() < 0.0F || p.z() < 0.03F) {
      EXPECT_EQ(color, yellow) << "at " << p.transpose();
    }
  }
  EXPECT_GT(n_orange, 50);
  EXPECT_GT(n_dark, 2);
  EXPECT_GT(n_yellow, static_cast<int>(0.8 * static_cast<double>(duck.vertices.size())));
  EXPECT_EQ(n_yellow + n_orange + n_dark, static_cast<int>(duck.vertices.size()));

  DuckParams no_eyes;
  no_eyes.eye_radius_m = 0.0F;
  for (const Rgb8& color : MakeDuck(no_eyes).colors) EXPECT_TRUE(color == yellow || color == orange);
}

TEST(ProceduralDuckTest, ImpossibleDimensionsAreAnError) {
  DuckParams negative;
  negative.body_width_m = -0.01F;
  EXPECT_THROW((void)MakeDuck(negative), Error);
  DuckParams not_a_number;
  not_a_number.beak_length_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)MakeDuck(not_a_number), Error);
  DuckParams floating_head;
  floating_head.head_centre_height_m = 0.2F;
  EXPECT_THROW((void)MakeDuck(floating_head), Error);
  DuckParams cut_through;
  cut_through.bottom_cut_m = 0.07F;
  EXPECT_THROW((void)MakeDuck(cut_through), Error);
  DuckParams coarse;
  coarse.n_rings = 2;
  EXPECT_THROW((void)MakeDuck(coarse), Error);
}

TEST(ProceduralDuckTest, IsDeterministicAndFollowsItsParameters) {
  const Mesh again = MakeDuck();
  const Mesh& duck = DefaultDuck();
  ASSERT_EQ(again.vertices.size(), duck.vertices.size());
  for (std::size_t i = 0; i < duck.vertices.size(); ++i) ASSERT_EQ(again.vertices[i], duck.vertices[i]);
  ASSERT_EQ(again.faces.size(), duck.faces.size());
  for (std::size_t i = 0; i < duck.faces.size(); ++i) ASSERT_EQ(again.faces[i], duck.faces[i]);

  DuckParams long_beak;
  long_beak.beak_length_m = 0.030F;
  EXPECT_NEAR(BoundingBox(MakeDuck(long_beak).vertices).max.x() - BoundingBox(duck.vertices).max.x(), 0.010F, 0.002F);
  DuckParams big;
  big.body_length_m = 0.12F;
  big.body_width_m = 0.09F;
  EXPECT_NEAR(BoundingBox(MakeDuck(big).vertices).Size().y(), 0.09F, 0.002F);
}

TEST(ProceduralDuckTest, ParametersDescribeThemselves) {
  const std::vector<ParamInfo> info = DescribeParams<DuckParams>();
  EXPECT_EQ(info.size(), 24U);
  for (const ParamInfo& field : info) {
    EXPECT_EQ(field.stage, "sim.duck");
    EXPECT_FALSE(field.doc.empty());
  }
  DuckParams params;
  SetParam(params, "n_segments", "64", "test");
  SetParam(params, "n_rings", "32", "test");
  EXPECT_EQ(params.n_segments, 64);
  const Mesh coarse = MakeDuck(params);
  EXPECT_EQ(coarse.n_vertices(), 2U + 31U * 64U);
  EXPECT_EQ(coarse.n_faces(), 2U * 31U * 64U);
}

}  // namespace
}  // namespace touchtrack
