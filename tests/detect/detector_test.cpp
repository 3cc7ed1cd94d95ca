#include "touchtrack/detect/detector.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "detect_scenes.h"
#include "touchtrack/core/error.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

struct Models {
  Mesh mug = MakeMug();
  Mesh duck = MakeDuck();
  PreparedModel mug_model = Prepare(mug);
  PreparedModel duck_model = Prepare(duck);
};
const Models& SharedModels() {
  static const Models models;
  return models;
}

// The mug alone on a table (the static scene), through the ideal or the full sensor.
struct Still {
  StaticScene scene;
  RgbdFrame frame;
};
Still MugOnTable(bool full_sensor, float distance_m = 0.9F, float yaw_deg = 40.0F,  // 40°: the handle behind
                 float camera_height_m = StaticSceneParams{}.camera_height_m) {
  const Models& models = SharedModels();
  StaticSceneParams params;
  params.distance_m = distance_m;
  params.yaw_deg = yaw_deg;
  params.camera_height_m = camera_height_m;
  Still still;
  still.scene = MakeStaticScene(models.mug, params);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{},
                           full_sensor ? KinectSensorParams{} : KinectSensorParams::Ideal());
  still.frame = simulator.Simulate({SceneObject{&models.mug, still.scene.camera_T_model, Rgb8{25, 40, 110}, 1}},
                                   {still.scene.table}, 0, 0.0);
  return still;
}

TEST(DetectorTest, FindsTheMugOnATableWithTheIdealSensor) {
  const Models& models = SharedModels();
  const Still still = MugOnTable(false);
  const DetectResult result = Detect(models.mug_model, still.frame, std::nullopt);
  ASSERT_TRUE(result.valid) << result.reason;
  const DetectInstance& best = result.instances.front();
  // ADD-S within 8 mm (10 % of the diameter is 12). Not ADD: with the handle mostly behind
  // the cup, as here, a turn about its axis scores about as well.
  EXPECT_LT(testing::AddSError(models.mug.vertices, best.camera_T_model, still.scene.camera_T_model), 0.008F);
  EXPECT_GE(best.score, DetectParams{}.acceptance_score);
  EXPECT_NEAR(best.score, best.support - best.penalty - best.contour_penalty - best.unexplained, 1e-4F);
  EXPECT_GT(best.support, 0.6F);
  EXPECT_LT(best.penalty, 0.15F);
  EXPECT_GT(best.icp_iterations, 0);
  // The fitted ground plane is the table.
  ASSERT_TRUE(result.has_ground_plane);
  EXPECT_GT(result.ground_plane.n_camera.dot(still.scene.table.n_camera), 0.999F);
  // Counts and timings are filled in.
  EXPECT_GT(result.n_scene_points, result.n_candidate_points);
  EXPECT_GT(result.n_cells, 100U);
  EXPECT_GT(result.n_iterations, 0);
  EXPECT_LE(result.n_iterations, result.n_iterations_planned);
  EXPECT_GT(result.n_hypotheses, 0U);
  EXPECT_GT(result.timings.total_s, 0.0);
  EXPECT_GE(result.timings.total_s, result.timings.search_s + result.timings.refine_s);
}

TEST(DetectorTest, FindsTheTurnAboutTheAxisWhenTheHandleFacesTheCamera) {
  const Models& models = SharedModels();
  for (const float yaw_deg : {-140.0F, -40.0F}) {  // the handle towards the camera's side
    const Still still = MugOnTable(false, 0.9F, yaw_deg);
    const DetectResult result = Detect(models.mug_model, still.frame, std::nullopt);
    ASSERT_TRUE(result.valid) << result.reason;
    EXPECT_LT(testing::AddError(models.mug.vertices, result.instances.front().camera_T_model, still.scene.camera_T_model),
              0.003F)
        << "yaw " << yaw_deg;
  }
}

