#include "touchtrack/scene/unproject.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kUnitM = 0.0001F;  // 0.1 mm depth steps: fine enough that quantisation is small

// A frame whose depth at (u, v) is depth_m(ray) (0 = none), ray = ((u - cx) / fx, (v - cy) / fy, 1).
RgbdFrame FrameFromDepth(int width, int height, const std::function<float(const Eigen::Vector3f&)>& depth_m,
                         float unit_m = kUnitM) {
  RgbdFrame frame;
  frame.intrinsics = CameraIntrinsics::KinectV1();
  frame.intrinsics.width_px = width;
  frame.intrinsics.height_px = height;
  frame.intrinsics.cx_px = 0.5F * static_cast<float>(width - 1);
  frame.intrinsics.cy_px = 0.5F * static_cast<float>(height - 1);
  frame.depth = DepthImage(width, height);
  frame.depth_unit_m = unit_m;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f ray = frame.intrinsics.Unproject(static_cast<float>(u), static_cast<float>(v), 1.0F);
      const float z_m = depth_m(ray);
      if (z_m > 0.0F) frame.depth.at(u, v) = static_cast<std::uint16_t>(std::lround(z_m / unit_m));
    }
  }
  return frame;
}

// The documented rule, written plainly in double precision: the oracle for the fast code.
struct ReferenceNormal {
  Eigen::Vector3d n;
  bool fallback = false;
};
std::optional<ReferenceNormal> Reference(const RgbdFrame& frame, const UnprojectParams& params, int x, int y) {
  const CameraIntrinsics& k = frame.intrinsics;
  const auto z_at = [&](int u, int v) -> double {
    if (u < 0 || v < 0 || u >= frame.depth.width || v >= frame.depth.height) return 0.0;
    const float z = static_cast<float>(frame.depth.at(u, v)) * frame.depth_unit_m;
    return frame.depth.at(u, v) != 0 && z >= params.min_depth_m && z <= params.max_depth_m ? z : 0.0;
  };
  const auto p_at = [&](int u, int v) {
    const double z = z_at(u, v);
    return Eigen::Vector3d((static_cast<double>(u) - k.cx_px) * z / k.fx_px, (static_cast<double>(v) - k.cy_px) * z / k.fy_px,
                           z);
  };
  const double z = z_at(x, y);
  if (z == 0.0) return std::nullopt;
  const int s = params.normal_step_px;
  const auto usable = [&](int u, int v) {
    const double zn = z_at(u, v);
    return zn > 0.0 && std::abs(zn - z) <= static_cast<double>(params.max_depth_jump_ratio) * z;
  };
  const bool r = usable(x + s, y), l = usable(x - s, y), d = usable(x, y + s), u = usable(x, y - s);
  const Eigen::Vector3d p = p_at(x, y);
  if (!(r || l) || !(d || u)) return ReferenceNormal{-p.normalized(), true};
  const Eigen::Vector3d h = (r ? p_at(x + s, y) : p) - (l ? p_at(x - s, y) : p);
  const Eigen::Vector3d w = (d ? p_at(x, y + s) : p) - (u ? p_at(x, y - s) : p);
  Eigen::Vector3d n = h.cross(w).normalized();
  if (n.dot(p) > 0.0) n = -n;
  return ReferenceNormal{n, false};
}

