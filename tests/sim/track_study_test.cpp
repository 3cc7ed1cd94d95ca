// The track study reproduces the thesis' chapter 4 set-up: the track's size, the train's
// constant speed and peak angular speed, the 6 × 2 runs per object, the object standing on
// its wagon in view, and a motion capture whose recording and calibration points agree
// with the true poses to within their stated noise.
#include "touchtrack/sim/track_study.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/io/trajectory.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

std::vector<ScenarioModel> MugAndDuck() { return {{1, "mug", MakeMug()}, {2, "duck", MakeDuck()}}; }

float FloorDistance(const Pose& mocap_T_camera, const Eigen::Vector3f& p_mocap) {
  return (p_mocap - mocap_T_camera.translation()).head<2>().norm();
}

TEST(TrackStudyTest, CameraIsTheThesisEq43) {
  const Pose mocap_T_camera = ThesisMocapFromCamera();
  EXPECT_NEAR(mocap_T_camera.translation().z(), 0.41932F, 1e-5F);  // above the floor
  // Looking 11.4° down: the optical axis' z component in the mocap world.
  const float pitch_deg = std::asin(-mocap_T_camera.linear().col(2).z()) * 180.0F / std::numbers::pi_v<float>;
  EXPECT_NEAR(pitch_deg, 11.4F, 0.2F);
  // A Table 4.1 pair: the thesis' space point (−400.796, 29.09, −1722) mm is the mocap's
  // (−398.84, 836.17, 119.70) mm, to within the calibration's residuals (a few cm at 1.7 m).
  const Eigen::Vector3f p_camera_m = Eigen::Vector3f(-400.796F, -29.09F, 1722.0F) * 1e-3F;
  const Eigen::Vector3f p_mocap_m = mocap_T_camera * p_camera_m;
  EXPECT_LT((p_mocap_m - Eigen::Vector3f(-0.39884F, 0.83617F, 0.11970F)).norm(), 0.03F);
}

TEST(TrackStudyTest, TrackHasTheThesisDimensions) {
  const TrackStudyParams params;
  const TrackCurve track(params);
  float u_min = 1e9F, u_max = -1e9F, w_min = 1e9F, w_max = -1e9F;
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector2f p = track.Position(track.length_m() * static_cast<float>(i) / 10000.0F);
    u_min = std::min(u_min, p.x());
    u_max = std::max(u_max, p.x());
    w_min = std::min(w_min, p.y());
    w_max = std::max(w_max, p.y());
  }
  EXPECT_NEAR(w_min, 0.60F, 0.001F);
  EXPECT_NEAR(w_max, 1.22F, 0.001F);
  EXPECT_NEAR(u_min, -0.343F, 0.001F);
  EXPECT_NEAR(u_max, 0.385F, 0.001F);  // the bump's side
  EXPECT_NEAR(u_max - u_min, 0.728F, 0.002F);
  // Closed, and the runs start at the point nearest the camera.
  EXPECT_LT((track.Position(0.0F) - track.Position(track.length_m())).norm(), 1e-4F);
  EXPECT_NEAR(track.Position(track.start_s_m()).y(), w_min, 1e-4F);
  // An oval of these half-axes is about 2.1 m around (Ramanujan), the bump adds a little.
  const float a = 0.343F, b = 0.31F;
  const float ellipse = std::numbers::pi_v<float> * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
  EXPECT_GT(track.length_m(), ellipse);
  EXPECT_LT(track.length_m(), ellipse + 0.05F);
}

TEST(TrackStudyTest, TrainMovesAtConstantSpeedAndPeaksAtTheWantedAngularSpeed) {
  TrackStudyParams params;
  params.n_orientations = 1;
  params.n_directions = 1;
  params.laps = 1.0F;
  const TrackStudyScenario scenario({{1, "mug", MakeMug()}}, params);
  const float dt = 1.0F / params.rate_hz;
  const Eigen::Vector3f camera_m = scenario.mocap_T_camera().translation();
  float peak_rad_s = 0.0F;
  const int n = scenario.scenes()[0].n_frames;
  EXPECT_NEAR(static_cast<float>(n) * dt * scenario.speed_m_s(), scenario.track().length_m(), 2 * dt * scenario.speed_m_s());
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3f a = scenario.MocapFromModel(0, i).translation();
    const Eigen::Vector3f b = scenario.MocapFromModel(0, i + 1).translation();
    ASSERT_NEAR((b - a).norm() / dt, scenario.speed_m_s(), 0.02F * scenario.speed_m_s()) << "frame " << i;
    // The mug's middle as seen from the camera.
    const Eigen::Vector3f lift(0.0F, 0.0F, 0.0475F);
    const Eigen::Vector3f ra = (a + lift - camera_m).normalized();
    const Eigen::Vector3f rb = (b + lift - camera_m).normalized();
    peak_rad_s = std::max(peak_rad_s, std::acos(std::clamp(ra.dot(rb), -1.0F, 1.0F)) / dt);
  }
  EXPECT_NEAR(peak_rad_s, params.max_angular_speed_rad_s, 0.03F * params.max_angular_speed_rad_s);
  // The thesis' train: a lap in tens of seconds.
  EXPECT_GT(scenario.speed_m_s(), 0.05F);
  EXPECT_LT(scenario.speed_m_s(), 0.2F);
}

