#include "touchtrack/sim/kinect_sensor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// A view of one plane n · p = n · p0, analytic per pixel (normals facing the camera).
RenderedView PlaneView(const CameraIntrinsics& intrinsics, const Eigen::Vector3f& n_camera, const Eigen::Vector3f& p0,
                       Rgb8 color = {100, 120, 140}) {
  RenderedView view = RenderedView::Empty(intrinsics.width_px, intrinsics.height_px);
  const float offset = n_camera.dot(p0);
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const Eigen::Vector3f ray = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), 1.0F);
      const float denominator = n_camera.dot(ray);
      if (std::abs(denominator) < 1e-9F) continue;
      const float t = offset / denominator;
      if (t <= 0.0F) continue;
      const std::size_t i = view.Index(x, y);
      view.depth_m[i] = t;  // the ray has z = 1, so t is the depth
      view.normals_camera[i] = denominator < 0.0F ? n_camera : Eigen::Vector3f(-n_camera);
      view.labels[i] = 0;
      view.color.at(x, y) = color;
    }
  }
  return view;
}

RenderedView FrontoParallel(const CameraIntrinsics& intrinsics, float z_m) {
  return PlaneView(intrinsics, Eigen::Vector3f(0.0F, 0.0F, -1.0F), Eigen::Vector3f(0.0F, 0.0F, z_m));
}

// A square patch at z_front (|X| ≤ half, |Y| ≤ half) in front of a wall at z_back, seen
// from a camera at (origin_x_m, 0, 0) with the camera's orientation: the camera view for
// origin 0, the projector view for origin +baseline (a point p in that camera's frame is
// at p + (origin, 0, 0) in the first camera's).
RenderedView StepView(const CameraIntrinsics& intrinsics, float origin_x_m, float z_front_m, float z_back_m,
                      float half_m) {
  RenderedView view = FrontoParallel(intrinsics, z_back_m);
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const Eigen::Vector3f p = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), z_front_m);
      if (std::abs(p.x() + origin_x_m) <= half_m && std::abs(p.y()) <= half_m) {
        view.depth_m[view.Index(x, y)] = z_front_m;
        view.labels[view.Index(x, y)] = 1;
      }
    }
  }
  return view;
}

KinectSensorParams OnlyAxial() {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.axial_noise = true;
  params.depth_unit_m = 1e-4F;  // 0.1 mm, so the output's own rounding does not show in σ
  return params;
}

struct Stats {
  double mean_m = 0.0;
  double sigma_m = 0.0;
  int n_valid = 0;
};

Stats DepthStats(const RgbdFrame& frame) {
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (const std::uint16_t d : frame.depth.pixels) {
    if (d == 0) continue;
    const double z = d * static_cast<double>(frame.depth_unit_m);
    sum += z;
    sum_sq += z * z;
    ++n;
  }
  Stats stats;
  stats.n_valid = n;
  if (n == 0) return stats;
  stats.mean_m = sum / n;
  stats.sigma_m = std::sqrt(std::max(0.0, sum_sq / n - stats.mean_m * stats.mean_m));
  return stats;
}

double AxialSigmaModel(const KinectSensorParams& p, double z) {
  const double dz = z - p.axial_sigma_z0_m;
  return p.axial_sigma_a_m + p.axial_sigma_b_per_m * dz * dz;
}

const CameraIntrinsics kKinect = CameraIntrinsics::KinectV1();