// Every point of `result` is the unprojection of its pixel, and every normal matches the oracle.
void ExpectMatchesReference(const RgbdFrame& frame, const UnprojectParams& params, const UnprojectResult& result) {
  ASSERT_TRUE(result.cloud_camera.IsConsistent());
  std::size_t next = 0;
  std::size_t n_fallback = 0;
  for (int y = 0; y < frame.depth.height; ++y) {
    for (int x = 0; x < frame.depth.width; ++x) {
      const std::optional<ReferenceNormal> expected = Reference(frame, params, x, y);
      if (!expected) continue;
      ASSERT_LT(next, result.cloud_camera.size());
      EXPECT_EQ(result.cloud_camera.pixel_index[next], y * frame.depth.width + x);
      const Eigen::Vector3f p_expected =
          frame.intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), frame.DepthAtM(x, y));
      EXPECT_LT((result.cloud_camera.points[next] - p_expected).norm(), 1e-6F) << "pixel " << x << "," << y;
      if (params.compute_normals) {
        const Eigen::Vector3f& n = result.cloud_camera.normals[next];
        EXPECT_NEAR(n.norm(), 1.0F, 1e-5F);
        EXPECT_GT(n.cast<double>().dot(expected->n), 0.99999) << "pixel " << x << "," << y << " n " << n.transpose()
                                                              << " expected " << expected->n.transpose();
        EXPECT_LT(n.dot(result.cloud_camera.points[next]), 0.0F);
        n_fallback += expected->fallback ? 1U : 0U;
      }
      ++next;
    }
  }
  EXPECT_EQ(next, result.cloud_camera.size());
  EXPECT_EQ(result.n_in_range, result.cloud_camera.size());
  if (params.compute_normals) {
    EXPECT_EQ(result.n_fallback_normals, n_fallback);
  }
}

// Points on a plane n · p = d, in front of the camera.
std::function<float(const Eigen::Vector3f&)> Plane(const Eigen::Vector3f& normal, float distance_m) {
  return [normal, distance_m](const Eigen::Vector3f& ray) { return distance_m / normal.dot(ray); };
}

TEST(UnprojectTest, TiltedPlaneGivesPointsOnThePlaneAndItsNormal) {
  // A plane 1.2 m away tilted 30° about x and 20° about y, its normal facing the camera.
  const Eigen::Vector3f n_plane =
      (Eigen::AngleAxisf(0.52F, Eigen::Vector3f::UnitX()) * Eigen::AngleAxisf(0.35F, Eigen::Vector3f::UnitY()) *
       Eigen::Vector3f::UnitZ()).normalized();
  const float distance_m = 1.2F;
  const RgbdFrame frame = FrameFromDepth(640, 480, Plane(n_plane, distance_m));
  UnprojectParams params;
  params.normal_step_px = 4;
  const UnprojectResult result = Unproject(frame, params);
  ASSERT_EQ(result.cloud_camera.size(), 640U * 480U);
  EXPECT_EQ(result.n_pixels, 640U * 480U);
  EXPECT_EQ(result.n_fallback_normals, 0U);
  for (std::size_t i = 0; i < result.cloud_camera.size(); ++i) {
    const Eigen::Vector3f& p = result.cloud_camera.points[i];
    // Depth rounding moves p by up to half a step along its ray (z = 1), i.e. by
    // 0.5 × unit × |n · ray| off the plane; plus float round-off.
    const Eigen::Vector3f ray = p / p.z();
    const float tolerance_m = 0.5F * kUnitM * std::abs(n_plane.dot(ray)) + 2e-6F;
    EXPECT_LT(std::abs(n_plane.dot(p) - distance_m), tolerance_m) << "point " << i;
    // The normal faces the camera, so it is -n_plane. Depth rounding (±0.05 mm over a 4 px
    // chord of ~10 mm, one-sided at the border) tilts it by up to ~1.2°.
    EXPECT_GT(result.cloud_camera.normals[i].dot(-n_plane), std::cos(1.5F * 3.14159265F / 180.0F)) << "point " << i;
  }
  ExpectMatchesReference(frame, params, result);
}

TEST(UnprojectTest, FrontoParallelPlaneHasExactPointsAndNormals) {
  const RgbdFrame frame = FrameFromDepth(64, 48, [](const Eigen::Vector3f&) { return 0.8F; }, 0.001F);
  const UnprojectResult result = Unproject(frame);
  ASSERT_EQ(result.cloud_camera.size(), 64U * 48U);
  for (std::size_t i = 0; i < result.cloud_camera.size(); ++i) {
    const int x = static_cast<int>(i) % 64;
    const int y = static_cast<int>(i) / 64;
    const Eigen::Vector3f expected = frame.intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), 0.8F);
    EXPECT_LT((result.cloud_camera.points[i] - expected).norm(), 1e-7F);
    EXPECT_LT((result.cloud_camera.normals[i] - Eigen::Vector3f(0.0F, 0.0F, -1.0F)).norm(), 1e-6F);
  }
}

