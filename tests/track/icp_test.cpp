#include "touchtrack/track/icp.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

constexpr float kDeg = std::numbers::pi_v<float> / 180.0F;

TEST(IcpTest, JacobianMatchesNumericDerivative) {
  const Eigen::Vector3f p(0.05F, -0.02F, 0.9F);
  const Eigen::Vector3f n = Eigen::Vector3f(0.3F, -0.5F, -0.8F).normalized();
  const Eigen::Vector3f q(0.052F, -0.017F, 0.905F);
  const auto residual = [&](const Vector6f& delta) {
    const Pose moved = ExpSE3(delta);
    return static_cast<double>((moved.linear() * n).dot(moved * p - q));
  };
  const Vector6f analytic = PointToPlaneJacobian(n, q);
  for (int i = 0; i < 6; ++i) {
    Vector6f step = Vector6f::Zero();
    step[i] = 1e-3F;
    const double numeric = (residual(step) - residual(-step)) / 2e-3;
    EXPECT_NEAR(analytic[i], numeric, 1e-4) << "component " << i;
  }
}

struct IdealScene {
  Mesh mesh;
  Pose camera_T_model;
  RgbdFrame frame;
};

IdealScene Simulate(Mesh mesh, float yaw_deg) {
  StaticSceneParams params;
  params.yaw_deg = yaw_deg;
  const StaticScene scene = MakeStaticScene(mesh, params);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams::Ideal());
  IdealScene out{std::move(mesh), scene.camera_T_model, {}};
  out.frame = simulator.Simulate({SceneObject{&out.mesh, scene.camera_T_model, Rgb8{}, 1}}, {scene.table}, 0, 0.0);
  // The tracker sees the scene with the ground plane removed.
  for (std::size_t i = 0; i < out.frame.depth.pixels.size(); ++i) {
    if (simulator.ideal_view().labels[i] != 1) out.frame.depth.pixels[i] = 0;
  }
  return out;
}

// The vertices a camera sees with the model at camera_T_model (a z-buffer test), as a
// tracker chooses its template at the predicted pose.
std::vector<std::uint32_t> VisibleVertices(const Mesh& mesh, const Pose& camera_T_model) {
  RenderedView view;
  const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
  Render(camera, {SceneObject{&mesh, camera_T_model, Rgb8{}, 1}}, {}, RenderParams{}, view);
  std::vector<std::uint32_t> visible;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f p = camera_T_model * mesh.vertices[i];
    const Eigen::Vector2f uv = camera.Project(p);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (!camera.Contains(u, v)) continue;
    if (std::abs(view.depth_m[view.Index(u, v)] - p.z()) < 0.003F) visible.push_back(static_cast<std::uint32_t>(i));
  }
  return visible;
}

// symmetric: only the rotation's axis part is checked (the mug's turn about its own axis
// is held by the handle alone, which ICP does not recover; the tracker re-checks it).
void ExpectConvergesFromPerturbations(const IdealScene& scene, const char* name, float offset_m, float offset_deg,
                                      bool symmetric = false) {
  const IcpScene measured{&scene.frame.depth, scene.frame.depth_unit_m, scene.frame.intrinsics};
  IcpParams params;
  params.nearest_iterations = 30;
  std::mt19937 random(7);
  std::normal_distribution<float> gaussian;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3f t_dir = Eigen::Vector3f(gaussian(random), gaussian(random), gaussian(random)).normalized();
    const Eigen::Vector3f r_dir = Eigen::Vector3f(gaussian(random), gaussian(random), gaussian(random)).normalized();
    // The perturbation is about the object's own centre (as a tracker's motion is).
    Pose offset = Pose::Identity();
    offset.linear() = ExpSO3(offset_deg * kDeg * r_dir);
    offset.translation() = offset_m * t_dir;
    const Eigen::Vector3f centre = scene.camera_T_model * Eigen::Vector3f(0.0F, 0.0F, 0.045F);
    Pose about_centre = Pose::Identity();
    about_centre.translation() = centre;
    const Pose start = about_centre * offset * about_centre.inverse() * scene.camera_T_model;
    const std::vector<std::uint32_t> visible = VisibleVertices(scene.mesh, start);
    const IcpTemplate model{&scene.mesh.vertices, &scene.mesh.normals, &visible};
    const IcpResult result = RunIcp(model, measured, start, params);
    const float translation_error_mm = 1000.0F * (result.camera_T_model.translation() - scene.camera_T_model.translation()).norm();
    const float rotation_error_deg =
        symmetric ? std::acos(std::clamp(result.camera_T_model.linear().col(2).dot(scene.camera_T_model.linear().col(2)), -1.0F, 1.0F)) / kDeg
                  : RotationAngleBetweenRad(result.camera_T_model, scene.camera_T_model) / kDeg;
    EXPECT_LE(translation_error_mm, 0.5F) << name << " trial " << trial;
    EXPECT_LE(rotation_error_deg, 0.5F) << name << " trial " << trial;
    EXPECT_GT(result.n_correspondences, 500) << name;
    EXPECT_LT(result.rms_residual_m, 0.0005F) << name;
  }
}

