// The tracker's state machine and the pipeline on simulated sequences with the full
// Kinect v1 sensor model: it finds the object, follows it along the thesis' track within
// millimetres, finds it again after it left the view, and follows two objects at once.
#include "touchtrack/track/tracker.h"

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchtrack/core/error.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"
#include "touchtrack/sim/stress_scenarios.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/sim/track_study.h"

#include "scenario_frames.h"

namespace touchtrack {
namespace {

const PreparedModel& MugModel() {
  static const PreparedModel model = Prepare(MakeMug());
  return model;
}

float CentreErrorM(const PreparedModel& model, const Pose& estimate, const Pose& truth) {
  return (estimate * model.center_model - truth * model.center_model).norm();
}

// The mug followed along a quarter lap of the thesis' track (about 160 frames), its
// sensor noise drawn with `sensor_seed`.
void FollowTheMugAlongTheThesisTrack(std::uint64_t sensor_seed) {
  SCOPED_TRACE("sensor seed " + std::to_string(sensor_seed));
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = 0.25F;
  const TrackStudyScenario scenario({ScenarioModel{1, "mug", MakeMug()}}, study);
  testing::ScenarioFrames frames(scenario, sensor_seed);
  Pipeline pipeline({{&MugModel(), "mug"}}, PipelineParams{});
  int n_valid = 0;
  int n_tracking = 0;
  int n_invalid_run = 0;
  int longest_invalid_run = 0;
  double sum_error_m = 0.0;
  float max_error_m = 0.0F;
  float max_axis_deg = 0.0F;
  for (int i = 0; i < frames.size(); ++i) {
    const FrameResult result = pipeline.Process(frames.Frame(i));
    ASSERT_EQ(result.objects.size(), 1U);
    const TrackResult& track = result.objects.front().track;
    n_tracking += track.state == TrackState::kTracking ? 1 : 0;
    n_invalid_run = track.valid ? 0 : n_invalid_run + 1;
    longest_invalid_run = std::max(longest_invalid_run, n_invalid_run);
    if (!track.valid) continue;
    ++n_valid;
    // The mug's model origin is on its axis, at the bottom: its position and the axis are
    // what depth determines (the turn about the axis only while the handle is in view).
    const Pose& truth = frames.world().truth.front().camera_T_model;
    const float error_m = (track.camera_T_model.translation() - truth.translation()).norm();
    sum_error_m += error_m;
    max_error_m = std::max(max_error_m, error_m);
    max_axis_deg = std::max(max_axis_deg, std::acos(std::min(1.0F, track.camera_T_model.linear().col(2).dot(
                                                                     truth.linear().col(2)))) * 180.0F / 3.14159265F);
  }
  // Found in the first frames and never lost for long (a lost frame is tracked again in the
  // next, from the last pose; the seeds lose 0 to 4 of the 128 frames, one at a time); within a
  // few millimetres.
  EXPECT_GE(n_valid, frames.size() - 5);
  EXPECT_LE(longest_invalid_run, 2);
  EXPECT_GE(n_tracking, frames.size() - 5);
  EXPECT_LT(sum_error_m / n_valid, 0.004);
  EXPECT_LT(max_error_m, 0.015F);
  EXPECT_LT(max_axis_deg, 5.0F);
}

// A depth camera spreads the foreground's depth a pixel or two outward at its edges (the
// simulated Kinect's boundary bleeding). Over the mug's rim, seen nearly edge-on from the
// track study's low camera, the spread depth pulled the tracked mug up along its axis by
// 1-2 mm; the pixels near a jump to farther depth (track.icp.edge_reach_px) pair with nothing.
TEST(TrackerTest, DepthSpreadOverTheRimDoesNotLiftTheMug) {
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = 0.25F;
  const TrackStudyScenario scenario({ScenarioModel{1, "mug", MakeMug()}}, study);
  testing::ScenarioFrames frames(scenario, 7);
  const auto mean_lift_mm = [&](int edge_reach_px) {
    PipelineParams params;
    params.icp.edge_reach_px = edge_reach_px;
    Pipeline pipeline({{&MugModel(), "mug"}}, params);
    double sum_mm = 0.0;
    int n = 0;
    for (int i = 0; i < frames.size(); ++i) {
      const TrackResult track = pipeline.Process(frames.Frame(i)).objects.front().track;
      if (!track.valid) continue;
      const Pose& truth = frames.world().truth.front().camera_T_model;
      sum_mm += 1000.0 * truth.linear().col(2).dot(track.camera_T_model.translation() - truth.translation());
      ++n;
    }
    return n > 0 ? sum_mm / n : 0.0;
  };
  const double lift_unfiltered_mm = mean_lift_mm(0);
  const double lift_mm = mean_lift_mm(IcpParams{}.edge_reach_px);
  EXPECT_GT(lift_unfiltered_mm, 0.8);  // 1.1 mm on this run
  EXPECT_LT(std::abs(lift_mm), 0.4);   // 0.1 mm
}

// Three noise draws: with the hidden handle, an uncapped Gauss-Newton step once turned the
// mug by 120-150 degrees about its axis in one frame (seeds 2 and 5), carrying it 41-75 mm.
TEST(TrackerTest, FollowsTheMugAlongTheThesisTrackWithinMillimetres) {
  for (const std::uint64_t sensor_seed : {7U, 2U, 5U}) FollowTheMugAlongTheThesisTrack(sensor_seed);
}

// The thesis' tracker on the same run: it follows the mug too, with the centimetre errors
// the thesis reports (Table 4.2: 4-29 mm), several times those of ours.
TEST(TrackerTest, TheThesisTrackerFollowsWithCentimetreErrorsOursWithMillimetres) {
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = 0.1F;
  const TrackStudyScenario scenario({ScenarioModel{1, "mug", MakeMug()}}, study);
  double mean_error_m[2] = {0.0, 0.0};
  for (const TrackerKind kind : {TrackerKind::kDefault, TrackerKind::kThesis}) {
    testing::ScenarioFrames frames(scenario, 5);
    PipelineParams params;
    params.tracker_kind = kind;
    Pipeline pipeline({{&MugModel(), "mug"}}, params);
    double sum_m = 0.0;
    int n_valid = 0;
    for (int i = 0; i < frames.size(); ++i) {
      const TrackResult track = pipeline.Process(frames.Frame(i)).objects.front().track;
      if (!track.valid) continue;
      ++n_valid;
      sum_m += (track.camera_T_model.translation() - frames.world().truth.front().camera_T_model.translation()).norm();
    }
    ASSERT_GE(n_valid, frames.size() - 3) << TrackerKindName(kind);
    mean_error_m[kind == TrackerKind::kThesis ? 1 : 0] = sum_m / n_valid;
  }
  EXPECT_LT(mean_error_m[0], 0.004);
  EXPECT_LT(mean_error_m[1], 0.04);  // it follows the mug
  EXPECT_GT(mean_error_m[1], 2.0 * mean_error_m[0]);
  EXPECT_EQ(ParseTrackerKind("thesis", "--tracker"), TrackerKind::kThesis);
  EXPECT_THROW((void)ParseTrackerKind("kalman", "--tracker"), Error);
}

TEST(TrackerTest, FindsTheObjectAgainWithinASecondOfItsReturn) {
  StressParams stress;
  stress.n_frames = 240;
  const std::unique_ptr<Scenario> scenario = MakeStressScenario(StressKind::kLeaveView, ScenarioModel{1, "mug", MakeMug()}, stress);
  testing::ScenarioFrames frames(*scenario, 3);
  ObjectTracker tracker(MugModel(), TrackerParams{}, IcpParams{}, DetectParams{});
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  bool was_out = false;
  int frames_back = -1;       // since the object is (mostly) back in view
  int recovered_after = -1;   // frames from its return to a valid pose near the truth
  bool lost_while_out = false;
  for (int i = 0; i < frames.size(); ++i) {
    const RgbdFrame& frame = frames.Frame(i);
    const TrackResult track = tracker.Update(frame, std::nullopt);
    const Pose& truth = frames.world().truth.front().camera_T_model;
    const Eigen::Vector3f centre = truth * MugModel().center_model;
    const float u = intrinsics.fx_px * centre.x() / centre.z() + intrinsics.cx_px;
    const bool in_view = u > 40.0F && u < static_cast<float>(intrinsics.width_px) - 40.0F;
    if (!in_view && i > 0) {
      was_out = true;
      lost_while_out = lost_while_out || track.state != TrackState::kTracking;
      frames_back = -1;
      continue;
    }
    if (!was_out) continue;
    ++frames_back;
    if (recovered_after < 0 && track.valid && CentreErrorM(MugModel(), track.camera_T_model, truth) < 0.01F) {
      recovered_after = frames_back;
    }
  }
  ASSERT_TRUE(was_out) << "the scenario should take the mug out of the view";
  EXPECT_TRUE(lost_while_out);
  ASSERT_GE(recovered_after, 0) << "never found again";
  EXPECT_LE(recovered_after, 30);  // 1 s at 30 Hz
}

TEST(TrackerTest, TheTurnIsAmbiguousOnlyWhileTheHandleIsHidden) {
  // The mug still on the table, its handle (+x) to the side, then turned away behind it.
  for (const float yaw_deg : {0.0F, 90.0F}) {
    StaticSceneParams params;
    params.yaw_deg = yaw_deg;
    params.n_frames = 3;
    const Mesh mug = MakeMug();
    const StaticScene scene = MakeStaticScene(mug, params);
    const Eigen::Vector3f camera_model = scene.camera_T_model.inverse().translation();
    const float handle_from_camera_deg = std::acos(camera_model.head<2>().normalized().x()) * 180.0F / 3.14159265F;
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
    Pipeline pipeline({{&MugModel(), "mug"}}, PipelineParams{});
    pipeline.StartTracking(1, scene.camera_T_model, 0.0);
    for (int i = 0; i < params.n_frames; ++i) {
      const TrackResult track =
          pipeline.Process(simulator.Simulate({SceneObject{&mug, scene.camera_T_model, Rgb8{}, 1}}, {scene.table}, i, i / 30.0))
              .objects.front()
              .track;
      ASSERT_TRUE(track.valid);
      // (Hidden, only the first frame is checked: from there on ICP may spin the mug about
      // its axis, which depth does not see, and the handle with it.)
      if (i > 0 && handle_from_camera_deg > 150.0F) continue;
      EXPECT_EQ(track.ambiguous, handle_from_camera_deg > 150.0F)
          << "yaw " << yaw_deg << "°: the handle " << handle_from_camera_deg << "° from the camera's direction";
    }
  }
}

// The mug still on the static scene's table, seen with the full sensor model; Frame draws
// it at any pose.
struct MugOnTheTable {
  Mesh mug = MakeMug();
  StaticScene scene = MakeStaticScene(mug, StaticSceneParams{});
  FrameSimulator simulator{CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{}};