TEST(UnprojectTest, SphereNormalsAreRadial) {
  const Eigen::Vector3f centre(0.05F, -0.03F, 1.0F);
  const float radius_m = 0.2F;
  const auto sphere = [&](const Eigen::Vector3f& ray) -> float {
    // Nearest t with |t ray - c| = r; depth z = t since ray.z = 1.
    const float a = ray.squaredNorm();
    const float b = -2.0F * ray.dot(centre);
    const float c = centre.squaredNorm() - radius_m * radius_m;
    const float disc = b * b - 4.0F * a * c;
    return disc < 0.0F ? 0.0F : (-b - std::sqrt(disc)) / (2.0F * a);
  };
  const RgbdFrame frame = FrameFromDepth(320, 240, sphere);
  const UnprojectResult result = Unproject(frame);
  ASSERT_GT(result.cloud_camera.size(), 1000U);
  int n_checked = 0;
  for (std::size_t i = 0; i < result.cloud_camera.size(); ++i) {
    const Eigen::Vector3f& p = result.cloud_camera.points[i];
    const Eigen::Vector3f radial = (p - centre).normalized();
    // Near the silhouette the chords span the curve unevenly and depth rounding weighs more.
    if (radial.dot(-p.normalized()) < 0.5F) continue;
    EXPECT_GT(result.cloud_camera.normals[i].dot(radial), std::cos(2.0F * 3.14159265F / 180.0F)) << "point " << i;
    ++n_checked;
  }
  EXPECT_GT(n_checked, 5000);
  ExpectMatchesReference(frame, {}, result);
}

TEST(UnprojectTest, DepthOutsideTheRangeIsDropped) {
  RgbdFrame frame = FrameFromDepth(6, 1, [](const Eigen::Vector3f&) { return 0.0F; }, 0.001F);
  const std::uint16_t raw_mm[6] = {199, 200, 2000, 4000, 4001, 0};
  for (int x = 0; x < 6; ++x) frame.depth.at(x, 0) = raw_mm[x];
  UnprojectParams params;  // [0.2, 4.0] m
  const UnprojectResult result = Unproject(frame, params);
  EXPECT_EQ(result.n_pixels, 6U);
  ASSERT_EQ(result.n_in_range, 3U);
  EXPECT_EQ(result.cloud_camera.pixel_index, (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_FLOAT_EQ(result.cloud_camera.points[0].z(), 0.2F);
  EXPECT_FLOAT_EQ(result.cloud_camera.points[2].z(), 4.0F);

  params.min_depth_m = 1.0F;
  params.max_depth_m = 2.5F;
  const UnprojectResult narrow = Unproject(frame, params);
  EXPECT_EQ(narrow.cloud_camera.pixel_index, (std::vector<std::int32_t>{2}));
}

TEST(UnprojectTest, InvalidPixelsAreSkippedAndPixelIndexIsRowMajor) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  RgbdFrame frame = FrameFromDepth(37, 23, Plane(Eigen::Vector3f(0.1F, -0.2F, 1.0F).normalized(), 1.0F));
  for (std::uint16_t& raw : frame.depth.pixels) {
    if (uniform(rng) < 0.3F) raw = 0;
  }
  const UnprojectResult result = Unproject(frame);
  std::size_t n_valid = 0;
  for (const std::uint16_t raw : frame.depth.pixels) n_valid += raw != 0 ? 1U : 0U;
  EXPECT_EQ(result.cloud_camera.size(), n_valid);
  for (std::size_t i = 0; i < result.cloud_camera.size(); ++i) {
    const std::int32_t index = result.cloud_camera.pixel_index[i];
    EXPECT_NE(frame.depth.pixels[static_cast<std::size_t>(index)], 0);
    if (i > 0) {
      EXPECT_GT(index, result.cloud_camera.pixel_index[i - 1]);
    }
  }
  ExpectMatchesReference(frame, {}, result);
}

TEST(UnprojectTest, ColourIsCopiedWhenTheFrameHasIt) {
  RgbdFrame frame = FrameFromDepth(9, 7, [](const Eigen::Vector3f&) { return 1.0F; });
  frame.depth.at(4, 3) = 0;
  frame.color = ColorImage(9, 7);
  for (int y = 0; y < 7; ++y) {
    for (int x = 0; x < 9; ++x) {
      frame.color.at(x, y) = {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), static_cast<std::uint8_t>(x + y)};
    }
  }
  const UnprojectResult result = Unproject(frame);
  ASSERT_EQ(result.cloud_camera.colors.size(), result.cloud_camera.size());
  for (std::size_t i = 0; i < result.cloud_camera.size(); ++i) {
    const auto index = static_cast<std::size_t>(result.cloud_camera.pixel_index[i]);
    EXPECT_EQ(result.cloud_camera.colors[i], frame.color.pixels[index]);
  }
  RgbdFrame no_colour = frame;
  no_colour.color = {};
  EXPECT_TRUE(Unproject(no_colour).cloud_camera.colors.empty());
}

