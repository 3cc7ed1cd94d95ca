// Unproject on a 640×480 Kinect-v1-like depth frame of a tabletop with a few boxes.
// Run pinned to one core: taskset -c 1 touchtrack_bench --benchmark_filter=Unproject

#include <benchmark/benchmark.h>

#include "bench_scenes.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/scene/unproject.h"

namespace touchtrack {
namespace {

// The frame loop's form: one result kept across frames, so its arrays are reused.
void RunUnprojectInto(benchmark::State& state, bool compute_normals) {
  const RgbdFrame frame = bench::TabletopFrame();
  UnprojectParams params;
  params.compute_normals = compute_normals;
  UnprojectResult result;
  for (auto _ : state) {
    UnprojectInto(frame, params, result);
    benchmark::DoNotOptimize(result.cloud_camera.points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points"] = static_cast<double>(result.cloud_camera.size());
}

void BM_Unproject(benchmark::State& state) { RunUnprojectInto(state, true); }
void BM_UnprojectNoNormals(benchmark::State& state) { RunUnprojectInto(state, false); }

// A fresh result every call: includes allocating and first touching ~8 MB, which costs
// whatever the allocator and the kernel's page faults cost on the machine.
void BM_UnprojectFreshResult(benchmark::State& state) {
  const RgbdFrame frame = bench::TabletopFrame();
  std::size_t n_points = 0;
  for (auto _ : state) {
    UnprojectResult result = Unproject(frame);
    n_points = result.cloud_camera.size();
    benchmark::DoNotOptimize(result.cloud_camera.points.data());
    benchmark::ClobberMemory();
  }
  state.counters["points"] = static_cast<double>(n_points);
}

BENCHMARK(BM_Unproject)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK(BM_UnprojectNoNormals)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK(BM_UnprojectFreshResult)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
