// The touch detectors on the simulated touch study (full sensor model, the mug's true pose):
// zone accuracy per zone count, hover frames, touch-down latency and contact error of the
// default detector; a two-colour mug; the thesis' baseline finding touches; bad input.
#include "touchtrack/touch/touch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "touch_study_runner.h"
#include "touchtrack/core/error.h"
#include "touchtrack/sim/hand_model.h"
#include "touchtrack/sim/primitives.h"
#include "touchtrack/sim/simulated_sequence.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/touch/default_touch_detector.h"

namespace touchtrack {
namespace {

std::string ErrorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "<no touchtrack::Error thrown>";
}

// Short trials (each touch held 0.3 s, every touch hovering first) keep the simulation small.
TouchStudyParams ShortStudy() {
  TouchStudyParams study;
  study.n_participants = 1;
  study.touches_per_zone = 2;
  study.hold_s = 0.3F;
  study.pause_s = 0.2F;
  study.hover_s = 0.3F;
  study.hover_probability = 1.0F;
  study.seed = 3;
  return study;
}

// One participant, all four conditions, two touches per zone: 26 trials. One test, since
// every check reads the same simulated study (ctest runs each test in its own process, and
// the study takes 13 s in Release, 2.5 min under the sanitizers).
TEST(TouchDetectorTest, DefaultMeetsTheTouchTargetsOnAShortStudy) {
  const testing::TouchStudyStats stats = testing::RunTouchStudy(ShortStudy(), testing::TouchStudyRunOptions{});
  stats.Print("default, 1 participant x 4 conditions x 2 touches per zone");
  {
    SCOPED_TRACE("the instructed zone, for every zone count");
    for (const int n_zones : {1, 2, 4, 6}) {
      ASSERT_TRUE(stats.by_zone_count.count(n_zones)) << n_zones;
      EXPECT_GE(stats.Accuracy(n_zones), 0.95) << n_zones << " zones";
    }
    EXPECT_EQ(stats.TotalTrials(), 2 * (1 + 2 + 4 + 6));
    EXPECT_GE(stats.OverallAccuracy(), 0.95);
  }
  {
    SCOPED_TRACE("hover is rarely a touch, and a touch is one touch");
    ASSERT_GT(stats.n_hover_frames, 100);
    EXPECT_LE(stats.HoverShare(), 0.02);
    EXPECT_LE(stats.n_false_downs, 1);  // (measured: 1, a touch_down 7 frames after a touch whose tip was misplaced)
    EXPECT_LE(stats.n_extra_downs, 1);  // at most one flicker over 26 held touches
  }
  {
    SCOPED_TRACE("touch_down within two frames of contact");
    ASSERT_FALSE(stats.latency_frames.empty());
    EXPECT_GE(stats.ShareLatencyWithin(2), 0.95);  // measured 96.2 % (25 of 26; the sphere fit alone 23)
    EXPECT_LE(std::abs(testing::TouchStudyStats::Median(stats.latency_frames)), 2.0);
  }
  {
    SCOPED_TRACE("the contact point within 8 mm");
    ASSERT_GT(stats.contact_error_m.size(), 100U);
    EXPECT_LE(testing::TouchStudyStats::Median(stats.contact_error_m), 0.008);
  }
}

TEST(TouchDetectorTest, DefaultHandlesATwoColourMug) {
  TouchStudyParams study = ShortStudy();
  study.condition_1_zone = false;
  study.condition_2_zones = false;
  study.condition_6_zones = false;
  testing::TouchStudyRunOptions options;
  options.two_colour = true;  // upper half red, lower half the mug's blue
  const testing::TouchStudyStats stats = testing::RunTouchStudy(study, options);
  stats.Print("default, two-colour mug, 4 zones");
  EXPECT_GE(stats.Accuracy(4), 0.85);  // 7 of 8 trials at least
  EXPECT_LE(stats.HoverShare(), 0.02);
}

// The radius the free fits' median gives reads some fingers wrong by a millimetre or more
// (the Kinect's depth steps, about 3 mm at the mug's distance, flatten a finger's profile,
// and the median follows the geometry of the frames just seen), and a hover a few
// millimetres up then reads as a touch. Held touches calibrate it: the finger lies on the
// surface, so the radius to use is the one that makes their gap zero. One participant
// hovering 6 mm over the mug before each of 12 touches (4 zones) held 2 s (past
// calibration_frames), the same frames read with the calibration and without. Measured:
// with it, 0 of 180 hover frames touching and the hover read 5.9 mm up; without, 29 (16 %)
// and 5.4 mm.
TEST(TouchDetectorTest, HeldTouchesCalibrateTheFingersRadiusSoALowHoverIsNoTouch) {
  TouchStudyParams study = ShortStudy();
  study.seed = 1;
  study.condition_1_zone = false;
  study.condition_2_zones = false;
  study.condition_6_zones = false;
  study.touches_per_zone = 3;
  study.hold_s = 2.0F;
  study.hover_s = 0.5F;
  study.hover_height_min_m = 0.006F;
  study.hover_height_max_m = 0.006F;
  testing::TouchStudyRunOptions calibrated;
  testing::TouchStudyRunOptions uncalibrated;
  uncalibrated.params.calibration_frames = 0;
  ASSERT_GT(calibrated.params.calibration_frames, 0) << "the default calibrates";
  ASSERT_LT(calibrated.params.calibration_frames + 20, static_cast<int>(study.hold_s * study.rate_hz)) << "2 s calibrate";
  const std::vector<testing::TouchStudyStats> stats = testing::RunTouchStudy(study, {calibrated, uncalibrated});
  stats[0].Print("default, 4 zones, hovering 6 mm over the mug");
  stats[1].Print("the same, calibration_frames=0");
  ASSERT_GT(stats[0].n_hover_frames, 100);
  EXPECT_GT(stats[1].HoverShare(), 0.05) << "the case: without the calibration the hover reads as a touch";
  EXPECT_LE(stats[0].HoverShare(), 0.02);
  EXPECT_LT(std::abs(testing::TouchStudyStats::Median(stats[0].gap_hover_m) - study.hover_height_min_m), 0.0005)
      << "the hover's gap reads its height";
  EXPECT_LT(std::abs(testing::TouchStudyStats::Median(stats[0].gap_touch_m)), 0.0005) << "and a touch's none";
  EXPECT_GE(stats[0].Accuracy(4), 1.0);
}

TEST(TouchDetectorTest, ThesisModeFindsTouchesOnTheSolidMug) {
  TouchStudyParams study = ShortStudy();
  study.condition_2_zones = false;
  study.condition_4_zones = false;
  study.condition_6_zones = false;
  study.touches_per_zone = 3;
  testing::TouchStudyRunOptions options;
  options.kind = TouchKind::kThesis;
  const testing::TouchStudyStats stats = testing::RunTouchStudy(study, options);
  stats.Print("thesis, 1 zone");
  EXPECT_GT(stats.n_touch_frames_touching, 0);
  EXPECT_GE(stats.Accuracy(1), 1.0 / 3.0);
}

// A noise-free view of the given objects (the ideal sensor).
RgbdFrame IdealFrame(const std::vector<SceneObject>& objects) {
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams::Ideal());
  return simulator.Simulate(objects, {}, 0, 0.0);
}