TEST(KinectSensorTest, IdealReportsTheRenderedDepthAndColourExactly) {
  const RenderedView view = PlaneView(kKinect, Eigen::Vector3f(0.0F, -0.8F, -0.6F), Eigen::Vector3f(0.0F, 0.3F, 1.2F));
  const KinectSensorParams params = KinectSensorParams::Ideal();
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 7, 0.25, params);
  ASSERT_EQ(frame.depth.width, kKinect.width_px);
  ASSERT_EQ(frame.depth.height, kKinect.height_px);
  EXPECT_EQ(frame.frame_index, 7);
  EXPECT_DOUBLE_EQ(frame.timestamp_s, 0.25);
  EXPECT_EQ(frame.intrinsics, kKinect);
  EXPECT_FLOAT_EQ(frame.depth_unit_m, params.depth_unit_m);
  int n_valid = 0;
  for (std::size_t i = 0; i < view.depth_m.size(); ++i) {
    const float z = view.depth_m[i];
    const auto expected = z > 0.0F ? static_cast<std::uint16_t>(std::lround(z / params.depth_unit_m)) : std::uint16_t{0};
    ASSERT_EQ(frame.depth.pixels[i], expected) << "pixel " << i;
    n_valid += expected > 0 ? 1 : 0;
  }
  EXPECT_GT(n_valid, 1000);
  EXPECT_EQ(frame.color, view.color);
}

TEST(KinectSensorTest, AxialNoiseSigmaFollowsTheQuadraticModel) {
  const KinectSensorParams params = OnlyAxial();
  for (const float z : {1.0F, 2.0F}) {
    const RgbdFrame frame = SimulateKinect(FrontoParallel(kKinect, z), nullptr, kKinect, 3, 0.0, params);
    const Stats stats = DepthStats(frame);
    const double model = AxialSigmaModel(params, z);
    EXPECT_EQ(stats.n_valid, kKinect.width_px * kKinect.height_px);
    EXPECT_NEAR(stats.mean_m, z, 0.05 * model) << "z = " << z;
    EXPECT_NEAR(stats.sigma_m, model, 0.1 * model) << "z = " << z;
    RecordProperty("sigma_at_" + std::to_string(static_cast<int>(z)) + "m_mm", std::to_string(stats.sigma_m * 1e3));
  }
}

TEST(KinectSensorTest, AxialNoiseIsGaussianInShape) {
  const KinectSensorParams params = OnlyAxial();
  const float z = 1.5F;
  const RgbdFrame frame = SimulateKinect(FrontoParallel(kKinect, z), nullptr, kKinect, 11, 0.0, params);
  const double sigma = AxialSigmaModel(params, z);
  int n_within_1 = 0;
  int n_within_2 = 0;
  int n_beyond_3 = 0;
  for (const std::uint16_t d : frame.depth.pixels) {
    const double k = std::abs(d * 1e-4 - z) / sigma;
    n_within_1 += k < 1.0 ? 1 : 0;
    n_within_2 += k < 2.0 ? 1 : 0;
    n_beyond_3 += k > 3.0 ? 1 : 0;
  }
  const double n = static_cast<double>(frame.depth.size());
  EXPECT_NEAR(n_within_1 / n, 0.6827, 0.01);
  EXPECT_NEAR(n_within_2 / n, 0.9545, 0.005);
  EXPECT_NEAR(n_beyond_3 / n, 0.0027, 0.001);
}

TEST(KinectSensorTest, DisparityQuantisationStepsGrowAsDepthSquared) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.quantise_disparity = true;
  params.depth_unit_m = 1e-4F;
  const double bf = static_cast<double>(params.baseline_m) * params.ir_focal_px;
  for (const float z : {1.0F, 2.0F}) {
    // A plane slanted about the vertical axis spans about ±10 % of z across the image.
    const Eigen::Vector3f n = Eigen::Vector3f(0.3F, 0.0F, -1.0F).normalized();
    const RgbdFrame frame =
        SimulateKinect(PlaneView(kKinect, n, Eigen::Vector3f(0.0F, 0.0F, z)), nullptr, kKinect, 0, 0.0, params);
    std::set<std::uint16_t> levels(frame.depth.pixels.begin(), frame.depth.pixels.end());
    levels.erase(0);
    ASSERT_GE(levels.size(), 5U) << "z = " << z;
    std::uint16_t previous = 0;
    int n_steps = 0;
    for (const std::uint16_t level : levels) {
      if (previous != 0) {
        const double step_m = (level - previous) * 1e-4;
        const double mid_m = 0.5 * (level + previous) * 1e-4;
        const double model_m = mid_m * mid_m * params.disparity_step_px / bf;
        ASSERT_NEAR(step_m, model_m, 0.1 * model_m) << "between " << previous << " and " << level;
        ++n_steps;
      }
      previous = level;
    }
    EXPECT_GT(n_steps, 3);
  }
  // The brief's numbers: 2.87 mm at 1 m, 11.5 mm at 2 m.
  EXPECT_NEAR(1.0 * 0.125 / bf, 0.00287, 0.00002);
  EXPECT_NEAR(4.0 * 0.125 / bf, 0.0115, 0.0001);
}

