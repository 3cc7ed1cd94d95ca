// Gestures from scripted pose sequences at 30 Hz: a mug standing on a table 0.8 m in front
// of the camera is turned, tilted, flipped, lifted, moved and pointed, with tracker-like
// jitter; every scripted gesture must be reported once, and nothing else.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/interpret/action_map.h"
#include "touchtrack/interpret/gestures.h"

namespace touchtrack {
namespace {

constexpr double kRateHz = 30.0;
constexpr float kDeg = std::numbers::pi_v<float> / 180.0F;
const Eigen::Vector3f kCentreModel(0.0F, 0.0F, 0.05F);  // the mug's middle

// The table: camera looking forward, the table 0.3 m below the camera (OpenCV: y down).
Plane Table() {
  Plane plane;
  plane.n_camera = Eigen::Vector3f(0.0F, -1.0F, 0.0F);
  plane.d_m = -0.3F;  // n · p = d: y = 0.3
  return plane;
}

// camera_T_model of a mug standing on the table at `position` (camera frame), turned by
// `turn_rad` about its axis, tilted by `tilt_rad` about the camera's x axis, lifted `lift_m`.
Pose MugPose(const Eigen::Vector3f& position, float turn_rad, float tilt_rad, float lift_m) {
  // Model z (the mug's axis) points up: camera −y.
  Eigen::Matrix3f standing;
  standing << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisf(tilt_rad, Eigen::Vector3f::UnitX()).toRotationMatrix() * standing *
                  Eigen::AngleAxisf(turn_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
  pose.translation() = position + Eigen::Vector3f(0.0F, -lift_m, 0.0F);
  return pose;
}

struct Keyframe {
  double t_s;
  float turn_deg = 0.0F;
  float tilt_deg = 0.0F;
  float lift_m = 0.0F;
  float x_m = 0.0F;  // along the table, camera right
};

// Linear between keyframes, with seeded jitter of about 1 mm and 0.5° a frame, as a tracker gives.
std::vector<Pose> Script(const std::vector<Keyframe>& keys, std::uint64_t seed = 1) {
  std::mt19937_64 random(seed);
  std::normal_distribution<float> noise(0.0F, 1.0F);
  std::vector<Pose> poses;
  const double end_s = keys.back().t_s;
  for (int i = 0; static_cast<double>(i) / kRateHz <= end_s + 1e-9; ++i) {
    const double t = static_cast<double>(i) / kRateHz;
    std::size_t k = 0;
    while (k + 2 < keys.size() && keys[k + 1].t_s <= t) ++k;
    const Keyframe& a = keys[k];
    const Keyframe& b = keys[std::min(k + 1, keys.size() - 1)];
    const auto w = static_cast<float>(b.t_s > a.t_s ? std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 1.0);
    const auto mix = [w](float x, float y) { return x + w * (y - x); };
    Pose pose = MugPose(Eigen::Vector3f(mix(a.x_m, b.x_m), 0.3F - 0.05F, 0.8F), mix(a.turn_deg, b.turn_deg) * kDeg,
                        mix(a.tilt_deg, b.tilt_deg) * kDeg, mix(a.lift_m, b.lift_m));
    const Eigen::Vector3f jitter_rad(noise(random), noise(random), noise(random));
    pose.linear() = pose.linear() * Eigen::AngleAxisf(0.5F * kDeg * jitter_rad.norm(), jitter_rad.normalized()).toRotationMatrix();
    pose.translation() += 0.001F * Eigen::Vector3f(noise(random), noise(random), noise(random));
    poses.push_back(pose);
  }
  return poses;
}

std::vector<GestureEvent> Interpret(const std::vector<Pose>& poses, const GestureParams& params = {},
                              const std::function<bool(std::size_t)>& seen = nullptr) {
  GestureInterpreter interpreter(params, kCentreModel);
  std::vector<GestureEvent> all;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    GestureInput input;
    input.timestamp_s = static_cast<double>(i) / kRateHz;
    if (!seen || seen(i)) input.camera_T_model = poses[i];
    input.ground_camera = Table();
    for (const GestureEvent& e : interpreter.Update(input)) all.push_back(e);
  }
  return all;
}

std::map<std::string, int> Counts(const std::vector<GestureEvent>& events) {
  std::map<std::string, int> counts;
  for (const GestureEvent& e : events) {
    std::string key(GestureTypeName(e.type));
    if (e.type == GestureType::kRotate) key += e.direction > 0 ? " ccw" : " cw";
    ++counts[key];
  }
  return counts;
}

TEST(GesturesTest, StandingStillWithTrackerJitterFiresNothing) {
  EXPECT_TRUE(Interpret(Script({{0.0}, {5.0}})).empty());
}

TEST(GesturesTest, EveryRotationStepFiresOnceWithItsDirection) {
  // 100° counter-clockwise (seen from above) over 2 s: six steps of 15°, 10° over. Then 50°
  // back: the 10° first, then two whole steps (the rest, 10°, is not a step).
  const std::vector<GestureEvent> events =
      Interpret(Script({{0.0}, {0.5}, {2.5, 100.0F}, {3.5, 100.0F}, {4.5, 50.0F}, {6.0, 50.0F}}));
  const std::map<std::string, int> expected{{"rotate ccw", 6}, {"rotate cw", 2}};
  EXPECT_EQ(Counts(events), expected);
  for (const GestureEvent& e : events) EXPECT_FLOAT_EQ(e.angle_deg, 15.0F);
}

TEST(GesturesTest, ABriefAccidentalTurnDoesNotFire) {
  // 20° and back within 0.2 s: shorter than the time to live.
  EXPECT_TRUE(Interpret(Script({{0.0}, {1.0}, {1.1, 20.0F}, {1.2}, {3.0}})).empty());
}

TEST(GesturesTest, TiltAndFlipFireOnceEachAndUprightWhenBack) {
  // Tilt to 45°, hold, back; then a quick flip to 90° (0.3 s), hold, quickly back.
  const std::vector<GestureEvent> events = Interpret(Script({{0.0},
                                                       {0.5},
                                                       {1.5, 0.0F, 45.0F},
                                                       {2.5, 0.0F, 45.0F},
                                                       {3.5},
                                                       {4.5},
                                                       {4.8, 0.0F, 90.0F},
                                                       {6.0, 0.0F, 90.0F},
                                                       {6.3},
                                                       {7.5}}));
  const std::map<std::string, int> expected{{"tilt", 1}, {"flip", 1}, {"upright", 2}};
  EXPECT_EQ(Counts(events), expected);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].type, GestureType::kTilt);
  EXPECT_NEAR(events[0].angle_deg, 45.0F, 3.0F);
  EXPECT_LT(events[0].vector_camera.z(), -0.9F);  // tilted about the camera's x axis: the top leans towards the camera
  EXPECT_EQ(events[1].type, GestureType::kUpright);
  EXPECT_EQ(events[2].type, GestureType::kFlip);
  EXPECT_EQ(events[3].type, GestureType::kUpright);
}

