// The sensor model's statistics through the whole simulator (FrameSimulator: the renderer's
// camera and projector views, then the sensor), on rendered planes and meshes rather than
// on analytic views: noise σ and disparity steps against the model, the IR shadow's side,
// determinism.
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace touchtrack {
namespace {

const CameraIntrinsics kKinect = CameraIntrinsics::KinectV1();

// The plane through (0, 0, z) with normal n (any length), in the GroundPlane form n · p = d.
GroundPlane PlaneThrough(const Eigen::Vector3f& n_camera, float z_m) {
  GroundPlane plane;
  plane.n_camera = n_camera;
  plane.d_m = n_camera.z() * z_m;
  plane.label = -2;
  return plane;
}

// A closed box from min to max (sim's MakeBox, moved there), in `color`.
Mesh BoxMesh(const Eigen::Vector3f& min, const Eigen::Vector3f& max, Rgb8 color = Rgb8{128, 128, 128}) {
  Mesh mesh = MakeBox(max - min, color);
  const Eigen::Vector3f offset(0.5F * (min.x() + max.x()), 0.5F * (min.y() + max.y()), min.z());
  for (Eigen::Vector3f& v : mesh.vertices) v += offset;
  return mesh;
}

double AxialSigmaModel(const KinectSensorParams& p, double z) {
  const double dz = z - p.axial_sigma_z0_m;
  return p.axial_sigma_a_m + p.axial_sigma_b_per_m * dz * dz;
}

TEST(FrameSimulatorTest, AxialNoiseOnARenderedPlaneHasTheModelsSigma) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.axial_noise = true;
  params.depth_unit_m = 1e-4F;  // 0.1 mm, so the output's own rounding does not show in σ
  FrameSimulator simulator(kKinect, RenderParams{}, params);
  for (const float z : {1.0F, 2.0F}) {
    const RgbdFrame frame = simulator.Simulate({}, {PlaneThrough(Eigen::Vector3f(0.0F, 0.0F, -1.0F), z)}, 3, 0.0);
    // The ideal view is the plane itself, at z everywhere (fronto-parallel).
    ASSERT_NEAR(simulator.ideal_view().depth_m[kKinect.width_px * 100 + 17], z, 1e-6F);
    double sum = 0.0;
    double sum_sq = 0.0;
    int n = 0;
    for (const std::uint16_t d : frame.depth.pixels) {
      if (d == 0) continue;
      const double residual = d * 1e-4 - z;
      sum += residual;
      sum_sq += residual * residual;
      ++n;
    }
    ASSERT_EQ(n, kKinect.width_px * kKinect.height_px) << "z = " << z;
    const double mean = sum / n;
    const double sigma = std::sqrt(sum_sq / n - mean * mean);
    const double model = AxialSigmaModel(params, z);
    EXPECT_NEAR(mean, 0.0, 0.05 * model) << "z = " << z;
    EXPECT_NEAR(sigma, model, 0.1 * model) << "z = " << z;
  }
}

TEST(FrameSimulatorTest, DisparityStepsOnARenderedPlaneGrowAsDepthSquared) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.quantise_disparity = true;
  params.depth_unit_m = 1e-4F;
  const double bf = static_cast<double>(params.baseline_m) * params.ir_focal_px;
  FrameSimulator simulator(kKinect, RenderParams{}, params);
  for (const float z : {1.0F, 2.0F}) {
    // Slanted about the vertical axis (still facing the camera): ±10 % of z across the image.
    const RgbdFrame frame = simulator.Simulate({}, {PlaneThrough(Eigen::Vector3f(0.3F, 0.0F, -1.0F), z)}, 0, 0.0);
    const std::set<std::uint16_t> levels = [&] {
      std::set<std::uint16_t> all(frame.depth.pixels.begin(), frame.depth.pixels.end());
      all.erase(0);
      return all;
    }();
    ASSERT_GE(levels.size(), 5U) << "z = " << z;
    std::uint16_t previous = 0;
    int n_steps = 0;
    for (const std::uint16_t level : levels) {
      if (previous != 0) {
        const double step_m = (level - previous) * 1e-4;
        const double mid_m = 0.5 * (level + previous) * 1e-4;
        const double model_m = mid_m * mid_m * params.disparity_step_px / bf;  // Δz = z² Δd / (b f)
        ASSERT_NEAR(step_m, model_m, 0.1 * model_m) << "between " << previous << " and " << level;
        ++n_steps;
      }
      previous = level;
    }
    EXPECT_GT(n_steps, 3) << "z = " << z;
    // The plane's own depth at the image centre lies within half a step of a level.
    const float ideal = simulator.ideal_view().depth_m[static_cast<std::size_t>(kKinect.width_px) * 240 + 320];
    const double step_there = ideal * ideal * params.disparity_step_px / bf;
    const double reported = frame.depth.at(320, 240) * 1e-4;
    EXPECT_NEAR(reported, ideal, 0.5 * step_there + 1e-4) << "z = " << z;
  }
}