// Quantising N(z, σ²) on a grid of step Δ gives about σ² + Δ²/12 (Sheppard), exactly so
// when the grid's offset relative to z is uniform; a slanted plane spreads z over many
// steps so it is, and the σ of the residual from the ideal depth is compared.
TEST(KinectSensorTest, AxialNoiseAndQuantisationTogetherAddLikeSheppard) {
  KinectSensorParams params = OnlyAxial();
  params.quantise_disparity = true;
  const float z = 2.0F;
  const Eigen::Vector3f n = Eigen::Vector3f(0.1F, 0.0F, -1.0F).normalized();
  const RenderedView view = PlaneView(kKinect, n, Eigen::Vector3f(0.0F, 0.0F, z));
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 5, 0.0, params);
  const double bf = static_cast<double>(params.baseline_m) * params.ir_focal_px;
  double sum_sq = 0.0;
  double model_sum_sq = 0.0;
  int n_valid = 0;
  for (std::size_t i = 0; i < view.depth_m.size(); ++i) {
    if (frame.depth.pixels[i] == 0) continue;
    const double ideal = view.depth_m[i];
    const double residual = frame.depth.pixels[i] * 1e-4 - ideal;
    const double sigma = AxialSigmaModel(params, ideal);
    const double step = ideal * ideal * params.disparity_step_px / bf;
    sum_sq += residual * residual;
    model_sum_sq += sigma * sigma + step * step / 12.0;
    ++n_valid;
  }
  ASSERT_GT(n_valid, 100000);
  const double measured = std::sqrt(sum_sq / n_valid);
  const double model = std::sqrt(model_sum_sq / n_valid);
  EXPECT_NEAR(measured, model, 0.1 * model);

  // On the fronto-parallel plane at 2 m (which lies on a grid point) the brief's formula.
  const RgbdFrame flat = SimulateKinect(FrontoParallel(kKinect, z), nullptr, kKinect, 5, 0.0, params);
  const double step_2m = z * z * params.disparity_step_px / bf;
  const double sigma_2m = AxialSigmaModel(params, z);
  const double model_flat = std::sqrt(sigma_2m * sigma_2m + step_2m * step_2m / 12.0);
  EXPECT_NEAR(DepthStats(flat).sigma_m, model_flat, 0.1 * model_flat);
}

TEST(KinectSensorTest, LateralNoiseDisplacesBySigmaPixels) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.lateral_noise = true;
  params.depth_unit_m = 1e-4F;
  // Depth grows by 1 mm per column, so the reported depth tells the column it came from.
  RenderedView view = FrontoParallel(kKinect, 1.0F);
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) view.depth_m[view.Index(x, y)] = 1.0F + 0.001F * static_cast<float>(x);
  }
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 2, 0.0, params);
  double sum_sq = 0.0;
  int n = 0;
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 20; x < view.width_px - 20; ++x) {
      const double dx = (frame.depth.at(x, y) * 1e-4 - view.depth_m[view.Index(x, y)]) / 0.001;
      ASSERT_NEAR(dx, std::round(dx), 0.02);
      sum_sq += dx * dx;
      ++n;
    }
  }
  // round(N(0, σ)) has variance about σ² + 1/12.
  const double sigma = params.lateral_sigma_px;
  const double expected = std::sqrt(sigma * sigma + 1.0 / 12.0);
  EXPECT_NEAR(std::sqrt(sum_sq / n), expected, 0.05 * expected);
}

