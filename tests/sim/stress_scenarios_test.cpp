// Each stress scenario does what its name says, measured on what the camera would see
// (rendered labels and colours) and on the ground truth.
#include "touchtrack/sim/stress_scenarios.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/error.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

const CameraIntrinsics kCamera = CameraIntrinsics::KinectV1();

std::unique_ptr<Scenario> Make(StressKind kind, const StressParams& params = {}) {
  return MakeStressScenario(kind, ScenarioModel{1, "mug", MakeMug()}, params);
}

int CountLabel(const RenderedView& view, std::int32_t label) {
  return static_cast<int>(std::count(view.labels.begin(), view.labels.end(), label));
}

RenderedView RenderFrame(const ScenarioFrame& frame) {
  RenderedView view;
  RenderParams render;
  if (frame.light_camera_m) {
    render.light_x_m = frame.light_camera_m->x();
    render.light_y_m = frame.light_camera_m->y();
    render.light_z_m = frame.light_camera_m->z();
  }
  Render(kCamera, frame.objects, frame.planes, render, view);
  return view;
}


TEST(StressScenariosTest, NamesAndEveryKindIsDeterministicWithTheObjectInViewAtTheStart) {
  for (const StressKind kind : AllStressKinds()) {
    const auto scenario = Make(kind);
    EXPECT_EQ(scenario->name(), StressScenarioName(kind));
    EXPECT_EQ(scenario->name().substr(0, 7), "stress-");
    ASSERT_EQ(scenario->scenes().size(), 1U);
    ScenarioFrame first, again;
    scenario->Frame(0, 17, first);
    scenario->Frame(0, 3, again);
    scenario->Frame(0, 17, again);
    ASSERT_EQ(first.objects.size(), again.objects.size());
    for (std::size_t i = 0; i < first.objects.size(); ++i) {
      EXPECT_TRUE(first.objects[i].camera_T_model.isApprox(again.objects[i].camera_T_model)) << scenario->name();
    }
    ScenarioFrame start;
    scenario->Frame(0, 0, start);
    ASSERT_EQ(start.truth.size(), 1U);
    EXPECT_TRUE(start.truth[0].camera_T_model.isApprox(start.objects[0].camera_T_model));
    EXPECT_GT(CountLabel(RenderFrame(start), 1), 500) << scenario->name();
  }
}

TEST(StressScenariosTest, FastMotionReachesItsPeakSpeedSpinAndLiftAndNeverSinksIntoTheTable) {
  const StressParams params;
  const auto scenario = Make(StressKind::kFastMotion, params);
  const Mesh mug = MakeMug();
  const float dt = 1.0F / params.rate_hz;
  float peak_speed = 0.0F, peak_spin = 0.0F, highest = 0.0F;
  ScenarioFrame previous, frame;
  scenario->Frame(0, 0, previous);
  for (int i = 1; i < params.n_frames; ++i) {
    scenario->Frame(0, i, frame);
    const Pose& a = previous.truth[0].camera_T_model;
    const Pose& b = frame.truth[0].camera_T_model;
    peak_speed = std::max(peak_speed, (b.translation() - a.translation()).norm() / dt);
    const float height = frame.planes[0].n_camera.dot(b.translation()) - frame.planes[0].d_m;
    highest = std::max(highest, height);
    if (height < 1e-4F) peak_spin = std::max(peak_spin, RotationAngleBetweenRad(a, b) / dt);  // on the table: a pure turn
    for (const Eigen::Vector3f& v : mug.vertices) {
      ASSERT_GT(frame.planes[0].n_camera.dot(b * v) - frame.planes[0].d_m, -1e-4F) << "frame " << i;
    }
    previous = frame;
  }
  EXPECT_GT(peak_speed, 0.9F * params.peak_speed_m_s);
  EXPECT_LT(peak_speed, 1.3F * params.peak_speed_m_s);
  EXPECT_GT(peak_spin, 0.85F * params.peak_spin_rad_s);
  EXPECT_LT(peak_spin, 1.1F * params.peak_spin_rad_s);
  EXPECT_NEAR(highest, params.lift_m, 0.01F);
}

