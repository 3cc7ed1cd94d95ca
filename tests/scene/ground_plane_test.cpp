#include "touchtrack/scene/ground_plane.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

constexpr float kRadToDeg = 180.0F / std::numbers::pi_v<float>;

// The static scene (the mug on a table, n · p = d known in the camera frame) through the
// ideal or the full sensor model.
struct TableScene {
  Mesh mug = MakeMug();
  StaticScene scene;
  RgbdFrame frame;
  std::vector<std::int32_t> labels;  // of the ideal view: 1 the mug, -2 the table
};
TableScene MakeTableScene(bool full_sensor, float distance_m = 1.0F) {
  TableScene t;
  StaticSceneParams params;
  params.distance_m = distance_m;
  t.scene = MakeStaticScene(t.mug, params);
  KinectSensorParams sensor = full_sensor ? KinectSensorParams{} : KinectSensorParams::Ideal();
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, sensor);
  t.frame = simulator.Simulate({SceneObject{&t.mug, t.scene.camera_T_model, Rgb8{25, 40, 110}, 1}}, {t.scene.table}, 0, 0.0);
  t.labels = simulator.ideal_view().labels;
  return t;
}

// The pixel where a point of the table (world frame, z = 0) appears.
Eigen::Vector2i TablePixel(const TableScene& t, float x_world, float y_world) {
  const Eigen::Vector3f p_camera = t.scene.world_T_camera.inverse() * Eigen::Vector3f(x_world, y_world, 0.0F);
  const Eigen::Vector2f uv = t.frame.intrinsics.Project(p_camera);
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

std::array<Eigen::Vector2i, 3> ThreeTablePixels(const TableScene& t) {
  return {TablePixel(t, -0.2F, 0.0F), TablePixel(t, 0.2F, 0.0F), TablePixel(t, 0.15F, 0.3F)};
}

float AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0F, 1.0F)) * kRadToDeg;
}

TEST(PlaneFromPixelsTest, RecoversTheTableFromThreeClickedPixels) {
  const TableScene t = MakeTableScene(false);
  const Plane plane = PlaneFromPixels(t.frame, ThreeTablePixels(t));
  // The sim's table normal points up, towards the camera: the same orientation.
  EXPECT_LT(AngleDeg(plane.n_camera, t.scene.table.n_camera), 0.5F);
  EXPECT_NEAR(plane.d_m, t.scene.table.d_m, 0.003F);
  EXPECT_LT(plane.d_m, 0.0F) << "the camera must be on the positive side";
  EXPECT_GT(plane.SignedDistanceM(Eigen::Vector3f::Zero()), 0.0F);
}

TEST(PlaneFromPixelsTest, IsCloseWithTheFullSensorModel) {
  const TableScene t = MakeTableScene(true);
  const Plane plane = PlaneFromPixels(t.frame, ThreeTablePixels(t));
  EXPECT_LT(AngleDeg(plane.n_camera, t.scene.table.n_camera), 3.0F);
  EXPECT_NEAR(plane.d_m, t.scene.table.d_m, 0.015F);
}

TEST(PlaneFromPixelsTest, APixelWithoutDepthTakesTheMedianOfItsNeighbours) {
  TableScene t = MakeTableScene(false);
  std::array<Eigen::Vector2i, 3> pixels = ThreeTablePixels(t);
  const Plane reference = PlaneFromPixels(t.frame, pixels);
  t.frame.depth.at(pixels[0].x(), pixels[0].y()) = 0;  // a dropout under the click
  const Plane plane = PlaneFromPixels(t.frame, pixels);
  EXPECT_LT(AngleDeg(plane.n_camera, reference.n_camera), 0.5F);
  EXPECT_NEAR(plane.d_m, reference.d_m, 0.003F);
}

TEST(PlaneFromPixelsTest, CollinearPixelsAreAnError) {
  const TableScene t = MakeTableScene(false);
  const std::array<Eigen::Vector2i, 3> pixels = {Eigen::Vector2i(200, 400), Eigen::Vector2i(300, 400),
                                                 Eigen::Vector2i(400, 400)};
  try {
    (void)PlaneFromPixels(t.frame, pixels);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("plane from pixels: pixels (200, 400), (300, 400), (400, 400) give collinear points"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("expected three points spanning a plane, not on one line"), std::string::npos) << message;
  }
  // A repeated pixel is the degenerate case of the same.
  EXPECT_THROW((void)PlaneFromPixels(t.frame, {pixels[0], pixels[0], pixels[2]}), Error);
}