TEST(KinectSensorTest, LateralOffsetsAreIndependentAlongXAndY) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.lateral_noise = true;
  params.depth_unit_m = 1e-4F;
  // Two views, depth growing by 1 mm per column in one and per row in the other: the same
  // (seed, frame) displaces each pixel by the same (dx, dy) in both, so together they tell
  // both offsets of every pixel.
  RenderedView along_x = FrontoParallel(kKinect, 1.0F);
  RenderedView along_y = FrontoParallel(kKinect, 1.0F);
  for (int y = 0; y < kKinect.height_px; ++y) {
    for (int x = 0; x < kKinect.width_px; ++x) {
      along_x.depth_m[along_x.Index(x, y)] = 1.0F + 0.001F * static_cast<float>(x);
      along_y.depth_m[along_y.Index(x, y)] = 1.0F + 0.001F * static_cast<float>(y);
    }
  }
  const RgbdFrame frame_x = SimulateKinect(along_x, nullptr, kKinect, 6, 0.0, params);
  const RgbdFrame frame_y = SimulateKinect(along_y, nullptr, kKinect, 6, 0.0, params);
  double sum_xx = 0.0;
  double sum_yy = 0.0;
  double sum_xy = 0.0;
  int n = 0;
  for (int y = 20; y < kKinect.height_px - 20; ++y) {
    for (int x = 20; x < kKinect.width_px - 20; ++x) {
      const double dx = std::round((frame_x.depth.at(x, y) * 1e-4 - along_x.depth_m[along_x.Index(x, y)]) / 0.001);
      const double dy = std::round((frame_y.depth.at(x, y) * 1e-4 - along_y.depth_m[along_y.Index(x, y)]) / 0.001);
      sum_xx += dx * dx;
      sum_yy += dy * dy;
      sum_xy += dx * dy;
      ++n;
    }
  }
  const double sigma = params.lateral_sigma_px;
  const double expected = std::sqrt(sigma * sigma + 1.0 / 12.0);  // round(N(0, σ))
  EXPECT_NEAR(std::sqrt(sum_xx / n), expected, 0.05 * expected);
  EXPECT_NEAR(std::sqrt(sum_yy / n), expected, 0.05 * expected);
  EXPECT_LT(std::abs(sum_xy / std::sqrt(sum_xx * sum_yy)), 0.01);  // uncorrelated
}

TEST(KinectSensorTest, IrShadowFallsOnTheBackgroundAwayFromTheProjector) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.ir_shadow = true;
  const float z_front = 1.0F;
  const float z_back = 2.0F;
  const float half = 0.15F;
  const RenderedView camera_view = StepView(kKinect, 0.0F, z_front, z_back, half);
  const RenderedView projector_view = StepView(kKinect, params.baseline_m, z_front, z_back, half);
  const RgbdFrame frame = SimulateKinect(camera_view, &projector_view, kKinect, 0, 0.0, params);

  // The projector at +x lights the scene from the right, so the patch's shadow lies on the
  // wall to its left (−x): b (z_back / z_front − 1) = 7.5 cm wide on the wall, i.e.
  // fx · 0.075 / 2 = 19.7 px, minus the 1 px the 3×3 test takes off each side.
  const int y = kKinect.height_px / 2;
  const float left_edge_u = kKinect.fx_px * -half / z_front + kKinect.cx_px;   // 240.75
  const float right_edge_u = kKinect.fx_px * half / z_front + kKinect.cx_px;  // 398.25
  const float shadow_px = kKinect.fx_px * params.baseline_m * (z_back / z_front - 1.0F) / z_back;
  int n_left_shadow = 0;
  for (int x = 0; x < kKinect.width_px; ++x) {
    const auto u = static_cast<float>(x);
    const bool on_patch = u >= left_edge_u && u <= right_edge_u;
    const std::uint16_t d = frame.depth.at(x, y);
    if (on_patch) {
      EXPECT_EQ(d, 1000) << "x = " << x;
    } else if (u < left_edge_u && u > left_edge_u - shadow_px + 1.5F) {
      EXPECT_EQ(d, 0) << "x = " << x << " should be in the shadow";
      ++n_left_shadow;
    } else if (u < left_edge_u - shadow_px - 1.5F || u > right_edge_u) {
      EXPECT_EQ(d, 2000) << "x = " << x << " should be lit";
    }
  }
  EXPECT_GE(n_left_shadow, 15);
  // Nothing at all is shadowed right of the patch, in any row.
  for (int yy = 0; yy < kKinect.height_px; ++yy) {
    for (int x = static_cast<int>(right_edge_u) + 1; x < kKinect.width_px; ++x) {
      ASSERT_NE(frame.depth.at(x, yy), 0) << "(" << x << ", " << yy << ")";
    }
  }
  // The shadow only takes wall pixels: the patch and the lit wall keep their depth.
  for (std::size_t i = 0; i < camera_view.depth_m.size(); ++i) {
    if (frame.depth.pixels[i] != 0) {
      EXPECT_EQ(frame.depth.pixels[i], std::lround(camera_view.depth_m[i] * 1000.0F));
    } else {
      EXPECT_EQ(camera_view.labels[i], 0) << "pixel " << i;
    }
  }
}