// Seen from its side (the camera 10 cm above the table, the touch study's view), a mug's
// top and bottom look alike: the detector turns each instance over and keeps the upright
// one (upright_bonus), with the table given and without a plane.
TEST(DetectorTest, AMugSeenFromItsSideIsFoundStandingNotUpsideDown) {
  const Models& models = SharedModels();
  int n_upright = 0;
  int n_detections = 0;
  for (int i = 0; i < 24; ++i) {
    const float yaw_deg = 15.0F * static_cast<float>(i);
    const Still still = MugOnTable(true, 1.0F, yaw_deg, 0.1F);
    const Eigen::Vector3f up_true = still.scene.camera_T_model.linear().col(2);
    const std::optional<Plane> table = Plane{still.scene.table.n_camera, still.scene.table.d_m};
    for (const std::uint64_t seed : {1U, 2U}) {
      DetectParams no_plane;
      no_plane.fit_ground_plane = false;
      no_plane.seed = seed;
      for (const std::optional<Plane>& ground : {table, std::optional<Plane>{}}) {
        const std::string where = "yaw " + std::to_string(yaw_deg) + ", seed " + std::to_string(seed) +
                                  (ground ? ", table given" : ", no plane");
        const DetectResult result = Detect(models.mug_model, still.frame, ground, no_plane);
        ASSERT_TRUE(result.valid) << where << ": " << result.reason;
        ++n_detections;
        const Pose& found = result.instances.front().camera_T_model;
        const bool upright = found.linear().col(2).dot(up_true) > 0.95F;
        n_upright += static_cast<int>(upright);
        if (upright) {
          EXPECT_LT(testing::AddSError(models.mug.vertices, found, still.scene.camera_T_model), 0.008F) << where;
        } else {
          std::cout << where << ": upside down\n";
        }
      }
    }
  }
  // (Without the turned-over candidates and the bonus: 6 of 16 upside down. Without the
  // rounds of turns and their guard, yaw 195 with seed 1 and no plane found nothing.)
  EXPECT_GE(n_upright, n_detections - 1);
}

// Seen from its side, a mug standing and the same mug upside down fit the depth nearly
// alike. With a prior (a tracker searching near the pose it lost a moment ago), the instance
// within the prior's turn ranks first: the prior decides what depth cannot.
TEST(DetectorTest, APriorDecidesBetweenPosesTheDepthCannotTellApart) {
  const Models& models = SharedModels();
  DetectParams no_plane;
  no_plane.fit_ground_plane = false;
  Detector detector(models.mug_model, no_plane);
  const float max_turn_rad = 30.0F * std::numbers::pi_v<float> / 180.0F;
  int n_followed = 0;
  for (const float yaw_deg : {0.0F, 90.0F, 180.0F, 270.0F}) {
    SCOPED_TRACE("yaw " + std::to_string(yaw_deg));
    const Still still = MugOnTable(true, 1.0F, yaw_deg, 0.1F);
    const PointCloud cloud = Unproject(still.frame).cloud_camera;
    const Pose& standing = still.scene.camera_T_model;
    Pose turned_over = standing;  // a half turn about the model's x axis through its centre
    turned_over.linear() = standing.linear() * Eigen::AngleAxisf(std::numbers::pi_v<float>, Eigen::Vector3f::UnitX()).toRotationMatrix();
    turned_over.translation() = standing * models.mug_model.center_model - turned_over.linear() * models.mug_model.center_model;
    const auto up = [&](const DetectResult& result) {
      return result.instances.front().camera_T_model.linear().col(2).dot(standing.linear().col(2));
    };
    // The standing prior: standing, as found without one, and within the prior's turn.
    const DetectResult near_standing = detector.Detect(cloud, still.frame.intrinsics, std::nullopt, DetectPrior{standing, max_turn_rad});
    ASSERT_TRUE(near_standing.valid) << near_standing.reason;
    EXPECT_GT(up(near_standing), 0.95F);
    EXPECT_LT(RotationAngleBetweenRad(near_standing.instances.front().camera_T_model, standing), max_turn_rad);
    // The prior upside down: the instance found is upside down.
    const DetectResult near_over = detector.Detect(cloud, still.frame.intrinsics, std::nullopt, DetectPrior{turned_over, max_turn_rad});
    ASSERT_TRUE(near_over.valid) << near_over.reason;
    n_followed += static_cast<int>(up(near_over) < -0.95F);
  }
  EXPECT_EQ(n_followed, 4);
  // A prior that allows any turn is no prior: the standing mug ranks first (upright_bonus).
  const Still still = MugOnTable(true, 1.0F, 0.0F, 0.1F);
  const DetectResult any_turn = detector.Detect(Unproject(still.frame).cloud_camera, still.frame.intrinsics, std::nullopt,
                                                DetectPrior{still.scene.camera_T_model, 4.0F});
  ASSERT_TRUE(any_turn.valid) << any_turn.reason;
  EXPECT_GT(any_turn.instances.front().camera_T_model.linear().col(2).dot(still.scene.camera_T_model.linear().col(2)), 0.95F);
}