TEST(GesturesTest, LiftAndPutDownFireOnceAndMovesAlongTheTableEveryFiveCentimetres) {
  // Lifted 10 cm, held, put down; then slid 11 cm to the right.
  const std::vector<GestureEvent> events = Interpret(Script({{0.0},
                                                       {0.5},
                                                       {1.0, 0.0F, 0.0F, 0.10F},
                                                       {2.0, 0.0F, 0.0F, 0.10F},
                                                       {2.5},
                                                       {3.5},
                                                       {5.5, 0.0F, 0.0F, 0.0F, 0.11F},
                                                       {6.5, 0.0F, 0.0F, 0.0F, 0.11F}}));
  const std::map<std::string, int> expected{{"lift", 1}, {"put_down", 1}, {"move", 2}};
  EXPECT_EQ(Counts(events), expected);
  for (const GestureEvent& e : events) {
    if (e.type == GestureType::kLift) {
      EXPECT_GT(e.height_m, 0.03F);
    }
    if (e.type == GestureType::kMove) {
      EXPECT_NEAR(e.vector_camera.x(), 0.05F, 0.002F);
      EXPECT_NEAR(e.vector_camera.y(), 0.0F, 0.002F);
    }
  }
}

TEST(GesturesTest, ALiftedObjectPointsWhereItsAxisTurns) {
  // Lifted, then turned 40° about its axis (its x axis sweeps 40° round): two point events
  // 15° apart and the rotate steps; standing, the same turn points nowhere.
  const std::vector<GestureEvent> events = Interpret(Script({{0.0},
                                                       {0.5},
                                                       {1.0, 0.0F, 0.0F, 0.10F},
                                                       {1.5, 0.0F, 0.0F, 0.10F},
                                                       {3.0, 40.0F, 0.0F, 0.10F},
                                                       {4.0, 40.0F, 0.0F, 0.10F}}));
  const std::map<std::string, int> expected{{"lift", 1}, {"point", 2}, {"rotate ccw", 2}};
  EXPECT_EQ(Counts(events), expected);
}