TEST(KinectSensorTest, IrShadowNeedsAnOccluderNotTheEdgeOfTheProjectorsView) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.ir_shadow = true;
  // A plain wall at 1 m. The projector would see the point of pixel u at u − fx b / z =
  // u − 39.4, so the leftmost 39 columns fall outside its rendered view; its real pattern
  // is wider than the camera's field, so they keep their depth: nothing occludes them.
  const RenderedView camera_view = FrontoParallel(kKinect, 1.0F);
  const RenderedView projector_view = FrontoParallel(kKinect, 1.0F);
  const RgbdFrame frame = SimulateKinect(camera_view, &projector_view, kKinect, 0, 0.0, params);
  for (std::size_t i = 0; i < frame.depth.size(); ++i) ASSERT_EQ(frame.depth.pixels[i], 1000) << "pixel " << i;
}

TEST(KinectSensorTest, ProjectorSitsAtPlusBaselineAlongX) {
  KinectSensorParams params;
  params.baseline_m = 0.08F;
  const Pose projector_T_camera = ProjectorFromCamera(params);
  EXPECT_TRUE(projector_T_camera.linear().isIdentity());
  EXPECT_TRUE((projector_T_camera * Eigen::Vector3f(0.08F, 0.0F, 0.0F)).isZero(1e-7F));
}

TEST(KinectSensorTest, BoundaryBleedingSpreadsForegroundDepthBleedPxIntoTheBackground) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.boundary_bleeding = true;
  params.bleed_px = 2;
  CameraIntrinsics small{64, 48, 60.0F, 60.0F, 31.5F, 23.5F};
  RenderedView view = FrontoParallel(small, 1.5F);
  const auto in_foreground = [](int x, int y) { return x >= 20 && x <= 39 && y >= 10 && y <= 29; };
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      if (in_foreground(x, y)) view.depth_m[view.Index(x, y)] = 1.0F;
    }
  }
  // A 2 cm step (below bleed_min_jump_m) at the image's right must not bleed.
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 56; x < view.width_px; ++x) view.depth_m[view.Index(x, y)] = 1.48F;
  }
  const RgbdFrame frame = SimulateKinect(view, nullptr, small, 0, 0.0, params);
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      int distance = 1000;  // Chebyshev distance to the foreground
      for (int fy = 10; fy <= 29; ++fy) {
        for (int fx = 20; fx <= 39; ++fx) distance = std::min(distance, std::max(std::abs(x - fx), std::abs(y - fy)));
      }
      const std::uint16_t expected = distance <= params.bleed_px ? 1000 : (x >= 56 ? 1480 : 1500);
      ASSERT_EQ(frame.depth.at(x, y), expected) << "(" << x << ", " << y << ")";
    }
  }
}