TEST(TrackStudyTest, SixOrientationsTimesTwoDirectionsPerObject) {
  TrackStudyParams params;
  params.laps = 0.05F;
  const TrackStudyScenario scenario(MugAndDuck(), params);
  ASSERT_EQ(scenario.scenes().size(), 24U);
  for (std::size_t scene = 0; scene < 24; ++scene) {
    const TrackRun& run = scenario.run(scene);
    EXPECT_EQ(run.obj_id, scene < 12 ? 1 : 2);
    EXPECT_EQ(run.orientation_index, static_cast<int>(scene % 12) / 2);
    EXPECT_EQ(run.direction, scene % 2 == 0 ? +1 : -1);
    EXPECT_EQ(scenario.scenes()[scene].scene_id, static_cast<int>(scene) + 1);
    // Same start point; the start turn is 60° clockwise (seen from above) per orientation.
    const Pose start = scenario.MocapFromModel(scene, 0);
    const Pose reference = scenario.MocapFromModel(scene - scene % 12 + scene % 2, 0);
    EXPECT_LT((start.translation() - reference.translation()).norm(), 1e-6F);
    const Eigen::Matrix3f turn = reference.linear().transpose() * start.linear();
    const float yaw_deg = std::atan2(turn(1, 0), turn(0, 0)) * 180.0F / std::numbers::pi_v<float>;
    const float expected = -60.0F * static_cast<float>(run.orientation_index);
    EXPECT_NEAR(std::remainder(yaw_deg - expected, 360.0F), 0.0F, 1e-3F) << "scene " << scene;
  }
  // Opposite directions leave the start point on opposite sides.
  const Eigen::Vector3f ccw = scenario.MocapFromModel(0, 10).translation() - scenario.MocapFromModel(0, 0).translation();
  const Eigen::Vector3f cw = scenario.MocapFromModel(1, 10).translation() - scenario.MocapFromModel(1, 0).translation();
  EXPECT_LT(ccw.normalized().dot(cw.normalized()), -0.99F);
}

TEST(TrackStudyTest, ObjectStandsOnItsWagonInViewOfTheCamera) {
  TrackStudyParams params;
  params.n_orientations = 2;
  params.laps = 1.0F;
  const TrackStudyScenario scenario(MugAndDuck(), params);
  const CameraIntrinsics camera = CameraIntrinsics::KinectV1();
  ScenarioFrame frame;
  for (std::size_t scene = 0; scene < scenario.scenes().size(); ++scene) {
    const Mesh& mesh = scenario.models()[static_cast<std::size_t>(scenario.run(scene).obj_id - 1)].mesh_m;
    for (int i = 0; i < scenario.scenes()[scene].n_frames; i += 37) {
      scenario.Frame(scene, i, frame);
      ASSERT_EQ(frame.truth.size(), 1U);
      ASSERT_EQ(frame.objects.size(), 2U);  // the object and its wagon
      const Pose mocap_T_model = scenario.MocapFromModel(scene, i);
      const Pose camera_T_model = frame.truth[0].camera_T_model;
      EXPECT_TRUE((scenario.mocap_T_camera() * camera_T_model).matrix().isApprox(mocap_T_model.matrix(), 1e-5F));
      float lowest_m = 1e9F;
      for (const Eigen::Vector3f& v : mesh.vertices) {
        lowest_m = std::min(lowest_m, (mocap_T_model * v).z());
        const Eigen::Vector3f p_camera = camera_T_model * v;
        const Eigen::Vector2f uv = camera.Project(p_camera);
        ASSERT_TRUE(camera.Contains(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))))
            << "scene " << scene << " frame " << i;
        // On the floor plane's upper side, as the renderer sees it.
        ASSERT_GT(frame.planes[0].n_camera.dot(p_camera) - frame.planes[0].d_m, params.wagon_height_m - 1e-4F);
      }
      EXPECT_NEAR(lowest_m, params.wagon_height_m, 1e-4F);
      const float distance = FloorDistance(scenario.mocap_T_camera(), mocap_T_model.translation());
      EXPECT_GT(distance, 0.59F);
      EXPECT_LT(distance, 1.23F);
    }
  }
}