// The mug upright 1 m in front of the camera, its model y away from it.
Pose MugFacingTheCamera() {
  Pose camera_T_model = Pose::Identity();
  camera_T_model.linear() << 1.0F, 0.0F, 0.0F, 0.0F, 0.0F, -1.0F, 0.0F, 1.0F, 0.0F;
  camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.05F, 1.0F);
  return camera_T_model;
}

// The mug's measured surface (camera frame) at the pixel where the model point on_model appears.
Eigen::Vector3f SurfaceAt(const RgbdFrame& mug_only, const Pose& camera_T_model, const Eigen::Vector3f& on_model) {
  const Eigen::Vector2f px = mug_only.intrinsics.Project(camera_T_model * on_model);
  const int u = static_cast<int>(std::lround(px.x()));
  const int v = static_cast<int>(std::lround(px.y()));
  return mug_only.intrinsics.Unproject(static_cast<float>(u), static_cast<float>(v), mug_only.DepthAtM(u, v));
}

// The hand, its index fingertip on target_camera, reaching in from the camera's upper left.
SceneObject HandTouching(const Mesh& hand, const Eigen::Vector3f& target_camera) {
  return SceneObject{&hand,
                     HandPoseForFingertip(target_camera, Eigen::Vector3f(-0.4F, 0.3F, 0.9F), 0.0F, HandParams{},
                                          Eigen::Vector3f::UnitX()),
                     Rgb8{225, 170, 140}, 2};
}