  RgbdFrame Frame(const Pose& camera_T_model, int index, double timestamp_s) {
    return simulator.Simulate({SceneObject{&mug, camera_T_model, Rgb8{}, 1}}, {scene.table}, index, timestamp_s);
  }
};

// A pose farther from the last than the object can have moved (max_speed_m_per_s × the
// time since, + slide_margin_m) is no track: the mug moved 15 mm is followed when 1/30 s
// has passed, and lost when 1 ms has.
TEST(TrackerTest, APoseFartherThanTheObjectCanHaveMovedIsLost) {
  MugOnTheTable table;
  const StaticScene& scene = table.scene;
  Pose moved = scene.camera_T_model;
  moved.translation() += scene.camera_T_model.linear() * Eigen::Vector3f(0.015F, 0.0F, 0.0F);
  TrackerParams params;
  params.slide_margin_m = 0.005F;
  params.detect_interval_frames = 1000;  // no detection finds it again
  for (const double dt_s : {1.0 / 30.0, 0.001}) {
    SCOPED_TRACE("dt " + std::to_string(dt_s) + " s");
    ObjectTracker tracker(MugModel(), params, IcpParams{}, DetectParams{});
    tracker.Start(scene.camera_T_model, 0.0);
    const TrackResult before = tracker.Update(table.Frame(scene.camera_T_model, 0, 0.0), std::nullopt);
    ASSERT_TRUE(before.valid);
    const TrackResult after = tracker.Update(table.Frame(moved, 1, dt_s), std::nullopt);
    const bool allowed = 0.015 <= params.max_speed_m_per_s * dt_s + params.slide_margin_m;
    EXPECT_EQ(after.valid, allowed);
    EXPECT_EQ(tracker.state(), allowed ? TrackState::kTracking : TrackState::kLost);
    if (allowed) {
      EXPECT_LT(CentreErrorM(MugModel(), after.camera_T_model, moved), 0.003F);
    }
  }
}

// Nor is a pose farther from the predicted one than the object can have accelerated: the
// mug slid steadily 4 mm a frame along the table, then jumped 15 mm aside in one frame
// (as ICP jumps into the support), is lost when max_acceleration_m_per_s2 allows 13 mm off
// the prediction and followed when it allows 57 mm.
TEST(TrackerTest, APoseFartherFromThePredictionThanTheObjectCanAccelerateIsLost) {
  MugOnTheTable table;
  const StaticScene& scene = table.scene;
  const auto at = [&](float along_m, float aside_m) {
    Pose pose = scene.camera_T_model;
    pose.translation() += scene.camera_T_model.linear() * Eigen::Vector3f(along_m, aside_m, 0.0F);
    return pose;
  };
  constexpr int kSteadyFrames = 8;
  constexpr double kDtS = 1.0 / 30.0;
  for (const float max_acceleration_m_per_s2 : {20.0F, 100.0F}) {
    SCOPED_TRACE("max acceleration " + std::to_string(max_acceleration_m_per_s2));
    TrackerParams params;
    params.max_acceleration_m_per_s2 = max_acceleration_m_per_s2;
    params.prediction_margin_m = 0.002F;
    params.detect_interval_frames = 1000;  // no detection finds it again
    ObjectTracker tracker(MugModel(), params, IcpParams{}, DetectParams{});
    tracker.Start(at(0.0F, 0.0F), 0.0);
    for (int i = 1; i <= kSteadyFrames; ++i) {
      const Pose truth = at(0.004F * static_cast<float>(i), 0.0F);
      const TrackResult steady = tracker.Update(table.Frame(truth, i, i * kDtS), std::nullopt);
      ASSERT_TRUE(steady.valid) << "frame " << i;
      ASSERT_LT(CentreErrorM(MugModel(), steady.camera_T_model, truth), 0.003F) << "frame " << i;
    }
    const int jump_frame = kSteadyFrames + 1;
    const Pose jumped = at(0.004F * static_cast<float>(jump_frame), 0.015F);
    const TrackResult after = tracker.Update(table.Frame(jumped, jump_frame, jump_frame * kDtS), std::nullopt);
    const bool allowed = 0.015 <= 0.5 * max_acceleration_m_per_s2 * kDtS * kDtS + params.prediction_margin_m;
    EXPECT_EQ(after.valid, allowed);
    EXPECT_EQ(tracker.state(), allowed ? TrackState::kTracking : TrackState::kLost);
    if (allowed) {
      EXPECT_LT(CentreErrorM(MugModel(), after.camera_T_model, jumped), 0.003F);
    }
  }
}

// Lost for a frame (no depth of it), the mug is tracked again from its last pose in the
// next frame, without the detector (retrack_lost); without the retry it stays lost until a
// detection.
TEST(TrackerTest, ALostObjectIsTrackedAgainFromItsLastPose) {
  MugOnTheTable table;
  const StaticScene& scene = table.scene;
  for (const bool retrack : {true, false}) {
    SCOPED_TRACE(retrack ? "retrack" : "no retrack");
    TrackerParams params;
    params.retrack_lost = retrack;
    params.detect_interval_frames = 1000;  // no detection finds it again
    ObjectTracker tracker(MugModel(), params, IcpParams{}, DetectParams{});
    tracker.Start(scene.camera_T_model, 0.0);
    RgbdFrame frame = table.Frame(scene.camera_T_model, 0, 0.0);
    ASSERT_TRUE(tracker.Update(frame, std::nullopt).valid);
    RgbdFrame blank = frame;
    std::fill(blank.depth.pixels.begin(), blank.depth.pixels.end(), std::uint16_t{0});
    blank.timestamp_s = 1.0 / 30.0;
    EXPECT_FALSE(tracker.Update(blank, std::nullopt).valid);
    EXPECT_EQ(tracker.state(), TrackState::kLost);
    for (int i = 2; i <= 3; ++i) {
      frame.timestamp_s = i / 30.0;
      const TrackResult again = tracker.Update(frame, std::nullopt);
      const bool expect_valid = retrack;
      EXPECT_EQ(again.valid, expect_valid) << "frame " << i;
      if (expect_valid) {
        EXPECT_FALSE(again.detected);  // a tracking step, not the detector's pose
        EXPECT_EQ(tracker.state(), TrackState::kTracking);
        EXPECT_LT(CentreErrorM(MugModel(), again.camera_T_model, scene.camera_T_model), 0.003F);
      }
    }
  }
}

TEST(PipelineTest, TracksTwoObjectsInOneSceneEachWithItsOwnId) {
  const Mesh mug = MakeMug();
  const Mesh duck = MakeDuck();
  const PreparedModel duck_model = Prepare(duck);
  const StaticScene scene = MakeStaticScene(mug, StaticSceneParams{});
  // The duck 15 cm beside the mug, on the same table.
  const Pose world_T_camera = scene.world_T_camera;
  const Pose world_T_mug = world_T_camera * scene.camera_T_model;
  Pose world_T_duck = world_T_mug;
  world_T_duck.translation() += world_T_mug.linear() * Eigen::Vector3f(0.0F, 0.15F, 0.0F);
  world_T_duck.translation().z() += BoundingBox(mug.vertices).min.z() - BoundingBox(duck.vertices).min.z();
  const Pose camera_T_duck = world_T_camera.inverse() * world_T_duck;
  const std::vector<SceneObject> objects = {{&mug, scene.camera_T_model, Rgb8{30, 40, 120}, 1},
                                            {&duck, camera_T_duck, Rgb8{220, 200, 40}, 2}};
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  Pipeline pipeline({{&MugModel(), "mug"}, {&duck_model, "duck"}}, PipelineParams{});
  RgbdFrame frame;
  for (int i = 0; i < 10; ++i) {
    simulator.SimulateInto(objects, {scene.table}, i, i / 30.0, frame);
    const FrameResult result = pipeline.Process(frame);
    ASSERT_EQ(result.objects.size(), 2U);
    EXPECT_EQ(result.objects[0].id, 1);
    EXPECT_EQ(result.objects[0].name, "mug");
    EXPECT_EQ(result.objects[1].id, 2);
    EXPECT_EQ(result.objects[1].name, "duck");
    if (i < 2) continue;  // found in the first frames
    ASSERT_TRUE(result.objects[0].track.valid) << "frame " << i;
    ASSERT_TRUE(result.objects[1].track.valid) << "frame " << i;
    EXPECT_EQ(result.objects[0].track.state, TrackState::kTracking);
    EXPECT_LT(CentreErrorM(MugModel(), result.objects[0].track.camera_T_model, scene.camera_T_model), 0.005F);
    EXPECT_LT(CentreErrorM(duck_model, result.objects[1].track.camera_T_model, camera_T_duck), 0.005F);
  }
}

TEST(PipelineTest, StartsFromAGivenPoseAndRejectsBadObjects) {
  const StaticScene scene = MakeStaticScene(MakeMug(), StaticSceneParams{});
  const Mesh mug = MakeMug();
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  RgbdFrame frame;
  simulator.SimulateInto({{&mug, scene.camera_T_model, Rgb8{30, 40, 120}, 1}}, {scene.table}, 0, 0.0, frame);
  Pipeline pipeline({{&MugModel(), "mug"}}, PipelineParams{});
  Pose start = scene.camera_T_model;
  start.translation() += Eigen::Vector3f(0.006F, -0.004F, 0.005F);
  pipeline.StartTracking(1, start, 0.0);
  const FrameResult result = pipeline.Process(frame);
  const TrackResult& track = result.objects.front().track;
  EXPECT_TRUE(track.valid);
  EXPECT_FALSE(track.detected);
  EXPECT_EQ(track.state, TrackState::kTracking);
  EXPECT_LT(CentreErrorM(MugModel(), track.camera_T_model, scene.camera_T_model), 0.003F);
  EXPECT_FALSE(result.has_ground_plane);  // tracking needs no plane fit
  EXPECT_THROW(pipeline.StartTracking(2, start, 0.0), Error);
  EXPECT_THROW(Pipeline({}, PipelineParams{}), Error);
  EXPECT_EQ(TrackStateName(TrackState::kLost), "lost");
}

// Whether `plane` is the simulated table: normals within 5°, offsets within 1 cm.
bool IsTheTable(const Plane& plane, const GroundPlane& table) {
  return plane.n_camera.dot(table.n_camera) > std::cos(5.0F * 3.14159265F / 180.0F) && std::abs(plane.d_m - table.d_m) < 0.01F;
}

// The plane the pipeline reports (and touch and gestures use) is the table or none: in the
// touch study's view along the table (the camera 10 cm above it) the sensor measures little
// of the table and RANSAC fits a plane through the mug and the hand; the mug, at its true
// pose here, sinks into that plane, so it is dropped. Where the table is in plain view, the
// fitted table is kept while the mug is tracked, between fits.
TEST(PipelineTest, AFittedPlaneThatATrackedObjectSinksIntoIsDropped) {
  TouchStudyParams study;
  study.n_participants = 1;
  study.touches_per_zone = 1;
  study.condition_2_zones = false;
  study.condition_4_zones = false;
  study.condition_6_zones = false;
  const TouchStudyScenario touch_study(study, MugParams{}, HandParams{});
  const PreparedModel touch_mug = Prepare(touch_study.models().front().mesh_m);
  testing::ScenarioFrames along_the_table(touch_study, 1);
  PipelineParams truth;
  truth.tracker_kind = TrackerKind::kTruth;
  Pipeline oracle({{&touch_mug, "mug"}}, truth);
  for (int i = 0; i < 3; ++i) {
    const RgbdFrame& frame = along_the_table.Frame(i);
    oracle.StartTracking(1, along_the_table.world().truth.front().camera_T_model, frame.timestamp_s);
    const FrameResult result = oracle.Process(frame);
    ASSERT_TRUE(result.objects.front().track.valid);
    if (result.has_ground_plane) {
      EXPECT_TRUE(IsTheTable(result.ground_camera, along_the_table.world().planes.front())) << "frame " << i;
    }
  }

  const StaticScene scene = MakeStaticScene(MakeMug(), StaticSceneParams{});
  const Mesh mug = MakeMug();
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  RgbdFrame frame;
  Pipeline pipeline({{&MugModel(), "mug"}}, PipelineParams{});
  for (int i = 0; i < 4; ++i) {
    simulator.SimulateInto({{&mug, scene.camera_T_model, Rgb8{30, 40, 120}, 1}}, {scene.table}, i, i / 30.0, frame);
    const FrameResult result = pipeline.Process(frame);
    if (!result.objects.front().track.valid) continue;
    EXPECT_TRUE(result.has_ground_plane) << "frame " << i;
    EXPECT_TRUE(IsTheTable(result.ground_camera, scene.table)) << "frame " << i;
  }
  EXPECT_EQ(pipeline.Process(frame).objects.front().track.state, TrackState::kTracking);
}

}  // namespace
}  // namespace touchtrack