TEST(FrameSimulatorTest, IrShadowOfABoxFallsOnTheWallAwayFromTheProjector) {
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.ir_shadow = true;
  const float z_front = 1.0F;
  const float z_wall = 2.0F;
  const float half = 0.15F;
  const Mesh box = BoxMesh(Eigen::Vector3f(-half, -half, z_front), Eigen::Vector3f(half, half, z_front + 0.1F));
  SceneObject object;
  object.mesh = &box;
  object.label = 1;
  const GroundPlane wall = PlaneThrough(Eigen::Vector3f(0.0F, 0.0F, -1.0F), z_wall);
  FrameSimulator simulator(kKinect, RenderParams{}, params);
  const RgbdFrame frame = simulator.Simulate({object}, {wall}, 0, 0.0);
  const RenderedView& ideal = simulator.ideal_view();

  // The projector sits at +x (ProjectorFromCamera), so it lights the box from the right and
  // the box hides the wall strip to its left (−x) from it: b (z_wall / z_front − 1) = 7.5 cm
  // on the wall, fx b (z_wall − z_front) / (z_front z_wall) = 19.7 px in the image, less
  // the 1 px that the shadow test's 3×3 window takes off each side.
  const float left_edge_u = kKinect.fx_px * -half / z_front + kKinect.cx_px;  // 240.75
  const float right_edge_u = kKinect.fx_px * half / z_front + kKinect.cx_px;  // 398.25
  const float shadow_px = kKinect.fx_px * params.baseline_m * (z_wall - z_front) / (z_front * z_wall);
  const float top_v = kKinect.fy_px * -half / z_front + kKinect.cy_px;
  const float bottom_v = kKinect.fy_px * half / z_front + kKinect.cy_px;
  int n_rows_checked = 0;
  for (int y = static_cast<int>(top_v) + 3; y < static_cast<int>(bottom_v) - 3; y += 7) {
    int n_shadow = 0;
    for (int x = 0; x < kKinect.width_px; ++x) {
      const auto u = static_cast<float>(x);
      const std::uint16_t d = frame.depth.at(x, y);
      if (u > left_edge_u + 0.5F && u < right_edge_u - 0.5F) {
        EXPECT_EQ(d, 1000) << "(" << x << ", " << y << ") on the box";
      } else if (u < left_edge_u - 0.5F && u > left_edge_u - shadow_px + 1.5F) {
        EXPECT_EQ(d, 0) << "(" << x << ", " << y << ") should be in the shadow";
        ++n_shadow;
      } else if (u < left_edge_u - shadow_px - 1.5F || u > right_edge_u + 0.5F) {
        EXPECT_EQ(d, 2000) << "(" << x << ", " << y << ") should be lit";
      }
    }
    EXPECT_GE(n_shadow, 15) << "row " << y;
    ++n_rows_checked;
  }
  EXPECT_GT(n_rows_checked, 10);
  // Nothing right of the box is shadowed, in any row; every shadowed pixel is wall.
  for (int y = 0; y < kKinect.height_px; ++y) {
    for (int x = static_cast<int>(right_edge_u) + 1; x < kKinect.width_px; ++x) {
      ASSERT_NE(frame.depth.at(x, y), 0) << "(" << x << ", " << y << ")";
    }
  }
  int n_dropped = 0;
  for (std::size_t i = 0; i < frame.depth.pixels.size(); ++i) {
    if (frame.depth.pixels[i] != 0) continue;
    ++n_dropped;
    ASSERT_EQ(ideal.labels[i], -2) << "pixel " << i << " is not wall";
  }
  EXPECT_GT(n_dropped, 15 * 140);
}

// A scene with everything the sensor reacts to: a box (edges for bleeding and shadows), a
// floor seen at grazing angles far away, a wall.
struct NoisyScene {
  Mesh box = BoxMesh(Eigen::Vector3f(-0.2F, -0.1F, 1.2F), Eigen::Vector3f(0.1F, 0.25F, 1.5F), Rgb8{40, 60, 150});
  std::vector<SceneObject> objects{SceneObject{&box, Pose::Identity(), Rgb8{40, 60, 150}, 1}};
  std::vector<GroundPlane> planes{PlaneThrough(Eigen::Vector3f(0.0F, 0.0F, -1.0F), 2.5F),
                                  [] {
                                    GroundPlane floor;  // 0.4 m below the camera
                                    floor.n_camera = Eigen::Vector3f(0.0F, -1.0F, 0.0F);
                                    floor.d_m = -0.4F;
                                    return floor;
                                  }()};
};