// A hand held between the camera and the mug, 10 cm in front of it over its left half, is
// a bigger occluder than the finger touching the mug's front on the right: the finger is
// the region that reaches the mug, not the one that hides most of it.
TEST(TouchDetectorTest, DefaultTakesTheFingerThatReachesTheObjectNotAHandInFrontOfIt) {
  const Mesh mug = MakeMug();
  const PreparedModel model = Prepare(mug);
  const Mesh hand = MakeHandMesh();
  const Mesh blocker = MakeBox(Eigen::Vector3f(0.08F, 0.02F, 0.10F), Rgb8{225, 170, 140});
  const Pose camera_T_model = MugFacingTheCamera();
  // The target: the mug's front surface 2 cm right of its axis, 5 cm above its bottom.
  const RgbdFrame mug_only = IdealFrame({SceneObject{&mug, camera_T_model, Rgb8{25, 40, 110}, 1}});
  const Eigen::Vector3f target_camera = SurfaceAt(mug_only, camera_T_model, Eigen::Vector3f(0.02F, -0.03F, 0.05F));
  ASSERT_GT(target_camera.z(), 0.9F);
  Pose camera_T_blocker = Pose::Identity();  // the box's z up, as the mug's
  camera_T_blocker.linear() = camera_T_model.linear();
  camera_T_blocker.translation() = Eigen::Vector3f(-0.045F, 0.05F, 0.86F);
  const SceneObject mug_object{&mug, camera_T_model, Rgb8{25, 40, 110}, 1};
  const SceneObject hand_object = HandTouching(hand, target_camera);
  const SceneObject blocker_object{&blocker, camera_T_blocker, Rgb8{225, 170, 140}, 3};

  TouchInput input;
  input.model = &model;
  input.mesh = &mug;
  input.camera_T_model = camera_T_model;
  const auto detector = MakeTouchDetector(TouchKind::kDefault, TouchParams{}, ThesisTouchParams{});
  const RgbdFrame blocked = IdealFrame({mug_object, blocker_object});
  input.frame = &blocked;
  for (int i = 0; i < 3; ++i) {
    const TouchResult result = detector->Update(input);
    EXPECT_FALSE(result.contact) << "the blocker alone, frame " << i << ": gap " << result.gap_m;
  }
  const RgbdFrame touched = IdealFrame({mug_object, hand_object, blocker_object});
  input.frame = &touched;
  TouchResult result;
  for (int i = 0; i < 3; ++i) result = detector->Update(input);
  ASSERT_TRUE(result.finger_found);
  EXPECT_LT(std::abs(result.gap_m), 0.003F);
  EXPECT_TRUE(result.touching);
  ASSERT_TRUE(result.contact_model_m.has_value());
  const Eigen::Vector3f target_model = camera_T_model.inverse(Eigen::Isometry) * target_camera;
  EXPECT_LT((*result.contact_model_m - target_model).norm(), 0.005F) << result.contact_model_m->transpose();
}

// With the pose 6 mm off sideways, a strip of the mug's own side lies outside the rendered
// silhouette, at the surface's depth: a region of the mug's colour, which is no finger. A
// finger touching the mug beside that strip still is.
TEST(TouchDetectorTest, DefaultTakesNoFingerFromTheObjectsOwnEdgeOutsideAnOffPose) {
  const Mesh mug = MakeMug();
  const PreparedModel model = Prepare(mug);
  const Mesh hand = MakeHandMesh();
  const Pose camera_T_model = MugFacingTheCamera();
  Pose tracked = camera_T_model;
  tracked.translation().x() += 0.006F;
  const SceneObject mug_object{&mug, camera_T_model, Rgb8{25, 40, 110}, 1};

  TouchInput input;
  input.model = &model;
  input.mesh = &mug;
  input.camera_T_model = tracked;
  const RgbdFrame mug_only = IdealFrame({mug_object});
  input.frame = &mug_only;
  const auto plain = [](TouchParams params) {
    params.min_down_frames = 1;
    return MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{});
  };
  const auto detector = plain(TouchParams{});
  const TouchResult alone = detector->Update(input);
  EXPECT_FALSE(alone.finger_found) << "gap " << alone.gap_m;
  EXPECT_FALSE(alone.touching);
  // (The rule off: the mug's edge is taken for a finger touching it.)
  TouchParams no_rule;
  no_rule.max_object_color_share = 1.0F;
  EXPECT_TRUE(plain(no_rule)->Update(input).touching);

  // A finger on the mug's front, 2 cm right of its axis, 5 cm above its bottom.
  const Eigen::Vector3f target_camera = SurfaceAt(mug_only, camera_T_model, Eigen::Vector3f(0.02F, -0.03F, 0.05F));
  const RgbdFrame touched = IdealFrame({mug_object, HandTouching(hand, target_camera)});
  input.frame = &touched;
  const TouchResult result = plain(TouchParams{})->Update(input);
  ASSERT_TRUE(result.finger_found);
  EXPECT_TRUE(result.touching) << "gap " << result.gap_m;
  EXPECT_LT((result.fingertip_camera_m - target_camera).norm(), 0.02F) << result.fingertip_camera_m.transpose();
}