TEST(DetectorTest, SameSeedSamePoseAndABufferReusingDetectorAgrees) {
  const Models& models = SharedModels();
  const Still a = MugOnTable(true, 1.2F, 10.0F);
  const Still b = MugOnTable(true, 0.7F, 200.0F);
  const DetectResult first = Detect(models.mug_model, a.frame, std::nullopt);
  const DetectResult again = Detect(models.mug_model, a.frame, std::nullopt);
  ASSERT_TRUE(first.valid) << first.reason;
  ASSERT_TRUE(again.valid);
  EXPECT_TRUE(first.instances.front().camera_T_model.matrix() == again.instances.front().camera_T_model.matrix());
  EXPECT_EQ(first.instances.front().score, again.instances.front().score);
  EXPECT_EQ(first.n_hypotheses, again.n_hypotheses);
  // One detector across frames (its buffers reused) gives what a fresh one gives.
  Detector detector(models.mug_model, DetectParams{});
  (void)detector.Detect(a.frame);
  const DetectResult on_b = detector.Detect(b.frame);
  const DetectResult on_a = detector.Detect(a.frame);
  ASSERT_TRUE(on_a.valid);
  EXPECT_TRUE(on_a.instances.front().camera_T_model.matrix() == first.instances.front().camera_T_model.matrix());
  EXPECT_TRUE(on_b.valid) << on_b.reason;
  // Another seed searches differently but finds the same mug.
  DetectParams other;
  other.seed = 7;
  const DetectResult seven = Detect(models.mug_model, a.frame, std::nullopt, other);
  ASSERT_TRUE(seven.valid) << seven.reason;
  EXPECT_LT(testing::AddSError(models.mug.vertices, seven.instances.front().camera_T_model, a.scene.camera_T_model),
            0.1F * models.mug_model.diameter_m);
}

TEST(DetectorTest, AcceptsAGivenPlaneAndAPointCloud) {
  const Models& models = SharedModels();
  const Still still = MugOnTable(true);
  const Plane table{still.scene.table.n_camera, still.scene.table.d_m};
  const float limit = 0.1F * models.mug_model.diameter_m;
  DetectParams no_fit;
  no_fit.fit_ground_plane = false;
  const DetectResult given = Detect(models.mug_model, still.frame, table, no_fit);
  ASSERT_TRUE(given.valid) << given.reason;
  EXPECT_EQ(given.ground_plane.d_m, table.d_m);
  EXPECT_LT(testing::AddSError(models.mug.vertices, given.instances.front().camera_T_model, still.scene.camera_T_model), limit);
  // The unprojected cloud, with its pixel indices and without (then projected).
  PointCloud cloud = Unproject(still.frame).cloud_camera;
  const DetectResult organised = Detect(models.mug_model, cloud, still.frame.intrinsics, table);
  ASSERT_TRUE(organised.valid) << organised.reason;
  EXPECT_LT(testing::AddSError(models.mug.vertices, organised.instances.front().camera_T_model, still.scene.camera_T_model),
            limit);
  cloud.pixel_index.clear();
  cloud.normals.clear();
  const DetectResult projected = Detect(models.mug_model, cloud, still.frame.intrinsics, table);
  ASSERT_TRUE(projected.valid) << projected.reason;
  EXPECT_LT(testing::AddSError(models.mug.vertices, projected.instances.front().camera_T_model, still.scene.camera_T_model),
            limit);
}