TEST(UnprojectTest, ColourOfAnotherSizeIsAnError) {
  RgbdFrame frame = FrameFromDepth(9, 7, [](const Eigen::Vector3f&) { return 1.0F; });
  frame.color = ColorImage(8, 7);
  EXPECT_THROW((void)Unproject(frame), Error);
}

TEST(UnprojectTest, IsolatedPixelGetsTheFallbackNormal) {
  RgbdFrame frame = FrameFromDepth(11, 9, [](const Eigen::Vector3f&) { return 0.0F; });
  frame.depth.at(7, 2) = 10000;  // 1 m, nothing around it
  const UnprojectResult result = Unproject(frame);
  ASSERT_EQ(result.cloud_camera.size(), 1U);
  EXPECT_EQ(result.n_fallback_normals, 1U);
  const Eigen::Vector3f& p = result.cloud_camera.points[0];
  EXPECT_LT((result.cloud_camera.normals[0] + p.normalized()).norm(), 1e-6F);
}

TEST(UnprojectTest, LineWithoutVerticalNeighboursFallsBack) {
  RgbdFrame frame = FrameFromDepth(20, 9, [](const Eigen::Vector3f&) { return 0.0F; });
  for (int x = 0; x < 20; ++x) frame.depth.at(x, 4) = 9000;
  const UnprojectResult result = Unproject(frame);
  EXPECT_EQ(result.cloud_camera.size(), 20U);
  EXPECT_EQ(result.n_fallback_normals, 20U);
}

TEST(UnprojectTest, NeighboursAcrossADepthEdgeAreNotUsed) {
  // Two fronto-parallel planes, 1.0 m on the left half and 1.5 m on the right: with the
  // edge test every normal is exactly -z (one-sided differences along the edge).
  const RgbdFrame frame = FrameFromDepth(40, 30, [](const Eigen::Vector3f& ray) { return ray.x() < 0.0F ? 1.0F : 1.5F; });
  const UnprojectResult result = Unproject(frame);
  EXPECT_EQ(result.n_fallback_normals, 0U);
  for (const Eigen::Vector3f& n : result.cloud_camera.normals) {
    EXPECT_LT((n - Eigen::Vector3f(0.0F, 0.0F, -1.0F)).norm(), 1e-5F);
  }
  // Without the edge test (ratio 1 accepts a 50 % jump) the edge columns tilt.
  UnprojectParams lax;
  lax.max_depth_jump_ratio = 1.0F;
  const UnprojectResult tilted = Unproject(frame, lax);
  int n_tilted = 0;
  for (const Eigen::Vector3f& n : tilted.cloud_camera.normals) n_tilted += n.z() > -0.99F ? 1 : 0;
  EXPECT_GT(n_tilted, 0);
  ExpectMatchesReference(frame, lax, tilted);
}