// The mug facing the camera with the index fingertip on its front, 2 cm right of its axis and
// 5 cm above its bottom (the hand reaching in from the camera's upper left, the finger 31°
// from the view ray, pointing away from the camera). Holds pointers to itself: not copied.
struct FingerOnTheMug {
  Mesh mug = MakeMug();
  PreparedModel model = Prepare(mug);
  Mesh hand = MakeHandMesh();
  Pose camera_T_model = MugFacingTheCamera();
  SceneObject mug_object{&mug, camera_T_model, Rgb8{25, 40, 110}, 1};
  Eigen::Vector3f target_camera =
      SurfaceAt(IdealFrame({mug_object}), camera_T_model, Eigen::Vector3f(0.02F, -0.03F, 0.05F));

  FingerOnTheMug() = default;
  FingerOnTheMug(const FingerOnTheMug&) = delete;
  FingerOnTheMug& operator=(const FingerOnTheMug&) = delete;
  [[nodiscard]] std::vector<SceneObject> Objects() const { return {mug_object, HandTouching(hand, target_camera)}; }
  // The detector's input on `frame` at the true pose.
  [[nodiscard]] TouchInput Input(const RgbdFrame& frame) const {
    TouchInput input;
    input.frame = &frame;
    input.model = &model;
    input.mesh = &mug;
    input.camera_T_model = camera_T_model;
    return input;
  }
};

// A finger pointing away from the camera (31° from the view ray) shows the camera its back:
// the tip points are a stretch of cylinder and a part of the end cap. A sphere fitted to them
// alone sits nearer the camera than the real end sphere and reads a touch as a gap of 3-6 mm
// (stop 18's late touch-downs); the default capsule fit (the finger's cylinder, then where it
// ends) reads it as a contact. The full sensor model, 12 sensor seeds, the finger's radius
// known (8 mm). Measured: capsule median gap 3.2 mm, 11 of 12 contacts; sphere alone 4.8 mm,
// 4 of 12 (the sensor itself reads the fingertip about 1 mm nearer than it is).
TEST(TouchDetectorTest, DefaultReadsAFingerPointingAwayFromTheCameraAsTouching) {
  const FingerOnTheMug scene;
  const std::vector<SceneObject> objects = scene.Objects();
  // The median gap over the seeds, and how many of them read a contact.
  const auto measure = [&](TouchParams params, int& n_contact) {
    params.estimate_radius = false;
    params.finger_radius_m = HandParams{}.finger_radius_m;
    std::vector<float> gaps_m;
    n_contact = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      KinectSensorParams sensor;
      sensor.seed = seed;
      FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, sensor);
      const RgbdFrame frame = simulator.Simulate(objects, {}, 0, 0.0);
      const TouchResult result =
          MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{})->Update(scene.Input(frame));
      EXPECT_TRUE(result.finger_found) << "seed " << seed;
      gaps_m.push_back(result.gap_m);
      n_contact += result.contact ? 1 : 0;
    }
    std::nth_element(gaps_m.begin(), gaps_m.begin() + 6, gaps_m.end());
    return gaps_m[6];
  };
  int n_default = 0;
  const float default_gap_m = measure(TouchParams{}, n_default);
  EXPECT_GE(n_default, 10);
  EXPECT_LT(default_gap_m, 0.0035F);
  TouchParams sphere;
  sphere.fit_cylinder = false;
  int n_sphere = 0;
  const float sphere_gap_m = measure(sphere, n_sphere);
  std::printf("median gap: default (capsule) %.1f mm, %d of 12 contacts; sphere alone %.1f mm, %d of 12\n",
              1000.0F * default_gap_m, n_default, 1000.0F * sphere_gap_m, n_sphere);
  EXPECT_LT(n_sphere, n_default) << "the case the capsule is for";
}

