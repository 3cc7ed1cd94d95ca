// The touch stage (touch/touch.h) on a simulated touch-study scene with the full Kinect v1
// sensor model and the mug's true pose: the per-frame time of the default detector (and of
// the thesis' baseline) over every frame, touches, hovers and idle frames alike.
// Budget (issue 6): the default stage adds <= 1 ms per 640x480 frame, median, on one core.
//
//   taskset -c 1 touchtrack_bench --benchmark_filter=Touch
#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/touch/touch.h"

namespace touchtrack {
namespace {

double TouchPercentile(std::vector<double> values, double share) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[std::min(values.size() - 1, static_cast<std::size_t>(share * static_cast<double>(values.size())))];
}

// One participant's 4-zone condition (two touches per zone), simulated before timing.
struct TouchRun {
  std::vector<RgbdFrame> frames;
  std::vector<Pose> camera_T_model;
  Plane ground;
  Mesh mesh;
  ZoneSet zones;
  TouchRun() {
    TouchStudyParams study;
    study.n_participants = 1;
    study.touches_per_zone = 2;
    study.hold_s = 1.0F;
    study.condition_1_zone = false;
    study.condition_2_zones = false;
    study.condition_6_zones = false;
    const TouchStudyScenario scenario(study, MugParams{}, HandParams{});
    mesh = scenario.models().front().mesh_m;
    zones = scenario.zones_of(0);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, KinectSensorParams{}));
    ScenarioFrame world;
    const int n = std::min(300, scenario.scenes().front().n_frames);
    for (int i = 0; i < n; ++i) {
      scenario.Frame(0, i, world);
      frames.emplace_back();
      simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frames.back());
      camera_T_model.push_back(world.truth.front().camera_T_model);
      ground = Plane{world.planes.front().n_camera, world.planes.front().d_m};
    }
  }
};

void RunTouch(benchmark::State& state, TouchKind kind) {
  static const TouchRun run;
  static const PreparedModel model = Prepare(run.mesh);
  std::vector<double> frame_ms;
  int n_finger = 0;
  for (auto _ : state) {
    const auto detector = MakeTouchDetector(kind, TouchParams{}, ThesisTouchParams{});
    for (std::size_t i = 0; i < run.frames.size(); ++i) {
      TouchInput input;
      input.frame = &run.frames[i];
      input.model = &model;
      input.mesh = &run.mesh;
      input.camera_T_model = run.camera_T_model[i];
      input.zones = &run.zones;
      input.object_color = MeanVertexColor(run.mesh);
      input.ground_camera = run.ground;
      const TouchResult result = detector->Update(input);
      frame_ms.push_back(1000.0 * result.time_s);
      if (result.finger_found) ++n_finger;
    }
  }
  state.counters["median_ms"] = TouchPercentile(frame_ms, 0.5);
  state.counters["p90_ms"] = TouchPercentile(frame_ms, 0.9);
  state.counters["max_ms"] = TouchPercentile(frame_ms, 1.0);
  state.counters["finger_frames"] = n_finger;
}

void BM_TouchFrame_Default(benchmark::State& state) { RunTouch(state, TouchKind::kDefault); }
void BM_TouchFrame_Thesis(benchmark::State& state) { RunTouch(state, TouchKind::kThesis); }
BENCHMARK(BM_TouchFrame_Default)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_TouchFrame_Thesis)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace touchtrack