TEST(UnprojectTest, MatchesTheReferenceOnARoughSceneForEveryStep) {
  // Boxes on a tilted floor with dropouts: edges, holes, one-sided and fallback cases.
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> uniform(0.0F, 1.0F);
  const auto scene = [](const Eigen::Vector3f& ray) {
    float z = 1.6F / Eigen::Vector3f(0.0F, -0.6F, 0.8F).normalized().dot(ray);
    if (std::abs(ray.x() - 0.1F) < 0.08F && std::abs(ray.y() - 0.05F) < 0.1F) z = std::min(z, 1.1F);
    if (std::abs(ray.x() + 0.15F) < 0.05F && ray.y() > -0.1F) z = std::min(z, 0.9F + 0.3F * ray.x());
    return z > 0.0F && z < 6.0F ? z : 0.0F;
  };
  RgbdFrame frame = FrameFromDepth(101, 77, scene, 0.001F);
  for (std::uint16_t& raw : frame.depth.pixels) {
    if (uniform(rng) < 0.05F) raw = 0;
  }
  for (const int step : {1, 2, 3, 8}) {
    UnprojectParams params;
    params.normal_step_px = step;
    params.max_depth_m = 2.5F;
    SCOPED_TRACE("normal_step_px " + std::to_string(step));
    ExpectMatchesReference(frame, params, Unproject(frame, params));
  }
}

TEST(UnprojectTest, WithoutNormalsTheCloudHasNone) {
  const RgbdFrame frame = FrameFromDepth(16, 12, [](const Eigen::Vector3f&) { return 1.0F; });
  UnprojectParams params;
  params.compute_normals = false;
  const UnprojectResult result = Unproject(frame, params);
  EXPECT_EQ(result.cloud_camera.size(), 16U * 12U);
  EXPECT_FALSE(result.cloud_camera.HasNormals());
  EXPECT_EQ(result.n_fallback_normals, 0U);
  ExpectMatchesReference(frame, params, result);
}

TEST(UnprojectTest, IntoReusesTheResultAndAgreesWithUnproject) {
  const RgbdFrame big = FrameFromDepth(64, 48, Plane(Eigen::Vector3f(0.2F, 0.1F, 1.0F).normalized(), 1.0F));
  RgbdFrame small = FrameFromDepth(10, 8, [](const Eigen::Vector3f&) { return 2.0F; });
  small.color = ColorImage(10, 8, Rgb8{1, 2, 3});
  UnprojectResult reused;
  UnprojectInto(big, {}, reused);
  UnprojectInto(small, {}, reused);  // shrinks, gains colour
  const UnprojectResult fresh = Unproject(small);
  EXPECT_EQ(reused.cloud_camera.points, fresh.cloud_camera.points);
  EXPECT_EQ(reused.cloud_camera.normals, fresh.cloud_camera.normals);
  EXPECT_EQ(reused.cloud_camera.colors, fresh.cloud_camera.colors);
  EXPECT_EQ(reused.cloud_camera.pixel_index, fresh.cloud_camera.pixel_index);
  EXPECT_EQ(reused.n_in_range, fresh.n_in_range);
  UnprojectParams no_normals;
  no_normals.compute_normals = false;
  UnprojectInto(big, no_normals, reused);  // loses colour and normals
  EXPECT_TRUE(reused.cloud_camera.IsConsistent());
  EXPECT_FALSE(reused.cloud_camera.HasColors());
  EXPECT_FALSE(reused.cloud_camera.HasNormals());
}

TEST(UnprojectTest, NonsenseDepthUnitGivesNoPoints) {
  for (const float unit_m : {-0.001F, 0.0F, std::numeric_limits<float>::quiet_NaN(), 1e38F}) {
    RgbdFrame frame = FrameFromDepth(12, 10, [](const Eigen::Vector3f&) { return 1.0F; }, 0.001F);
    frame.depth_unit_m = unit_m;
    const UnprojectResult result = Unproject(frame);
    EXPECT_TRUE(result.cloud_camera.empty()) << "unit " << unit_m;
    EXPECT_TRUE(result.cloud_camera.IsConsistent());
  }
}

TEST(UnprojectTest, EmptyFrameGivesEmptyCloud) {
  const UnprojectResult result = Unproject(RgbdFrame{});
  EXPECT_TRUE(result.cloud_camera.empty());
  EXPECT_EQ(result.n_pixels, 0U);
}

}  // namespace
}  // namespace touchtrack