// The tracker loses the mug under the hand for a frame now and then (in the 5 s holds of the
// touch study, 3 of 78 touches ended and started again for it): a held touch survives
// max_missing_frames frames without a pose, as it survives them without a finger, and then
// ends. The thesis' detector, which has no hysteresis, ends it at once.
TEST(TouchDetectorTest, AHeldTouchSurvivesAMomentsLossOfThePose) {
  const FingerOnTheMug scene;
  const RgbdFrame touched = IdealFrame(scene.Objects());
  const ZoneSet zones = MugStudyZones(1, MugParams{}, -0.5F * std::numbers::pi_v<float>);  // its front facing the camera
  TouchInput input = scene.Input(touched);
  input.zones = &zones;
  const TouchParams params;
  for (const TouchKind kind : {TouchKind::kDefault, TouchKind::kThesis}) {
    SCOPED_TRACE(TouchKindName(kind));
    const auto detector = MakeTouchDetector(kind, params, ThesisTouchParams{});
    input.object_color = Rgb8{25, 40, 110};
    input.tracked = true;
    TouchResult result;
    for (int i = 0; i < params.min_down_frames; ++i) result = detector->Update(input);
    ASSERT_TRUE(result.touching);
    const int zone_id = result.zone_id;
    input.tracked = false;
    for (int lost = 1; lost <= params.max_missing_frames + 1; ++lost) {
      result = detector->Update(input);
      EXPECT_FALSE(result.valid);
      EXPECT_EQ(result.problem, "the object is not tracked");
      EXPECT_FALSE(result.finger_found);
      const bool held = kind == TouchKind::kDefault && lost <= params.max_missing_frames;
      EXPECT_EQ(result.touching, held) << lost << " frames lost";
      if (held) {
        EXPECT_EQ(result.zone_id, zone_id) << "the touch keeps its zone";
      }
    }
    // Found again after a one-frame loss: the touch goes on.
    input.tracked = true;
    detector->Reset();
    for (int i = 0; i < params.min_down_frames; ++i) result = detector->Update(input);
    input.tracked = false;
    result = detector->Update(input);
    input.tracked = true;
    result = detector->Update(input);
    EXPECT_TRUE(result.touching);
  }
}

// A held touch whose finger, for a frame or two, reaches no surface within search_radius_m
// (the hand measured, the fingertip hidden behind it: 25 mm − r off, all at once) survives
// it as it survives a frame without a finger, for max_missing_frames. A finger lifting off
// passes through the gaps beyond leave_gap_m first, and min_up_frames of those end it.
TEST(TouchDetectorTest, AHeldTouchTakesAFingerReachingNoSurfaceForNoneSeenNotForALift) {
  const FingerOnTheMug scene;
  const RgbdFrame touched = IdealFrame(scene.Objects());
  const Eigen::Vector3f toward_camera = -scene.target_camera.normalized();
  const auto hand_off_by = [&](float distance_m) {
    return IdealFrame({scene.mug_object, HandTouching(scene.hand, scene.target_camera + distance_m * toward_camera)});
  };
  const RgbdFrame reaching_none = hand_off_by(0.05F);  // the fingertip 5 cm in front of the mug
  const RgbdFrame lifted = hand_off_by(0.012F);        // 12 mm off: past leave_gap_m, within search_radius_m
  const TouchParams params;
  const auto detector = MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{});
  const auto update = [&](const RgbdFrame& frame) {
    TouchInput input = scene.Input(frame);
    input.object_color = Rgb8{25, 40, 110};
    return detector->Update(input);
  };
  const auto touch_down = [&] {  // whether min_down_frames of contact started a touch
    detector->Reset();
    TouchResult result;
    for (int i = 0; i < params.min_down_frames; ++i) result = update(touched);
    return result.touching;
  };

  ASSERT_TRUE(touch_down());
  for (int i = 1; i <= params.max_missing_frames; ++i) {
    const TouchResult result = update(reaching_none);
    // (The nearest surface is searched no farther: the gap reads as search_radius_m less the
    // finger's radius, still finger_radius_m after fewer than 10 frames.)
    ASSERT_TRUE(result.finger_found) << "the case: a finger seen";
    ASSERT_GE(result.gap_m, params.search_radius_m - params.finger_radius_m - 1e-4F) << "the case: reaching no surface";
    EXPECT_TRUE(result.touching) << i << " frames reaching no surface";  // min_up_frames would have ended it
  }
  EXPECT_TRUE(update(touched).touching) << "the touch goes on";
  for (int i = 1; i <= params.max_missing_frames + 1; ++i) {
    EXPECT_EQ(update(reaching_none).touching, i <= params.max_missing_frames) << i << " frames reaching no surface";
  }

  ASSERT_TRUE(touch_down());
  for (int i = 1; i <= params.min_up_frames; ++i) {
    const TouchResult result = update(lifted);
    ASSERT_GT(result.gap_m, params.leave_gap_m) << "the case: lifted past the leave gap";
    ASSERT_LT(result.gap_m, params.search_radius_m - params.finger_radius_m - 0.002F) << "and the surface within reach";
    EXPECT_EQ(result.touching, i < params.min_up_frames) << i << " frames lifted";
  }
}