TEST(FrameSimulatorTest, SameSeedGivesIdenticalFramesAndOtherSeedsOrFramesDiffer) {
  const NoisyScene scene;
  const KinectSensorParams params;  // every default effect on
  FrameSimulator first(kKinect, RenderParams{}, params);
  FrameSimulator second(kKinect, RenderParams{}, params);
  const RgbdFrame a = first.Simulate(scene.objects, scene.planes, 4, 0.1);
  (void)second.Simulate(scene.objects, scene.planes, 9, 0.3);  // other frames before, in another simulator
  (void)second.Simulate(scene.objects, scene.planes, 2, 0.0);
  RgbdFrame b;
  second.SimulateInto(scene.objects, scene.planes, 4, 0.1, b);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.color, b.color);
  const auto n_valid = [](const RgbdFrame& f) {
    return std::count_if(f.depth.pixels.begin(), f.depth.pixels.end(), [](std::uint16_t d) { return d != 0; });
  };
  EXPECT_GT(n_valid(a), 100000);

  KinectSensorParams other_seed = params;
  other_seed.seed = 2;
  FrameSimulator third(kKinect, RenderParams{}, other_seed);
  const RgbdFrame c = third.Simulate(scene.objects, scene.planes, 4, 0.1);
  const RgbdFrame d = first.Simulate(scene.objects, scene.planes, 5, 0.1);
  for (const RgbdFrame* other : {&c, &d}) {
    EXPECT_NE(a.depth, other->depth);
    EXPECT_NE(a.color, other->color);
    // Uncorrelated, not merely different: most valid pixels differ.
    int n_differ = 0;
    for (std::size_t i = 0; i < a.depth.size(); ++i) n_differ += a.depth.pixels[i] != other->depth.pixels[i] ? 1 : 0;
    EXPECT_GT(n_differ, static_cast<int>(n_valid(a) / 2));
  }
}

TEST(FrameSimulatorTest, FramesDoNotDependOnWhichThreadSimulatesThem) {
  const NoisyScene scene;
  const KinectSensorParams params;
  std::vector<RgbdFrame> serial(4);
  {
    FrameSimulator simulator(kKinect, RenderParams{}, params);
    for (std::size_t f = 0; f < serial.size(); ++f) {
      simulator.SimulateInto(scene.objects, scene.planes, static_cast<std::int64_t>(f), 0.0, serial[f]);
    }
  }
  // Two threads at once, each with its own simulator, the frames split between them in
  // another order.
  std::vector<RgbdFrame> parallel(serial.size());
  const auto run = [&](std::vector<std::size_t> indices) {
    FrameSimulator simulator(kKinect, RenderParams{}, params);
    for (const std::size_t f : indices) {
      simulator.SimulateInto(scene.objects, scene.planes, static_cast<std::int64_t>(f), 0.0, parallel[f]);
    }
  };
  std::thread odd(run, std::vector<std::size_t>{3, 1});
  std::thread even(run, std::vector<std::size_t>{2, 0});
  odd.join();
  even.join();
  for (std::size_t f = 0; f < serial.size(); ++f) {
    EXPECT_EQ(serial[f].depth, parallel[f].depth) << "frame " << f;
    EXPECT_EQ(serial[f].color, parallel[f].color) << "frame " << f;
  }
}

TEST(FrameSimulatorTest, TheProjectorViewIsTheSceneSeenFromTheProjector) {
  // With only the IR shadow on, a pixel keeps its depth exactly when the projector sees its
  // point; rendering the projector's view in full (Render, not the depth-only pass) and
  // testing by hand gives the same verdicts.
  KinectSensorParams params = KinectSensorParams::Ideal();
  params.ir_shadow = true;
  const NoisyScene scene;
  FrameSimulator simulator(kKinect, RenderParams{}, params);
  const RgbdFrame frame = simulator.Simulate(scene.objects, scene.planes, 0, 0.0);
  std::vector<SceneObject> objects = scene.objects;
  std::vector<GroundPlane> planes = scene.planes;
  const Pose projector_T_camera = ProjectorFromCamera(params);
  for (SceneObject& object : objects) object.camera_T_model = projector_T_camera * object.camera_T_model;
  for (GroundPlane& plane : planes) plane.d_m += plane.n_camera.dot(projector_T_camera.translation());
  RenderedView projector_view;
  Render(kKinect, objects, planes, RenderParams{}, projector_view);
  const RgbdFrame by_hand = SimulateKinect(simulator.ideal_view(), &projector_view, kKinect, 0, 0.0, params);
  EXPECT_EQ(frame.depth, by_hand.depth);
  const auto n_dropped = std::count(frame.depth.pixels.begin(), frame.depth.pixels.end(), std::uint16_t{0});
  EXPECT_GT(n_dropped, 1000);  // the box's shadow, on the wall and the floor
}

}  // namespace
}  // namespace touchtrack