TEST(KinectSensorTest, GrazingDropoutFollowsTheIncidenceAngle) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.grazing_dropout = true;
  CameraIntrinsics narrow{64, 48, 525.0F, 525.0F, 31.5F, 23.5F};  // ±3.5°: the angle is almost the tilt
  const auto tilted = [](float tilt_deg) {
    const float t = tilt_deg * std::numbers::pi_v<float> / 180.0F;
    return Eigen::Vector3f(std::sin(t), 0.0F, -std::cos(t));
  };
  const auto count_valid = [&](const CameraIntrinsics& in, float tilt_deg) {
    const RgbdFrame frame =
        SimulateKinect(PlaneView(in, tilted(tilt_deg), Eigen::Vector3f(0.0F, 0.0F, 1.0F)), nullptr, in, 0, 0.0, params);
    return static_cast<std::size_t>(std::count_if(frame.depth.pixels.begin(), frame.depth.pixels.end(),
                                                  [](std::uint16_t d) { return d != 0; }));
  };
  EXPECT_EQ(count_valid(narrow, 84.0F), 0U);
  EXPECT_EQ(count_valid(narrow, 70.0F), narrow.width_px * static_cast<std::size_t>(narrow.height_px));

  // On the full image at 70° tilt the angle varies by ±31°: every pixel against the oracle.
  const RenderedView view = PlaneView(kKinect, tilted(70.0F), Eigen::Vector3f(0.0F, 0.0F, 1.0F));
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 0, 0.0, params);
  int n_dropped = 0;
  int n_kept = 0;
  for (int y = 0; y < kKinect.height_px; ++y) {
    for (int x = 0; x < kKinect.width_px; ++x) {
      const std::size_t i = view.Index(x, y);
      if (view.depth_m[i] <= 0.0F) continue;
      const Eigen::Vector3d ray = kKinect.Unproject(static_cast<float>(x), static_cast<float>(y), 1.0F).cast<double>();
      const double angle_deg =
          std::acos(-view.normals_camera[i].cast<double>().dot(ray.normalized())) * 180.0 / std::numbers::pi;
      if (std::abs(angle_deg - params.max_incidence_deg) < 0.01) continue;  // float round-off at the threshold
      const bool dropped = frame.depth.pixels[i] == 0;
      ASSERT_EQ(dropped, angle_deg > params.max_incidence_deg) << "(" << x << ", " << y << ") at " << angle_deg;
      (dropped ? n_dropped : n_kept) += 1;
    }
  }
  EXPECT_GT(n_dropped, 1000);
  EXPECT_GT(n_kept, 1000);
}

TEST(KinectSensorTest, RangeLimitsDropDepthOutsideTheRange) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.range_limits = true;
  const auto n_valid = [&](float z, const KinectSensorParams& p) {
    const RgbdFrame frame = SimulateKinect(FrontoParallel(kKinect, z), nullptr, kKinect, 0, 0.0, p);
    return std::count_if(frame.depth.pixels.begin(), frame.depth.pixels.end(), [](std::uint16_t d) { return d != 0; });
  };
  const long n_pixels = static_cast<long>(kKinect.width_px) * kKinect.height_px;
  EXPECT_EQ(n_valid(0.45F, params), 0);
  EXPECT_EQ(n_valid(0.55F, params), n_pixels);
  EXPECT_EQ(n_valid(3.9F, params), n_pixels);
  EXPECT_EQ(n_valid(4.2F, params), 0);
  EXPECT_EQ(n_valid(0.45F, KinectSensorParams::Ideal()), n_pixels);
  EXPECT_EQ(n_valid(4.2F, KinectSensorParams::Ideal()), n_pixels);
  // 70 m does not fit in uint16 mm: clamped, not wrapped.
  const RgbdFrame far = SimulateKinect(FrontoParallel(kKinect, 70.0F), nullptr, kKinect, 0, 0.0,
                                       KinectSensorParams::Ideal());
  EXPECT_EQ(far.depth.at(10, 10), 65535);
}

