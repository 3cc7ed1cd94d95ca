// Tracking (track/tracker.h) on a simulated track-study run with the full Kinect v1 sensor
// model: the per-frame time of the default tracker once it follows the mug (object about
// 0.6-1.2 m away), detection frames and turn re-checks included in the percentiles.
// Budget (issue 5): median <= 2 ms per 640x480 frame on one core.
//
//   taskset -c 1 touchtrack_bench --benchmark_filter=Track
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "touchtrack/detect/object_model.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/track_study.h"
#include "touchtrack/track/tracker.h"

namespace touchtrack {
namespace {

double Percentile(std::vector<double> values, double share) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[std::min(values.size() - 1, static_cast<std::size_t>(share * static_cast<double>(values.size())))];
}

// 150 frames of the mug on the thesis' track, simulated before timing.
struct TrackRun {
  std::vector<RgbdFrame> frames;
  TrackRun() {
    TrackStudyParams study;
    study.n_orientations = 1;
    study.n_directions = 1;
    study.laps = 0.25F;
    const TrackStudyScenario scenario({ScenarioModel{1, "mug", MakeMug()}}, study);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, KinectSensorParams{}));
    ScenarioFrame world;
    const int n = std::min(150, scenario.scenes().front().n_frames);
    for (int i = 0; i < n; ++i) {
      scenario.Frame(0, i, world);
      frames.emplace_back();
      simulator.SimulateInto(world.objects, world.planes, i, world.timestamp_s, frames.back());
    }
  }
};

void BM_TrackFrame_Mug(benchmark::State& state) {
  static const TrackRun run;
  static const PreparedModel model = Prepare(MakeMug());
  std::vector<double> tracking_ms;
  int n_tracking = 0;
  for (auto _ : state) {
    ObjectTracker tracker(model, TrackerParams{}, IcpParams{}, DetectParams{});
    for (const RgbdFrame& frame : run.frames) {
      const TrackResult result = tracker.Update(frame, std::nullopt);
      if (!result.detected && result.state == TrackState::kTracking) {
        tracking_ms.push_back(1000.0 * result.time_s);
        ++n_tracking;
      }
    }
  }
  state.counters["median_ms"] = Percentile(tracking_ms, 0.5);
  state.counters["p90_ms"] = Percentile(tracking_ms, 0.9);
  state.counters["tracked_frames"] = n_tracking;
}
BENCHMARK(BM_TrackFrame_Mug)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace touchtrack