// In the touch study's 5 s holds (16 participants, 3 touches of each zone, seed 1) participant
// 11's fingertip showed only 9-22 pixels past the hand that covered the rest of the finger;
// in the frames it showed fewer than min_finger_px the hand was taken for the finger, 7 cm
// away, and the held touch of trial 13 (6 zones) broke into several. Two rules keep it: while
// a touch is held, a region within finger_continuity_m of its fingertip needs only
// min_held_finger_px; and a finger whose tip reaches no surface within search_radius_m (the
// hand, its tip hidden) is a frame without a finger, which a held touch survives for
// max_missing_frames, not a lift (trials 7 and 14 of the same participant and zone showed
// it). Those holds, simulated as the study simulates them (the true pose): with both rules
// they break once at most; with neither (and touch_up after 2 frames, as before them) 31 times.
TEST(TouchDetectorTest, AHeldTouchSurvivesItsFingertipHiddenOrShowingOnlyAFewPixels) {
  TouchStudyParams study;
  study.n_participants = 16;
  study.touches_per_zone = 3;
  study.hold_s = 5.0F;
  study.seed = 1;
  auto scenario = std::make_unique<TouchStudyScenario>(study, MugParams{}, HandParams{});
  constexpr std::size_t kScene = 41;  // participant 11, 6 zones
  ASSERT_EQ(scenario->participant_of(kScene).participant, 11);
  ASSERT_EQ(scenario->n_zones_of(kScene), 6);
  const ZoneSet zones = scenario->zones_of(kScene);
  const Mesh mesh = scenario->models().front().mesh_m;
  const PreparedModel model = Prepare(mesh);
  SimulatedSequence frames(std::move(scenario), kScene, RenderParams{}, KinectSensorParams{});
  // The held touches of trials 7, 13 and 14 (zone 3 each), frame ranges [begin, end).
  const std::vector<std::pair<int, int>> holds = {{1733, 1883}, {3173, 3323}, {3409, 3559}};
  std::vector<std::vector<RgbdFrame>> hold_frames;
  for (const auto& [begin, end] : holds) {
    hold_frames.emplace_back();
    for (int i = begin; i < end; ++i) hold_frames.back().push_back(frames.ReadFrame(static_cast<std::size_t>(i)));
  }

  const auto count_breaks = [&](const TouchParams& params) {
    int n_breaks = 0;
    for (std::size_t h = 0; h < holds.size(); ++h) {
      const auto detector = MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{});
      bool was_touching = false;
      for (std::size_t k = 0; k < hold_frames[h].size(); ++k) {
        TouchInput input;
        input.frame = &hold_frames[h][k];
        input.model = &model;
        input.mesh = &mesh;
        input.camera_T_model =
            frames.ObjectGroundTruth(static_cast<std::size_t>(holds[h].first) + k).at(0).camera_T_model;
        input.zones = &zones;
        input.object_color = Rgb8{25, 40, 110};
        const TouchResult result = detector->Update(input);
        n_breaks += was_touching && !result.touching ? 1 : 0;
        was_touching = result.touching;
      }
    }
    return n_breaks;
  };
  const int n_breaks = count_breaks(TouchParams{});
  TouchParams without;
  without.min_held_finger_px = without.min_finger_px;
  without.max_missing_frames = 0;  // a frame without a finger (or with one reaching no surface) ends the touch
  without.min_up_frames = 2;
  const int n_breaks_without = count_breaks(without);
  std::printf("the 3 holds broke %d times; %d times without the rules\n", n_breaks, n_breaks_without);
  EXPECT_LE(n_breaks, 1);  // 1: trial 14's fingertip read 8-11 mm off for 3 frames
  EXPECT_GE(n_breaks_without, 10) << "the case the rules are for";
}