TEST(PlaneFromPixelsTest, APixelWithNoDepthNearbyIsAnError) {
  TableScene t = MakeTableScene(false);
  std::array<Eigen::Vector2i, 3> pixels = ThreeTablePixels(t);
  const Eigen::Vector2i hole = pixels[1];
  for (int y = hole.y() - 3; y <= hole.y() + 3; ++y) {
    for (int x = hole.x() - 3; x <= hole.x() + 3; ++x) t.frame.depth.at(x, y) = 0;
  }
  try {
    (void)PlaneFromPixels(t.frame, pixels);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    const std::string expected = "plane from pixels: pixel 2 (" + std::to_string(hole.x()) + ", " +
                                 std::to_string(hole.y()) +
                                 ") has no depth within 2 px; expected pixels on a measured surface";
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(PlaneFromPixelsTest, APixelOutsideTheImageIsAnError) {
  const TableScene t = MakeTableScene(false);
  std::array<Eigen::Vector2i, 3> pixels = ThreeTablePixels(t);
  pixels[2] = Eigen::Vector2i(640, 10);
  try {
    (void)PlaneFromPixels(t.frame, pixels);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "plane from pixels: pixel 3 (640, 10) is outside the 640x480 image");
  }
}

TEST(FitGroundPlaneTest, FindsTheTableUnderTheMug) {
  for (const bool full_sensor : {false, true}) {
    const TableScene t = MakeTableScene(full_sensor);
    const UnprojectResult unprojected = Unproject(t.frame);
    const GroundPlaneResult fit = FitGroundPlane(unprojected.cloud_camera);
    ASSERT_TRUE(fit.valid) << fit.reason;
    EXPECT_LT(AngleDeg(fit.plane.n_camera, t.scene.table.n_camera), full_sensor ? 1.0F : 0.2F);
    EXPECT_NEAR(fit.plane.d_m, t.scene.table.d_m, full_sensor ? 0.005F : 0.001F);
    EXPECT_EQ(fit.n_points, unprojected.cloud_camera.size());
    // Nearly all points are table; the mug's few thousand are not.
    EXPECT_GT(fit.n_inliers, fit.n_points * 8 / 10);
    EXPECT_LT(fit.n_inliers, fit.n_points);
    EXPECT_LE(fit.rms_m, GroundPlaneParams{}.inlier_distance_m);
  }
}

TEST(FitGroundPlaneTest, IsDeterministicInTheSeed) {
  const TableScene t = MakeTableScene(true);
  const UnprojectResult unprojected = Unproject(t.frame);
  const GroundPlaneResult a = FitGroundPlane(unprojected.cloud_camera);
  const GroundPlaneResult b = FitGroundPlane(unprojected.cloud_camera);
  EXPECT_EQ(a.plane.n_camera, b.plane.n_camera);
  EXPECT_EQ(a.plane.d_m, b.plane.d_m);
  EXPECT_EQ(a.n_inliers, b.n_inliers);
}

TEST(FitGroundPlaneTest, PrefersTheSupportingPlaneOverALargerWall) {
  // A table below and a wall filling the upper image, nearer and larger in pixels.
  const TableScene t = MakeTableScene(false, 1.2F);
  GroundPlane wall;
  wall.n_camera = Eigen::Vector3f(0.0F, 0.0F, -1.0F);
  wall.d_m = -1.1F;  // z = 1.1 m, in front of the table's far part
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams::Ideal());
  const RgbdFrame frame = simulator.Simulate({}, {t.scene.table, wall}, 0, 0.0);
  const UnprojectResult unprojected = Unproject(frame);
  std::size_t n_wall = 0;
  for (const Eigen::Vector3f& p : unprojected.cloud_camera.points) n_wall += static_cast<std::size_t>(std::abs(p.z() - 1.1F) < 0.002F);
  ASSERT_GT(n_wall, unprojected.cloud_camera.size() / 2) << "the test needs the wall to be the larger plane";

  const GroundPlaneResult preferred = FitGroundPlane(unprojected.cloud_camera);
  ASSERT_TRUE(preferred.valid) << preferred.reason;
  EXPECT_LT(AngleDeg(preferred.plane.n_camera, t.scene.table.n_camera), 0.5F);

  GroundPlaneParams largest;
  largest.up_weight = 0.0F;  // the largest plane wins
  const GroundPlaneResult wall_fit = FitGroundPlane(unprojected.cloud_camera, largest);
  ASSERT_TRUE(wall_fit.valid) << wall_fit.reason;
  EXPECT_LT(AngleDeg(wall_fit.plane.n_camera, wall.n_camera), 0.5F);
}