TEST(IcpTest, ConvergesFromPerturbationsOnIdealFrames) {
  ExpectConvergesFromPerturbations(Simulate(MakeDuck(), 30.0F), "duck", 0.02F, 15.0F);
  // The mug from 20 mm / 15° still diverges in 1 of 10 trials (a near-singular system:
  // its turn about the axis); from 10 mm / 8° it converges in all.
  ExpectConvergesFromPerturbations(Simulate(MakeMug(), 60.0F), "mug", 0.01F, 8.0F, /*symmetric=*/true);
}

TEST(IcpTest, PointsInFrontOfTheModelAreOccludersNotPairs) {
  IdealScene scene = Simulate(MakeDuck(), 30.0F);
  // A band of the image 0.2 m nearer than everything: like a hand across the object.
  int n_covered = 0;
  for (int y = 200; y < 230; ++y) {
    for (int x = 0; x < scene.frame.depth.width; ++x) {
      std::uint16_t& raw = scene.frame.depth.pixels[static_cast<std::size_t>(y * scene.frame.depth.width + x)];
      if (raw != 0) raw = static_cast<std::uint16_t>(raw - 200);
      ++n_covered;
    }
  }
  ASSERT_GT(n_covered, 0);
  const IcpTemplate model{&scene.mesh.vertices, &scene.mesh.normals, nullptr};
  const IcpScene measured{&scene.frame.depth, scene.frame.depth_unit_m, scene.frame.intrinsics};
  const IcpResult result = RunIcp(model, measured, scene.camera_T_model, IcpParams{});
  EXPECT_GT(result.n_occluded, 20);
  EXPECT_LT(1000.0F * (result.camera_T_model.translation() - scene.camera_T_model.translation()).norm(), 0.5F);
}

// A template of the mug's side wall alone cannot see a slide along the mug's axis: ICP keeps
// (nearly) whatever axial offset it starts with. The centre prior holds that direction to the
// prior's pose, and hardly moves one the depth sees: a prior 3 mm off radially shifts the
// result by under a tenth of that.
TEST(IcpTest, TheCentrePriorHoldsADirectionTheDepthCannotSee) {
  const IdealScene scene = Simulate(MakeMug(), 60.0F);
  std::vector<std::uint32_t> wall;
  for (const std::uint32_t i : VisibleVertices(scene.mesh, scene.camera_T_model)) {
    if (std::abs(scene.mesh.normals[i].z()) < 0.1F) wall.push_back(i);
  }
  ASSERT_GT(wall.size(), 200U);
  const IcpTemplate model{&scene.mesh.vertices, &scene.mesh.normals, &wall};
  const IcpScene measured{&scene.frame.depth, scene.frame.depth_unit_m, scene.frame.intrinsics};
  const Eigen::Vector3f axis = scene.camera_T_model.linear().col(2);
  const Eigen::Vector3f radial = scene.camera_T_model.linear().col(0);
  Pose start = scene.camera_T_model;
  start.translation() += 0.008F * axis + 0.004F * radial;
  const auto offset_mm = [&](const IcpResult& result, const Eigen::Vector3f& direction) {
    return 1000.0F * direction.dot(result.camera_T_model.translation() - scene.camera_T_model.translation());
  };
  const IcpResult free = RunIcp(model, measured, start, IcpParams{});
  EXPECT_GT(offset_mm(free, axis), 6.0F);  // the wall (its ends aside) cannot tell
  EXPECT_NEAR(offset_mm(free, radial), 0.0F, 0.3F);

  const IcpResult held = RunIcp(model, measured, start, IcpParams{}, IcpCentrePrior{scene.camera_T_model, 20.0F});
  EXPECT_NEAR(offset_mm(held, axis), 0.0F, 0.3F);
  EXPECT_NEAR(offset_mm(held, radial), 0.0F, 0.3F);

  Pose prior_off = scene.camera_T_model;
  prior_off.translation() += 0.003F * radial;
  const IcpResult pulled = RunIcp(model, measured, start, IcpParams{}, IcpCentrePrior{prior_off, 20.0F});
  EXPECT_LT(std::abs(offset_mm(pulled, radial)), 0.3F);
  EXPECT_NEAR(offset_mm(pulled, axis), 0.0F, 0.3F);
}

