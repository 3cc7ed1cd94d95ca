// Detection (detect/detector.h) on simulated 640×480 frames with the full Kinect v1 sensor
// model, and model preparation. Budgets (issue 4): median ≤ 100 ms per frame with the model
// prepared; preparation ≤ 2 s for a 30,000-point model.
//
//   touchtrack_bench --benchmark_filter=DetectFrame     per-frame time (median_ms, p90_ms counters)
//   touchtrack_bench --benchmark_filter=DetectPrepare   preparation time
//   touchtrack_bench --benchmark_filter=DetectStudy     the accuracy study: 200 scenes with the object
//                                                       and 100 without (~2 min); success and
//                                                       false-detection rates as counters
//
// The scenes are those of the detection tests (tests/detect/detect_scenes.h), other seeds.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/detect/detect_scenes.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}
double Percentile90(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[std::min(values.size() - 1, values.size() * 9 / 10)];
}

struct Objects {
  Mesh mug = MakeMug();
  Mesh duck = MakeDuck();
  PreparedModel mug_model = Prepare(mug);
  PreparedModel duck_model = Prepare(duck);
};
const Objects& SharedObjects() {
  static const Objects objects;
  return objects;
}

// A duck of about 30,000 vertices (the thesis' model had 29,000 points).
Mesh Duck30k() {
  DuckParams params;
  params.n_segments = 256;
  params.n_rings = 118;
  return MakeDuck(params);
}

void BM_DetectPrepare_Mug(benchmark::State& state) {
  const Mesh mug = MakeMug();
  for (auto _ : state) benchmark::DoNotOptimize(Prepare(mug));
  state.counters["vertices"] = static_cast<double>(mug.n_vertices());
}
BENCHMARK(BM_DetectPrepare_Mug)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_DetectPrepare_Duck30k(benchmark::State& state) {
  const Mesh duck = Duck30k();
  for (auto _ : state) benchmark::DoNotOptimize(Prepare(duck));
  state.counters["vertices"] = static_cast<double>(duck.n_vertices());
}
BENCHMARK(BM_DetectPrepare_Duck30k)->Unit(benchmark::kMillisecond)->Iterations(3);

// A point-only scan of 30,000 points with normals (no faces to rasterise: points are splatted).
void BM_DetectPrepare_Scan30k(benchmark::State& state) {
  Mesh scan = Duck30k();
  scan.faces.clear();
  scan.colors.clear();
  for (auto _ : state) benchmark::DoNotOptimize(Prepare(scan));
  state.counters["points"] = static_cast<double>(scan.n_vertices());
}
BENCHMARK(BM_DetectPrepare_Scan30k)->Unit(benchmark::kMillisecond)->Iterations(3);

// Per-frame time over 20 scenes of each object (generated before timing), one detector
// reused across frames as in the frame loop.
void DetectFrames(benchmark::State& state, bool mug) {
  const Objects& objects = SharedObjects();
  const Mesh& object = mug ? objects.mug : objects.duck;
  const Mesh& other = mug ? objects.duck : objects.mug;
  const PreparedModel& model = mug ? objects.mug_model : objects.duck_model;
  testing::DetectSceneMaker maker(object, other, mug);
  std::vector<testing::DetectScene> scenes;
  for (std::uint64_t seed = 500; seed < 520; ++seed) scenes.push_back(maker.Make(seed, {}));
  Detector detector(model, DetectParams{});
  std::vector<double> times_ms;
  int n_found = 0;
  for (auto _ : state) {
    for (const testing::DetectScene& scene : scenes) {
      const auto start = std::chrono::steady_clock::now();
      const DetectResult result = detector.Detect(scene.frame);
      times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      n_found += static_cast<int>(result.valid);
    }
  }
  state.counters["median_ms"] = Median(times_ms);
  state.counters["p90_ms"] = Percentile90(times_ms);
  state.counters["found_share"] = static_cast<double>(n_found) / static_cast<double>(times_ms.size());
}
void BM_DetectFrame_Mug(benchmark::State& state) { DetectFrames(state, true); }
void BM_DetectFrame_Duck(benchmark::State& state) { DetectFrames(state, false); }
BENCHMARK(BM_DetectFrame_Mug)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DetectFrame_Duck)->Unit(benchmark::kMillisecond)->Iterations(1);

// The accuracy study: 100 scenes of each object with it (success: the best instance within
// ADD-S (mug, rotationally symmetric but for its handle) or ADD (duck) < 10 % of the
// diameter), and 50 of each without it (a false detection: any instance above acceptance).
void BM_DetectStudy(benchmark::State& state) {
  const Objects& objects = SharedObjects();
  testing::DetectStudyOutcome mug, duck;
  for (auto _ : state) {
    mug = testing::RunDetectStudy(objects.mug, objects.duck, true, objects.mug_model, 1000, 100, 50);
    duck = testing::RunDetectStudy(objects.duck, objects.mug, false, objects.duck_model, 1000, 100, 50);
  }
  std::vector<double> with = mug.times_with_ms;
  with.insert(with.end(), duck.times_with_ms.begin(), duck.times_with_ms.end());
  std::vector<double> without = mug.times_without_ms;
  without.insert(without.end(), duck.times_without_ms.begin(), duck.times_without_ms.end());
  state.counters["success_all"] = static_cast<double>(mug.n_success + duck.n_success) / (mug.n_with + duck.n_with);
  state.counters["success_mug"] = static_cast<double>(mug.n_success) / mug.n_with;
  state.counters["success_duck"] = static_cast<double>(duck.n_success) / duck.n_with;
  state.counters["mug_by_add"] = static_cast<double>(mug.n_success_add) / mug.n_with;
  state.counters["false_all"] = static_cast<double>(mug.n_false + duck.n_false) / (mug.n_without + duck.n_without);
  state.counters["false_mug"] = static_cast<double>(mug.n_false) / mug.n_without;
  state.counters["false_duck"] = static_cast<double>(duck.n_false) / duck.n_without;
  state.counters["median_with_ms"] = Median(with);
  state.counters["p90_with_ms"] = Percentile90(with);
  state.counters["median_without_ms"] = Median(without);
}
BENCHMARK(BM_DetectStudy)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace touchtrack