TEST(TrackStudyTest, MotionCaptureRecordsTheTruePosesWithItsJitter) {
  TrackStudyParams params;
  params.n_orientations = 1;
  params.n_directions = 1;
  params.laps = 0.5F;
  const TrackStudyScenario scenario({{1, "mug", MakeMug()}}, params);
  const std::vector<TumPose> recording = scenario.MocapRecording(0);
  ASSERT_EQ(recording.size(), static_cast<std::size_t>(scenario.scenes()[0].n_frames));
  double sum_sq_mm = 0.0;
  double sum_sq_deg = 0.0;
  for (std::size_t i = 0; i < recording.size(); ++i) {
    EXPECT_DOUBLE_EQ(recording[i].timestamp_s, static_cast<double>(i) / 30.0);
    const Pose truth = scenario.MocapFromModel(0, static_cast<int>(i));
    const Pose reported = recording[i].ToPose();
    sum_sq_mm += 1e6 * static_cast<double>((reported.translation() - truth.translation()).squaredNorm());
    const float angle_deg = RotationAngleBetweenRad(reported, truth) * 180.0F / std::numbers::pi_v<float>;
    sum_sq_deg += static_cast<double>(angle_deg * angle_deg);
  }
  const double n = static_cast<double>(recording.size());
  EXPECT_NEAR(std::sqrt(sum_sq_mm / (3 * n)), params.mocap_sigma_mm, 0.15 * params.mocap_sigma_mm);
  EXPECT_NEAR(std::sqrt(sum_sq_deg / (3 * n)), params.mocap_sigma_deg, 0.15 * params.mocap_sigma_deg);
  // Seeded.
  EXPECT_EQ(scenario.MocapRecording(0)[5].t_m, recording[5].t_m);
  params.seed = 2;
  const TrackStudyScenario other({{1, "mug", MakeMug()}}, params);
  EXPECT_NE(other.MocapRecording(0)[5].t_m, recording[5].t_m);
}

TEST(TrackStudyTest, CalibrationPairsSpanTheTrackAndAgreeWithinTheirNoise) {
  const TrackStudyParams params;
  const TrackStudyScenario scenario({{1, "mug", MakeMug()}}, params);
  const std::vector<PointPair> pairs = scenario.CalibrationPairs();
  ASSERT_EQ(pairs.size(), 40U);
  const Pose mocap_T_camera = scenario.mocap_T_camera();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e9), high = Eigen::Vector3d::Constant(-1e9);
  double sum_sq = 0.0;
  for (const PointPair& pair : pairs) {
    // a is in the thesis' space (mm): X right, Y up, Z back.
    const Eigen::Vector3f a_camera_m = Eigen::Vector3f(static_cast<float>(pair.a.x()), -static_cast<float>(pair.a.y()),
                                                       -static_cast<float>(pair.a.z())) * 1e-3F;
    EXPECT_LT(pair.a.z(), -500.0);  // in front of the camera
    const Eigen::Vector3d predicted_mm = 1000.0 * (mocap_T_camera * a_camera_m).cast<double>();
    sum_sq += (predicted_mm - pair.b).squaredNorm();
    low = low.cwiseMin(pair.b);
    high = high.cwiseMax(pair.b);
  }
  const double expected = std::sqrt(3.0 * (params.calibration_camera_sigma_mm * params.calibration_camera_sigma_mm +
                                           params.calibration_mocap_sigma_mm * params.calibration_mocap_sigma_mm));
  EXPECT_NEAR(std::sqrt(sum_sq / 40.0), expected, 0.25 * expected);
  const Eigen::Vector3d span = high - low;
  EXPECT_GT(span.x(), 600.0);  // across the track
  EXPECT_GT(span.y(), 500.0);  // along it
  EXPECT_GT(span.z(), 100.0);  // two heights
}

TEST(TrackStudyTest, WritesABopDatasetWithTheMotionCaptureFiles) {
  TrackStudyParams params;
  params.n_orientations = 1;
  params.laps = 0.01F;
  const TrackStudyScenario scenario({{1, "mug", MakeMug()}}, params);
  const std::filesystem::path dataset = testing::ScratchDir("track-study-write") / "data";
  ScenarioWriteOptions options;
  options.sensor = KinectSensorParams::Ideal();
  const ScenarioWriteResult result = WriteScenario(scenario, dataset, options);
  EXPECT_EQ(result.n_scenes, 2U);
  EXPECT_EQ(result.n_frames, 2U * static_cast<std::size_t>(scenario.scenes()[0].n_frames));
  EXPECT_TRUE(std::filesystem::exists(dataset / "models" / "obj_000001.ply"));
  EXPECT_TRUE(std::filesystem::exists(dataset / "track_study.json"));
  EXPECT_EQ(ReadPointPairs(dataset / "calibration_pairs.tsv").size(), 40U);
  for (const char* scene : {"000001", "000002"}) {
    const std::unique_ptr<SequenceReader> reader = OpenSequence(dataset / "test" / scene);
    ASSERT_EQ(reader->size(), static_cast<std::size_t>(scenario.scenes()[0].n_frames));
    const std::vector<TumPose> mocap = ReadTumTrajectory(dataset / "test" / scene / "mocap_groundtruth.txt");
    ASSERT_EQ(mocap.size(), reader->size());
    // The BOP truth (camera frame) and the mocap recording (its world) are the same poses.
    const Pose camera_T_model = reader->ObjectGroundTruth(1).at(0).camera_T_model;
    const Pose mocap_T_model = mocap[1].ToPose();
    EXPECT_LT(((scenario.mocap_T_camera() * camera_T_model).translation() - mocap_T_model.translation()).norm(), 0.003F);
  }
}

}  // namespace
}  // namespace touchtrack