TEST(KinectSensorTest, SameSeedAndFrameGiveIdenticalFrames) {
  const KinectSensorParams params;  // every default effect on
  const RenderedView camera_view = StepView(kKinect, 0.0F, 1.0F, 2.0F, 0.15F);
  const RenderedView projector_view = StepView(kKinect, params.baseline_m, 1.0F, 2.0F, 0.15F);
  const RgbdFrame a = SimulateKinect(camera_view, &projector_view, kKinect, 4, 0.1, params);
  (void)SimulateKinect(camera_view, &projector_view, kKinect, 9, 0.3, params);  // an unrelated call between
  const RgbdFrame b = SimulateKinect(camera_view, &projector_view, kKinect, 4, 0.1, params);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.color, b.color);

  KinectSensorParams other_seed = params;
  other_seed.seed = 2;
  const RgbdFrame c = SimulateKinect(camera_view, &projector_view, kKinect, 4, 0.1, other_seed);
  EXPECT_NE(a.depth, c.depth);
  EXPECT_NE(a.color, c.color);

  const RgbdFrame d = SimulateKinect(camera_view, &projector_view, kKinect, 5, 0.1, params);
  EXPECT_NE(a.depth, d.depth);
  EXPECT_NE(a.color, d.color);
  // Not merely different, but uncorrelated: most pixels differ between frames.
  int n_differ = 0;
  for (std::size_t i = 0; i < a.depth.size(); ++i) n_differ += a.depth.pixels[i] != d.depth.pixels[i] ? 1 : 0;
  EXPECT_GT(n_differ, static_cast<int>(a.depth.size() / 4));
}

double MeanColor(const RgbdFrame& frame) {
  double sum = 0.0;
  for (const Rgb8& c : frame.color.pixels) sum += c.r + c.g + c.b;
  return sum / (3.0 * static_cast<double>(frame.color.size()));
}

TEST(KinectSensorTest, LightingChangeVariesTheMeanColourOverFrames) {
  const RenderedView view = FrontoParallel(kKinect, 1.0F);
  const auto mean_range = [&](const KinectSensorParams& params) {
    double lo = 1e9;
    double hi = -1e9;
    for (std::int64_t f = 0; f < 60; f += 3) {
      const double mean = MeanColor(SimulateKinect(view, nullptr, kKinect, f, 0.0, params));
      lo = std::min(lo, mean);
      hi = std::max(hi, mean);
    }
    return hi - lo;
  };
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.color_noise = true;
  EXPECT_LT(mean_range(params), 0.1);  // noise alone: the mean of 900k values barely moves
  params.lighting_change = true;
  EXPECT_GT(mean_range(params), 5.0);  // ±10 % of a mean of 120
  // The gain is smooth: consecutive frames differ by little.
  for (std::int64_t f = 0; f < 100; ++f) {
    const float g0 = LightingGain(params, f);
    EXPECT_GE(g0, 0.3F);
    EXPECT_LE(g0, 2.0F);
    EXPECT_LT(std::abs(LightingGain(params, f + 1) - g0), 0.02F);
  }
  params.lighting_change = false;
  EXPECT_EQ(LightingGain(params, 17), 1.0F);
}

TEST(KinectSensorTest, ColourNoiseHasColorSigma) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.color_noise = true;
  const RenderedView view = FrontoParallel(kKinect, 1.0F);  // colour (100, 120, 140)
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 1, 0.0, params);
  double sum_sq = 0.0;
  for (const Rgb8& c : frame.color.pixels) sum_sq += (c.g - 120.0) * (c.g - 120.0);
  const double sigma = std::sqrt(sum_sq / static_cast<double>(frame.color.size()));
  const double expected = std::sqrt(params.color_sigma * params.color_sigma + 1.0 / 12.0);  // rounded to integers
  EXPECT_NEAR(sigma, expected, 0.03 * expected);
}