TEST(GesturesTest, AnObjectBackAfterAGapStartsAfreshWithoutABurst) {
  // Unseen from 1 s to 3 s, during which it was turned 90°.
  const std::vector<Pose> poses = Script({{0.0}, {1.0}, {1.1, 90.0F}, {4.0, 90.0F}});
  EXPECT_TRUE(Interpret(poses, {}, [](std::size_t i) { return i < 30 || i >= 90; }).empty());
}

TEST(GesturesTest, AJumpDiscardsThePartStepTurnedBeforeIt) {
  // 10° turned, then a corrected (jumped) pose, then 10° more: 20° in all, but the first 10°
  // came before the correction and are not trusted, so no 15° step is complete.
  const std::vector<Pose> poses = Script({{0.0}, {0.5}, {1.0, 10.0F}, {1.5, 10.0F}, {2.0, 20.0F}, {3.0, 20.0F}});
  for (const bool jump : {false, true}) {
    GestureInterpreter interpreter(GestureParams{}, kCentreModel);
    std::size_t n_rotate = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      GestureInput input;
      input.timestamp_s = static_cast<double>(i) / kRateHz;
      input.camera_T_model = poses[i];
      input.ground_camera = Table();
      input.pose_jumped = jump && i == 45;  // 1.5 s: between the two turns
      for (const GestureEvent& e : interpreter.Update(input)) n_rotate += e.type == GestureType::kRotate ? 1 : 0;
    }
    EXPECT_EQ(n_rotate, jump ? 0U : 1U) << (jump ? "with" : "without") << " the jump";
  }
}

TEST(GesturesTest, AmbiguousTurnsAreNotCounted) {
  const std::vector<Pose> poses = Script({{0.0}, {0.5}, {2.5, 90.0F}, {3.5, 90.0F}});
  GestureInterpreter interpreter(GestureParams{}, kCentreModel);
  std::size_t n_events = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    GestureInput input;
    input.timestamp_s = static_cast<double>(i) / kRateHz;
    input.camera_T_model = poses[i];
    input.turn_ambiguous = true;
    n_events += interpreter.Update(input).size();
  }
  EXPECT_EQ(n_events, 0U);
}

TEST(GesturesTest, TouchEventsPassThroughWithTheirZone) {
  GestureInterpreter interpreter(GestureParams{}, kCentreModel);
  const std::vector<TouchEvent> touches{{TouchEvent::Type::kDown, 3, Eigen::Vector3f(0.04F, 0.0F, 0.05F), 1.0, 0.0}};
  GestureInput input;
  input.timestamp_s = 1.0;
  input.touch_events = &touches;
  const std::vector<GestureEvent> events = interpreter.Update(input);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].type, GestureType::kTouchDown);
  EXPECT_EQ(events[0].zone_id, 3);
  EXPECT_FLOAT_EQ(events[0].contact_model_m.x(), 0.04F);
}

TEST(GesturesTest, BadParametersAreErrorsNamingTheField) {
  GestureParams params;
  params.rotation_step_deg = 0.0F;
  try {
    GestureInterpreter interpreter(params, kCentreModel);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("interpret.rotation_step_deg"), std::string::npos) << e.what();
  }
  params = GestureParams{};
  params.flip_deg = 40.0F;
  EXPECT_THROW(GestureInterpreter(params, kCentreModel), Error);
}

class ActionMapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::ScratchDir(std::string("actions-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::filesystem::path Write(const std::string& text) {
    const std::filesystem::path file = dir_ / "actions.json";
    std::ofstream(file) << text;
    return file;
  }
  std::filesystem::path dir_;
};