// The camera 5 cm above the table, as the thesis' Kinect stood on it: the sensor measures the
// table only as a narrow strip, whose tilt about its length is noise. That is no plane (the
// detector then falls back to the camera's up), rather than a wrong one that cuts the mug away.
TEST(FitGroundPlaneTest, ATableSeenEdgeOnIsNoPlaneWithAReason) {
  const Mesh mug = MakeMug();
  StaticSceneParams params;
  params.camera_height_m = 0.05F;
  const StaticScene scene = MakeStaticScene(mug, params);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  const RgbdFrame frame = simulator.Simulate({SceneObject{&mug, scene.camera_T_model, Rgb8{25, 40, 110}, 1}}, {scene.table}, 0, 0.0);
  const PointCloud cloud = Unproject(frame).cloud_camera;
  const GroundPlaneResult fit = FitGroundPlane(cloud);
  EXPECT_FALSE(fit.valid) << "a plane " << AngleDeg(fit.plane.n_camera, scene.table.n_camera) << "° off the table";
  EXPECT_LT(fit.extent_m, GroundPlaneParams{}.min_extent_m);
  EXPECT_NE(fit.reason.find("below min_extent_m"), std::string::npos) << fit.reason;
  // The check off: a plane is reported, its normal far off the table's.
  GroundPlaneParams any_extent;
  any_extent.min_extent_m = 0.0F;
  const GroundPlaneResult strip = FitGroundPlane(cloud, any_extent);
  ASSERT_TRUE(strip.valid) << strip.reason;
  EXPECT_GT(AngleDeg(strip.plane.n_camera, scene.table.n_camera), 10.0F);
  // From 50 cm above, the same table spans far more than min_extent_m.
  const TableScene high = MakeTableScene(true);
  const GroundPlaneResult table = FitGroundPlane(Unproject(high.frame).cloud_camera);
  ASSERT_TRUE(table.valid) << table.reason;
  EXPECT_GT(table.extent_m, 5.0F * GroundPlaneParams{}.min_extent_m);
}

TEST(FitGroundPlaneTest, TooFewPointsIsNoPlaneWithAReason) {
  PointCloud cloud;
  cloud.points = {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 1)};
  const GroundPlaneResult fit = FitGroundPlane(cloud);
  EXPECT_FALSE(fit.valid);
  EXPECT_EQ(fit.reason, "fewer than 3 points; no plane to fit");
  // Points on a line give no plane either.
  for (int i = 0; i < 100; ++i) cloud.points.emplace_back(0.01F * static_cast<float>(i), 0.0F, 1.0F);
  EXPECT_FALSE(FitGroundPlane(cloud).valid);
}

TEST(RemovePlaneTest, KeepsOnlyWhatIsAboveThePlaneByMoreThanTheTolerance) {
  const TableScene t = MakeTableScene(false);
  const UnprojectResult unprojected = Unproject(t.frame);
  const PointCloud& cloud = unprojected.cloud_camera;
  Plane table;
  table.n_camera = t.scene.table.n_camera;
  table.d_m = t.scene.table.d_m;
  const float tolerance_m = 0.005F;
  const RemovePlaneResult kept = RemovePlane(cloud, table, tolerance_m);
  EXPECT_TRUE(kept.cloud_camera.IsConsistent());
  EXPECT_EQ(kept.cloud_camera.size() + kept.n_removed, cloud.size());
  // The oracle is the renderer's labels: what is kept is mug, and the mug is kept except
  // within the tolerance of the table (its bottom rim).
  std::size_t n_mug_high = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto label = t.labels[static_cast<std::size_t>(cloud.pixel_index[i])];
    if (label == 1 && table.SignedDistanceM(cloud.points[i]) > tolerance_m + 0.001F) ++n_mug_high;
  }
  EXPECT_GE(kept.cloud_camera.size(), n_mug_high);
  EXPECT_GT(n_mug_high, 1000U);
  for (std::size_t i = 0; i < kept.cloud_camera.size(); ++i) {
    EXPECT_GT(table.SignedDistanceM(kept.cloud_camera.points[i]), tolerance_m);
    const int pixel = kept.cloud_camera.pixel_index[i];
    EXPECT_EQ(t.labels[static_cast<std::size_t>(pixel)], 1) << "kept a point that is not the mug";
    // Every array follows its point: the pixel index still unprojects to the point.
    const Eigen::Vector3f p = t.frame.intrinsics.Unproject(static_cast<float>(pixel % 640), static_cast<float>(pixel / 640),
                                                            kept.cloud_camera.points[i].z());
    EXPECT_LT((p - kept.cloud_camera.points[i]).norm(), 1e-5F);
  }
}

}  // namespace
}  // namespace touchtrack