TEST(KinectSensorTest, ColourNoiseChannelsAreUncorrelatedAndCentred) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.color_noise = true;
  params.color_sigma = 6.0F;
  const RenderedView view = FrontoParallel(kKinect, 1.0F);  // colour (100, 120, 140)
  const RgbdFrame frame = SimulateKinect(view, nullptr, kKinect, 8, 0.0, params);
  std::array<double, 3> sum{};
  std::array<double, 3> sum_sq{};
  std::array<double, 3> sum_cross{};  // rg, gb, br
  for (const Rgb8& c : frame.color.pixels) {
    const std::array<double, 3> e{c.r - 100.0, c.g - 120.0, c.b - 140.0};
    for (std::size_t k = 0; k < 3; ++k) {
      sum[k] += e[k];
      sum_sq[k] += e[k] * e[k];
      sum_cross[k] += e[k] * e[(k + 1) % 3];
    }
  }
  const auto n = static_cast<double>(frame.color.size());
  const double expected = std::sqrt(params.color_sigma * params.color_sigma + 1.0 / 12.0);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(sum[k] / n, 0.0, 0.02) << "channel " << k;
    EXPECT_NEAR(std::sqrt(sum_sq[k] / n), expected, 0.03 * expected) << "channel " << k;
    const double r = sum_cross[k] / std::sqrt(sum_sq[k] * sum_sq[(k + 1) % 3]);
    EXPECT_LT(std::abs(r), 0.015) << "channels " << k << " and " << (k + 1) % 3;
  }
}

TEST(KinectSensorTest, IrShadowWithoutAProjectorViewIsAnError) {
  const RenderedView view = FrontoParallel(kKinect, 1.0F);
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.ir_shadow = true;
  try {
    (void)SimulateKinect(view, nullptr, kKinect, 0, 0.0, params);
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(),
                 "sim.kinect.ir_shadow: is on but no projector view was given; expected a RenderedView from "
                 "ProjectorFromCamera(params), or ir_shadow = false");
  }
  const CameraIntrinsics half{320, 240, 262.5F, 262.5F, 159.5F, 119.5F};
  const RenderedView small = FrontoParallel(half, 1.0F);
  try {
    (void)SimulateKinect(view, &small, kKinect, 0, 0.0, params);
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(),
                 "sim.kinect.ir_shadow: projector view is 320x240 with 76800 depths; expected the camera view's "
                 "640x480");
  }
  EXPECT_THROW((void)SimulateKinect(small, nullptr, kKinect, 0, 0.0, KinectSensorParams::Ideal()), Error);
  params.ir_shadow = false;
  EXPECT_NO_THROW((void)SimulateKinect(view, nullptr, kKinect, 0, 0.0, params));
}

TEST(KinectSensorTest, ParamsDescribeEveryField) {
  const std::vector<ParamInfo> infos = DescribeParams<KinectSensorParams>();
  const std::vector<std::string> expected{
      "seed",          "quantise_disparity", "baseline_m",        "ir_focal_px",      "disparity_step_px",
      "axial_noise",   "axial_sigma_a_m",    "axial_sigma_b_per_m", "axial_sigma_z0_m", "lateral_noise",
      "lateral_sigma_px", "range_limits",    "min_range_m",       "max_range_m",      "grazing_dropout",
      "max_incidence_deg", "ir_shadow",      "boundary_bleeding", "bleed_px",         "bleed_min_jump_m",
      "color_noise",   "color_sigma",        "lighting_change",   "lighting_gain_sigma", "depth_unit_m"};
  ASSERT_EQ(infos.size(), 25U);
  for (std::size_t i = 0; i < infos.size(); ++i) {
    EXPECT_EQ(infos[i].name, expected[i]);
    EXPECT_EQ(infos[i].stage, "sim.kinect");
    EXPECT_FALSE(infos[i].doc.empty()) << infos[i].name;
  }
  KinectSensorParams params;
  SetParam(params, "bleed_px", "3", "test");
  EXPECT_EQ(params.bleed_px, 3);
  EXPECT_THROW(SetParam(params, "max_incidence_deg", "95", "test"), Error);
}

}  // namespace
}  // namespace touchtrack