// One frame's contact far from the others (the finger seen elsewhere, or the pose off, for a
// frame) does not start a touch, nor pull its contact: the touch waits until the contact
// points of min_down_frames frames agree, and starts at their median.
TEST(TouchDetectorTest, DefaultStartsATouchWhereItsContactSettledNotAtAnOutlier) {
  const Mesh mug = MakeMug();
  const PreparedModel model = Prepare(mug);
  const Mesh hand = MakeHandMesh();
  const Pose camera_T_model = MugFacingTheCamera();
  const SceneObject mug_object{&mug, camera_T_model, Rgb8{25, 40, 110}, 1};
  const RgbdFrame mug_only = IdealFrame({mug_object});
  // The finger on the mug's front 2 cm right of its axis (A) or 2 cm left and 3 cm higher (B).
  const auto touching_at = [&](const Eigen::Vector3f& on_model, Eigen::Vector3f& target_model) {
    const Eigen::Vector3f target_camera = SurfaceAt(mug_only, camera_T_model, on_model);
    target_model = camera_T_model.inverse(Eigen::Isometry) * target_camera;
    return IdealFrame({mug_object, HandTouching(hand, target_camera)});
  };
  Eigen::Vector3f a_model;
  Eigen::Vector3f b_model;
  const RgbdFrame at_a = touching_at(Eigen::Vector3f(0.02F, -0.03F, 0.04F), a_model);
  const RgbdFrame at_b = touching_at(Eigen::Vector3f(-0.02F, -0.03F, 0.07F), b_model);
  ASSERT_GT((a_model - b_model).norm(), 0.03F);
  const std::vector<const RgbdFrame*> sequence = {&at_a, &at_a, &at_b, &at_a, &at_a, &at_a, &at_a};

  // The frame and contact of the first touching result, with max_down_spread_m as given.
  const auto first_touch = [&](float max_down_spread_m, Eigen::Vector3f& contact_model) {
    TouchParams params;
    params.max_down_spread_m = max_down_spread_m;
    const auto detector = MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{});
    TouchInput input;
    input.model = &model;
    input.mesh = &mug;
    input.camera_T_model = camera_T_model;
    for (std::size_t i = 0; i < sequence.size(); ++i) {
      input.frame = sequence[i];
      const TouchResult result = detector->Update(input);
      EXPECT_TRUE(result.contact) << "frame " << i << ": gap " << result.gap_m;
      if (result.touching && result.contact_model_m) {
        contact_model = *result.contact_model_m;
        return static_cast<int>(i);
      }
    }
    return -1;
  };
  Eigen::Vector3f settled;
  const int settled_frame = first_touch(TouchParams{}.max_down_spread_m, settled);
  EXPECT_EQ(settled_frame, 5) << "the first three frames with A alone";
  EXPECT_LT((settled - a_model).norm(), 0.005F) << settled.transpose() << " against A " << a_model.transpose();
  // Any spread allowed: the touch starts with the outlier's frame, still at the median (A), not
  // at the smoothed contact of those frames (between A and B).
  Eigen::Vector3f unsettled;
  EXPECT_EQ(first_touch(1.0F, unsettled), 2);
  EXPECT_LT((unsettled - a_model).norm(), 0.005F) << unsettled.transpose();
}

// The sensor's noise puts one frame of a touch a millimetre over enter_gap_m now and then: it
// does not start the count again when the frames' mean gap is clearly a contact, and a finger
// hovering at that height all along is no touch.
TEST(TouchDetectorTest, OneNoisyFrameAmongContactsDoesNotDelayTheTouch) {
  const FingerOnTheMug scene;
  const RgbdFrame touching = IdealFrame(scene.Objects());
  // The fingertip 6 mm nearer the camera than the surface it touched: a gap over enter_gap_m
  // and within enter_max_gap_m (asserted below).
  const Eigen::Vector3f near_camera = scene.target_camera * (1.0F - 0.006F / scene.target_camera.norm());
  const RgbdFrame near = IdealFrame({scene.mug_object, HandTouching(scene.hand, near_camera)});

  // The index of the first touching frame of `sequence` (−1: none), and every frame's gap.
  const auto first_touching = [&](const std::vector<const RgbdFrame*>& sequence, const TouchParams& params,
                                  std::vector<float>& gaps_m) {
    const auto detector = MakeTouchDetector(TouchKind::kDefault, params, ThesisTouchParams{});
    int first = -1;
    gaps_m.clear();
    for (std::size_t i = 0; i < sequence.size(); ++i) {
      const TouchResult result = detector->Update(scene.Input(*sequence[i]));
      EXPECT_TRUE(result.finger_found) << "frame " << i;
      gaps_m.push_back(result.gap_m);
      if (result.touching && first < 0) first = static_cast<int>(i);
    }
    return first;
  };
  const TouchParams defaults;
  const std::vector<const RgbdFrame*> noisy = {&touching, &near, &touching, &touching, &touching, &touching};
  std::vector<float> gaps_m;
  EXPECT_EQ(first_touching(noisy, defaults, gaps_m), 2);
  ASSERT_GT(gaps_m[1], defaults.enter_gap_m) << "the near frame is no contact by itself; the touching one: " << gaps_m[0];
  ASSERT_LE(gaps_m[1], defaults.enter_max_gap_m);
  EXPECT_LE(gaps_m[0], 0.002F);
  // Each frame within enter_gap_m (the mean not counted): three contacts after the near one.
  TouchParams strict = defaults;
  strict.enter_max_gap_m = strict.enter_gap_m;
  EXPECT_EQ(first_touching(noisy, strict, gaps_m), 4);
  // Hovering at that height: the mean is no contact.
  EXPECT_EQ(first_touching({&near, &near, &near, &near, &near, &near}, defaults, gaps_m), -1);
}

RgbdFrame EmptyScene() {
  RgbdFrame frame;
  frame.intrinsics = CameraIntrinsics::KinectV1();
  frame.depth = DepthImage(640, 480, 0);
  return frame;
}