TEST_F(ActionMapTest, MapsGesturesOnObjectsAndZonesToActions) {
  const ActionMap map = ActionMap::Read(Write(R"({"format": "touchtrack-actions", "version": 1, "actions": [
      {"gesture": "rotate", "direction": "clockwise", "object": "mug", "action": "volume_up"},
      {"gesture": "rotate", "direction": "counter_clockwise", "object": "mug", "action": "volume_down"},
      {"gesture": "touch_down", "zone": "zone 1", "action": "play"},
      {"gesture": "flip", "action": "mute"}]})"));
  GestureEvent rotate;
  rotate.type = GestureType::kRotate;
  rotate.direction = -1;
  EXPECT_EQ(map.ActionsFor(rotate, "mug", ""), std::vector<std::string>{"volume_up"});
  EXPECT_TRUE(map.ActionsFor(rotate, "duck", "").empty());
  rotate.direction = 1;
  EXPECT_EQ(map.ActionsFor(rotate, "mug", ""), std::vector<std::string>{"volume_down"});
  GestureEvent touch;
  touch.type = GestureType::kTouchDown;
  EXPECT_EQ(map.ActionsFor(touch, "mug", "zone 1"), std::vector<std::string>{"play"});
  EXPECT_TRUE(map.ActionsFor(touch, "mug", "zone 2").empty());
  GestureEvent flip;
  flip.type = GestureType::kFlip;
  EXPECT_EQ(map.ActionsFor(flip, "duck", ""), std::vector<std::string>{"mute"});
}

TEST_F(ActionMapTest, BadFilesAreOneLineErrorsNamingTheField) {
  const auto error_of = [&](const std::string& text) {
    try {
      (void)ActionMap::Read(Write(text));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{").find("is not JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "x", "version": 1, "actions": []})").find("format"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "touchtrack-actions", "version": 2, "actions": []})").find("version: 2"),
            std::string::npos);
  const std::string bad_direction = error_of(R"({"format": "touchtrack-actions", "version": 1, "actions": [
      {"gesture": "rotate", "direction": "left", "action": "a"}]})");
  EXPECT_NE(bad_direction.find("actions[0]: direction: 'left'"), std::string::npos) << bad_direction;
  const std::string bad_gesture = error_of(R"({"format": "touchtrack-actions", "version": 1, "actions": [
      {"gesture": "wave", "action": "a"}]})");
  EXPECT_NE(bad_gesture.find("actions[0]: gesture: 'wave' is not a gesture"), std::string::npos) << bad_gesture;
  EXPECT_NE(error_of(R"({"format": "touchtrack-actions", "version": 1, "actions": [{"gesture": "tilt"}]})")
                .find("action: missing"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format": "touchtrack-actions", "version": 1, "actions": [
      {"gesture": "tilt", "zone": "z", "action": "a"}]})").find("zone: only"),
            std::string::npos);
}

// Found by fuzz/action_map_fuzzer: a format that is not a string escaped as nlohmann's
// type_error, a number past double's range as its out_of_range, and a version past int's
// range was truncated (4294967297 read as 1).
TEST_F(ActionMapTest, FuzzedHeadersAreErrorsNotOtherExceptions) {
  for (const std::string& text : {std::string(R"({"format": 1, "version": 1, "actions": []})"),
                                  std::string(R"({"format": "touchtrack-actions", "version": 11e308, "actions": []})"),
                                  std::string(R"({"format": "touchtrack-actions", "version": 1, "actions": [-1e400]})"),
                                  std::string(R"({"format": null, "version": 1, "actions": []})"),
                                  std::string(R"({"format": ["touchtrack-actions"], "version": 1, "actions": []})"),
                                  std::string(R"({"format": "touchtrack-actions", "version": 4294967297, "actions": []})"),
                                  std::string(R"({"format": "touchtrack-actions", "version": 18446744073709551615, "actions": []})"),
                                  std::string(R"({"format": "touchtrack-actions", "version": -4294967295, "actions": []})")}) {
    EXPECT_THROW((void)ActionMap::Read(Write(text)), Error) << text;
  }
  try {
    (void)ActionMap::Read(Write(R"({"format": "touchtrack-actions", "version": 4294967297, "actions": []})"));
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("version: 4294967297 is not supported"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace touchtrack