TEST(DetectorTest, ReturnsEveryInstanceRanked) {
  // Two mugs 25 cm apart on the table; no early stop, so the search sees both.
  const Models& models = SharedModels();
  const Still still = MugOnTable(true, 0.9F, 40.0F);
  const Pose world_T_camera = still.scene.world_T_camera;
  Pose world_T_second = Pose::Identity();
  world_T_second.linear() = Eigen::AngleAxisf(2.0F, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  world_T_second.translation() = Eigen::Vector3f(0.25F, 0.05F, 0.0F);
  const Pose camera_T_second = world_T_camera.inverse() * world_T_second;
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  const RgbdFrame frame = simulator.Simulate({SceneObject{&models.mug, still.scene.camera_T_model, Rgb8{25, 40, 110}, 1},
                                              SceneObject{&models.mug, camera_T_second, Rgb8{25, 40, 110}, 2}},
                                             {still.scene.table}, 0, 0.0);
  DetectParams params;
  params.early_stop_score = 2.0F;  // never
  const DetectResult result = Detect(models.mug_model, frame, std::nullopt, params);
  ASSERT_TRUE(result.valid) << result.reason;
  ASSERT_EQ(result.instances.size(), 2U);
  EXPECT_GE(result.instances[0].score, result.instances[1].score);
  const float limit = 0.1F * models.mug_model.diameter_m;
  int n_first = 0;
  int n_second = 0;
  for (const DetectInstance& instance : result.instances) {
    n_first += static_cast<int>(testing::AddSError(models.mug.vertices, instance.camera_T_model, still.scene.camera_T_model) < limit);
    n_second += static_cast<int>(testing::AddSError(models.mug.vertices, instance.camera_T_model, camera_T_second) < limit);
  }
  EXPECT_EQ(n_first, 1);
  EXPECT_EQ(n_second, 1);
}

TEST(DetectorTest, NothingToFindIsNotValidWithTheReason) {
  const Models& models = SharedModels();
  Detector detector(models.mug_model, DetectParams{});
  // No depth image at all.
  EXPECT_EQ(detector.Detect(RgbdFrame{}).reason, "the frame has no depth image");
  // A depth image without a single measurement.
  RgbdFrame dark;
  dark.depth = DepthImage(640, 480);
  const DetectResult no_depth = detector.Detect(dark);
  EXPECT_FALSE(no_depth.valid);
  EXPECT_EQ(no_depth.reason, "no depth in range [0.2, 4] m");
  EXPECT_TRUE(no_depth.instances.empty());
  // The table alone: nothing above the ground plane.
  StaticSceneParams params;
  const StaticScene scene = MakeStaticScene(models.mug, params);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  const DetectResult table_only = detector.Detect(simulator.Simulate({}, {scene.table}, 0, 0.0));
  EXPECT_FALSE(table_only.valid);
  EXPECT_TRUE(table_only.has_ground_plane);
  EXPECT_NE(table_only.reason.find("occupied cells above the ground plane; expected at least 20 (min_scene_cells)"),
            std::string::npos)
      << table_only.reason;
  // An empty cloud.
  EXPECT_FALSE(detector.Detect(PointCloud{}, CameraIntrinsics::KinectV1()).valid);
}

TEST(DetectorTest, DepthThatDoesNotMatchItsIntrinsicsIsAnError) {
  const Models& models = SharedModels();
  RgbdFrame frame;
  frame.depth = DepthImage(320, 240);
  try {
    (void)Detect(models.mug_model, frame, std::nullopt);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "detect: the depth image is 320x240 but the intrinsics are for 640x480; expected the intrinsics of the "
              "depth image");
  }
}

TEST(DetectorTest, ContradictoryParametersAndAnUnpreparedModelAreErrors) {
  const Models& models = SharedModels();
  DetectParams params;
  params.min_depth_m = 2.0F;
  params.max_depth_m = 1.0F;
  try {
    Detector detector(models.mug_model, params);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "detect: min_depth_m 2 is not below max_depth_m 1");
  }
  try {
    Detector detector(PreparedModel{}, DetectParams{});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "detect: the model is not prepared; expected a model from Prepare or LoadPreparedModel");
  }
}

}  // namespace
}  // namespace touchtrack