TEST(TouchDetectorTest, BadInputIsAnInvalidResultWithItsReason) {
  const Mesh mug = MakeMug();
  const PreparedModel model = Prepare(mug);
  Pose camera_T_model = Pose::Identity();
  camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.0F, 1.0F);
  for (const TouchKind kind : {TouchKind::kDefault, TouchKind::kThesis}) {
    const auto detector = MakeTouchDetector(kind, TouchParams{}, ThesisTouchParams{});
    RgbdFrame no_depth;
    TouchInput input;
    input.frame = &no_depth;
    input.model = &model;
    input.mesh = &mug;
    input.camera_T_model = camera_T_model;
    input.object_color = MeanVertexColor(mug);
    TouchResult result = detector->Update(input);
    EXPECT_FALSE(result.valid);
    EXPECT_NE(result.problem.find("no depth"), std::string::npos) << result.problem;
    EXPECT_FALSE(result.touching);

    input.frame = nullptr;
    EXPECT_FALSE(detector->Update(input).valid);

    const RgbdFrame empty = EmptyScene();  // depth, nothing measured, no colour
    input.frame = &empty;
    result = detector->Update(input);
    if (kind == TouchKind::kDefault) {
      EXPECT_TRUE(result.valid) << result.problem;  // colour is optional for ours
      EXPECT_FALSE(result.finger_found);
    } else {
      EXPECT_FALSE(result.valid);
      EXPECT_NE(result.problem.find("colour"), std::string::npos) << result.problem;
    }
  }
  // The thesis' mode without the object's solid colour.
  RgbdFrame coloured = EmptyScene();
  coloured.color = ColorImage(640, 480);
  TouchInput input;
  input.frame = &coloured;
  input.model = &model;
  input.mesh = &mug;
  input.camera_T_model = camera_T_model;
  const TouchResult result = MakeTouchDetector(TouchKind::kThesis, {}, {})->Update(input);
  EXPECT_FALSE(result.valid);
  EXPECT_NE(result.problem.find("object colour"), std::string::npos) << result.problem;
}

TEST(TouchDetectorTest, BadParametersThrowNamingTheField) {
  TouchParams params;
  params.leave_gap_m = 0.001F;
  params.enter_gap_m = 0.003F;
  EXPECT_NE(ErrorMessage([&] { (void)MakeTouchDetector(TouchKind::kDefault, params, {}); }).find("touch.leave_gap_m"),
            std::string::npos);
  params = TouchParams{};
  params.enter_max_gap_m = 0.002F;
  EXPECT_NE(ErrorMessage([&] { (void)MakeTouchDetector(TouchKind::kDefault, params, {}); }).find("touch.enter_max_gap_m"),
            std::string::npos);
  params = TouchParams{};
  params.min_down_frames = 0;
  EXPECT_NE(ErrorMessage([&] { (void)MakeTouchDetector(TouchKind::kDefault, params, {}); }).find("touch.min_down_frames"),
            std::string::npos);
  ThesisTouchParams thesis;
  thesis.hue_tolerance = 2.0F;
  EXPECT_NE(ErrorMessage([&] { (void)MakeTouchDetector(TouchKind::kThesis, {}, thesis); }).find("touch.thesis.hue_tolerance"),
            std::string::npos);
}

TEST(TouchDetectorTest, TouchKindNamesRoundTrip) {
  for (const TouchKind kind : {TouchKind::kDefault, TouchKind::kThesis}) {
    EXPECT_EQ(ParseTouchKind(TouchKindName(kind), "--touch"), kind);
  }
  EXPECT_EQ(ErrorMessage([] { (void)ParseTouchKind("magic", "--touch"); }),
            "--touch: 'magic' is not a touch detector; expected default or thesis");
}

TEST(TouchDetectorTest, HsvOfPrimariesAndHueDistanceWrapsAround) {
  EXPECT_NEAR(ToHsv(Rgb8{255, 0, 0}).h, 0.0F, 1e-6F);
  EXPECT_NEAR(ToHsv(Rgb8{0, 255, 0}).h, 1.0F / 3.0F, 1e-6F);
  EXPECT_NEAR(ToHsv(Rgb8{0, 0, 255}).h, 2.0F / 3.0F, 1e-6F);
  EXPECT_NEAR(ToHsv(Rgb8{128, 128, 128}).s, 0.0F, 1e-6F);
  EXPECT_NEAR(HueDistance(0.95F, 0.05F), 0.1F, 1e-6F);
  const Mesh mug = MakeMug();
  ASSERT_TRUE(MeanVertexColor(mug).has_value());
  EXPECT_EQ(*MeanVertexColor(mug), (Rgb8{25, 40, 110}));
  EXPECT_FALSE(MeanVertexColor(Mesh{}).has_value());
}

}  // namespace
}  // namespace touchtrack
