// Latency from a frame's arrival to its events leaving the process (issue 7: median ≤ 5 ms
// on replay): the whole loop on simulated touch-study frames (the mug tracked with a hand
// touching its zones) — Pipeline::Process (tracking, touch, gestures), naming the gestures
// and mapping actions, one JSON line per gesture to a file and the OSC messages (TUIO 2.0
// bundle, pose, gestures, actions) sent to a UDP port on loopback.
//
//   taskset -c 1 touchtrack_bench --benchmark_filter=EventLatency
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/output/event_output.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/touch_study.h"

namespace touchtrack {
namespace {

double Percentile(std::vector<double> values, double share) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[std::min(values.size() - 1, static_cast<std::size_t>(share * static_cast<double>(values.size())))];
}

// One participant touching the four zones once each, simulated before timing.
struct TouchRun {
  std::vector<RgbdFrame> frames;
  ZoneSet zones;
  TouchRun() {
    TouchStudyParams study;
    study.n_participants = 1;
    study.touches_per_zone = 1;
    study.hold_s = 1.0F;
    study.condition_1_zone = false;
    study.condition_2_zones = false;
    study.condition_6_zones = false;
    const TouchStudyScenario scenario(study, MugParams{}, HandParams{});
    zones = scenario.zones_of(0);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, KinectSensorParams{}));
    ScenarioFrame world;
    for (int i = 0; i < scenario.scenes().front().n_frames; ++i) {
      scenario.Frame(0, i, world);
      if (world.light_camera_m) simulator.set_light_camera_m(*world.light_camera_m);
      frames.emplace_back();
      simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frames.back());
    }
  }
};

void BM_EventLatency_TouchStudy(benchmark::State& state) {
  static const TouchRun run;
  static const Mesh mesh = MakeMug();
  static const PreparedModel model = Prepare(mesh);
  const std::filesystem::path log_file = std::filesystem::temp_directory_path() / "touchtrack_bench_events.jsonl";
  const ActionMap actions({ActionRule{GestureType::kTouchDown, std::nullopt, std::nullopt, std::nullopt, "press"}});
  std::vector<double> latency_ms;
  std::size_t n_gestures = 0;
  for (auto _ : state) {
    Pipeline pipeline({{&model, "mug", &mesh, &run.zones, std::nullopt}}, PipelineParams{});
    EventLog log(log_file, OutputFrame::kThesis);
    OscOutput osc("127.0.0.1:39999", OscParams{}, OutputFrame::kThesis);  // nobody listens: UDP does not wait
    std::vector<Pose> last(1, Pose::Identity());
    const std::vector<const ZoneSet*> zones{&run.zones};
    for (const RgbdFrame& frame : run.frames) {
      const auto arrival = std::chrono::steady_clock::now();
      const FrameResult result = pipeline.Process(frame);
      if (result.objects.front().track.valid) last.front() = result.objects.front().track.camera_T_model;
      const std::vector<NamedGesture> gestures = NameGestures(result, zones, actions, last);
      log.Write(result.frame_index, result.timestamp_s, gestures);
      osc.Send(result, frame.intrinsics, gestures);
      const auto left = std::chrono::steady_clock::now();
      // Frames that ran the detector (the first, or after a loss) are counted too.
      latency_ms.push_back(std::chrono::duration<double, std::milli>(left - arrival).count());
      n_gestures += gestures.size();
    }
  }
  std::filesystem::remove(log_file);
  state.counters["median_ms"] = Percentile(latency_ms, 0.5);
  state.counters["p90_ms"] = Percentile(latency_ms, 0.9);
  state.counters["p99_ms"] = Percentile(latency_ms, 0.99);
  state.counters["frames"] = static_cast<double>(run.frames.size());
  state.counters["gestures"] = static_cast<double>(n_gestures);
}
BENCHMARK(BM_EventLatency_TouchStudy)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace touchtrack