TEST(StressScenariosTest, HandCoversTheWantedShareOfTheObjectAndThenLeavesIt) {
  StressParams params;
  params.n_frames = 90;  // one sweep: in view at its middle only
  const auto scenario = Make(StressKind::kHandOcclusion, params);
  float deepest = 0.0F;
  int n_clear = 0;
  for (int i = 0; i < params.n_frames; i += 5) {
    ScenarioFrame frame;
    scenario->Frame(0, i, frame);
    ASSERT_EQ(frame.objects.size(), 2U);
    EXPECT_EQ(frame.objects[1].label, kHandLabel);
    const RenderedView with_hand = RenderFrame(frame);
    frame.objects.pop_back();
    const int unoccluded = CountLabel(RenderFrame(frame), 1);
    const float covered = 1.0F - static_cast<float>(CountLabel(with_hand, 1)) / static_cast<float>(unoccluded);
    deepest = std::max(deepest, covered);
    n_clear += covered == 0.0F ? 1 : 0;
  }
  EXPECT_NEAR(deepest, params.occluded_share, 0.2F);  // the palm; the finger hides a little more
  EXPECT_GE(n_clear, 4);  // at the start and end of the sweep the hand is out of the way
}

TEST(StressScenariosTest, ObjectLeavesTheViewForTheWantedTimeAndComesBackTurned) {
  StressParams params;
  params.n_frames = 180;
  const auto scenario = Make(StressKind::kLeaveView, params);
  int longest_out = 0, run = 0;
  for (int i = 0; i < params.n_frames; ++i) {
    ScenarioFrame frame;
    scenario->Frame(0, i, frame);
    const bool seen = CountLabel(RenderFrame(frame), 1) > 0;
    run = seen ? 0 : run + 1;
    longest_out = std::max(longest_out, run);
  }
  EXPECT_GE(longest_out, static_cast<int>(params.out_of_view_s * params.rate_hz));
  ScenarioFrame first, last;
  scenario->Frame(0, 0, first);
  scenario->Frame(0, params.n_frames - 1, last);
  EXPECT_GT(CountLabel(RenderFrame(last), 1), 500);
  EXPECT_NEAR(RotationAngleBetweenRad(first.truth[0].camera_T_model, last.truth[0].camera_T_model), 1.5708F, 0.01F);
}

TEST(StressScenariosTest, ClutterStandsAroundTheObjectVisiblyAndNeverInItsWay) {
  StressParams params;
  params.n_frames = 240;
  const auto scenario = Make(StressKind::kClutter, params);
  const Mesh mug = MakeMug();
  for (int i = 0; i < params.n_frames; i += 20) {
    ScenarioFrame frame;
    scenario->Frame(0, i, frame);
    ASSERT_EQ(frame.objects.size(), static_cast<std::size_t>(params.n_clutter) + 1);
    for (std::size_t p = 1; p < frame.objects.size(); ++p) {
      const SceneObject& prop = frame.objects[p];
      EXPECT_EQ(prop.label, kClutterLabel);
      const AxisAlignedBox box = BoundingBox(prop.mesh->vertices);
      const Pose prop_T_model = prop.camera_T_model.inverse() * frame.objects[0].camera_T_model;
      for (const Eigen::Vector3f& v : mug.vertices) {
        const Eigen::Vector3f q = prop_T_model * v;
        ASSERT_FALSE((q.array() > box.min.array()).all() && (q.array() < box.max.array()).all())
            << "the mug runs into prop " << p << " at frame " << i;
      }
    }
    if (i == 0) {
      EXPECT_GT(CountLabel(RenderFrame(frame), kClutterLabel), 2000);
    }
  }
  params.n_clutter = 50;
  EXPECT_THROW((void)Make(StressKind::kClutter, params), Error);
}

TEST(StressScenariosTest, LightingMovesTheLightAndDriftsTheSensorGain) {
  const StressParams params;
  const auto scenario = Make(StressKind::kLighting, params);
  const KinectSensorParams sensor = scenario->SensorFor(0, KinectSensorParams{});
  EXPECT_TRUE(sensor.lighting_change);
  EXPECT_FLOAT_EQ(sensor.lighting_gain_sigma, params.lighting_gain_sigma);
  float darkest = 1e9F, brightest = 0.0F;
  for (int i = 0; i < params.n_frames; i += 15) {
    ScenarioFrame frame;
    scenario->Frame(0, i, frame);
    ASSERT_TRUE(frame.light_camera_m.has_value());
    const RenderedView view = RenderFrame(frame);
    double sum = 0.0;
    int n = 0;
    for (std::size_t p = 0; p < view.labels.size(); ++p) {
      if (view.labels[p] != -2) continue;  // the table
      const Rgb8 c = view.color.pixels[p];
      sum += c.r + c.g + c.b;
      ++n;
    }
    const float mean = static_cast<float>(sum / n) * LightingGain(sensor, i);
    darkest = std::min(darkest, mean);
    brightest = std::max(brightest, mean);
  }
  EXPECT_GT(brightest / darkest, 1.3F);
}

}  // namespace
}  // namespace touchtrack