// A mug's handle seen from its side is a strip a few pixels wide in front of a far background:
// every pixel of it lies within edge_reach_px of a jump to farther depth. Seen face-on, its
// points pair (the edge rule is for surfaces seen obliquely, a rim edge-on); with the rule for
// every point (edge_max_normal_dot 1) nothing of it would.
TEST(IcpTest, AThinStripFacingTheCameraPairsAtItsEdges) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  DepthImage depth(intrinsics.width_px, intrinsics.height_px, 1500);  // the background, 1.5 m
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;
  for (int y = 200; y < 280; ++y) {
    for (int x = 318; x < 322; ++x) {  // 4 pixels wide, 0.9 m away
      depth.at(x, y) = 900;
      points.push_back(intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), 0.9F));
      normals.push_back(-Eigen::Vector3f::UnitZ());
    }
  }
  const IcpTemplate model{&points, &normals, nullptr};
  const IcpScene scene{&depth, 0.001F, intrinsics};
  const IcpParams defaults;
  ASSERT_GE(defaults.edge_reach_px, 2);
  const IcpResult faced = RunIcp(model, scene, Pose::Identity(), defaults);
  EXPECT_EQ(faced.n_correspondences, static_cast<int>(points.size()));
  EXPECT_TRUE(faced.converged);
  IcpParams every_point = defaults;
  every_point.edge_max_normal_dot = 1.0F;
  const IcpResult excluded = RunIcp(model, scene, Pose::Identity(), every_point);
  EXPECT_EQ(excluded.n_correspondences, 0);
  EXPECT_FALSE(excluded.converged);
}

TEST(IcpTest, MissingInputIsAnErrorAndAnEmptySceneDoesNotConverge) {
  const Mesh duck = MakeDuck();
  const DepthImage empty(640, 480);
  const IcpScene scene{&empty, 0.001F, CameraIntrinsics::KinectV1()};
  EXPECT_THROW((void)RunIcp(IcpTemplate{}, scene, Pose::Identity(), IcpParams{}), Error);
  const IcpTemplate model{&duck.vertices, &duck.normals, nullptr};
  EXPECT_THROW((void)RunIcp(model, IcpScene{}, Pose::Identity(), IcpParams{}), Error);
  const std::vector<std::uint32_t> bad_subset = {static_cast<std::uint32_t>(duck.vertices.size())};
  EXPECT_THROW((void)RunIcp(IcpTemplate{&duck.vertices, &duck.normals, &bad_subset}, scene, Pose::Identity(), IcpParams{}),
               Error);
  Pose in_front = Pose::Identity();
  in_front.translation() = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  const IcpResult result = RunIcp(model, scene, in_front, IcpParams{});
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.n_correspondences, 0);
  EXPECT_TRUE(result.camera_T_model.isApprox(in_front));
}

}  // namespace
}  // namespace touchtrack
