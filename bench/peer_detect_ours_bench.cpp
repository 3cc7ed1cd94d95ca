// touchtrack_peer_bench: the shared objects and scenes (peer_detect_bench.h) and our
// Detector on them, BM_PeerDetectOurs_{Mug,Duck}, the reference of every peer's time_ratio.
//
//   TOUCHTRACK_PEER_SCENES=20 taskset -c 1 build/peers/bench/touchtrack_peer_bench
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "peer_detect_bench.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack::peer {
namespace {

PeerObject MakeObject(bool mug) {
  PeerObject object;
  object.name = mug ? "mug" : "duck";
  object.is_mug = mug;
  object.mesh = mug ? MakeMug() : MakeDuck();
  object.model = Prepare(object.mesh);
  return object;
}

PointCloud AboveTable(const testing::DetectScene& scene) {
  const UnprojectResult unprojected = Unproject(scene.frame);
  PointCloud above;
  const PointCloud& all = unprojected.cloud_camera;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (scene.table.SignedDistanceM(all.points[i]) <= kTableCropM) continue;
    above.points.push_back(all.points[i]);
    above.normals.push_back(all.normals[i]);
    above.pixel_index.push_back(all.pixel_index[i]);
  }
  return above;
}

std::vector<PeerScene> MakeScenes(bool mug) {
  testing::DetectSceneMaker maker(Object(mug).mesh, Object(!mug).mesh, mug);
  std::vector<PeerScene> scenes;
  const std::uint64_t n = SceneCount();
  for (std::uint64_t seed = 1000; seed < 1000 + n; ++seed) {
    PeerScene scene;
    scene.scene = maker.Make(seed, {});
    scene.above_table_camera = AboveTable(scene.scene);
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

PeerRun RunOurs(bool mug) {
  const PeerObject& object = Object(mug);
  PeerRun run;
  run.prepare_ms = object.model.prepare_time_s * 1e3;
  Detector detector(object.model, DetectParams{});
  for (const PeerScene& scene : Scenes(mug)) {
    const auto start = std::chrono::steady_clock::now();
    const DetectResult result = detector.Detect(scene.scene.frame);
    run.times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (result.valid) run.AddPose(mug, result.instances.front().camera_T_model, scene.scene.camera_T_model);
  }
  return run;
}

void BM_PeerDetectOurs_Mug(benchmark::State& state) {
  RunAndReport(state, true, false, [] { return OurRun(true); });
}
void BM_PeerDetectOurs_Duck(benchmark::State& state) {
  RunAndReport(state, false, false, [] { return OurRun(false); });
}
BENCHMARK(BM_PeerDetectOurs_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerDetectOurs_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

}  // namespace

const PeerObject& Object(bool mug) {
  static const PeerObject mug_object = MakeObject(true);
  static const PeerObject duck_object = MakeObject(false);
  return mug ? mug_object : duck_object;
}

const PointCloud& ModelSamples(bool mug) {
  const auto make = [](bool m) {
    PointCloud samples;
    samples.points = Object(m).model.points_model;
    samples.normals = Object(m).model.normals_model;
    return samples;
  };
  static const PointCloud mug_samples = make(true);
  static const PointCloud duck_samples = make(false);
  return mug ? mug_samples : duck_samples;
}

std::size_t SceneCount() {
  static const std::size_t count = [] {
    const char* text = std::getenv("TOUCHTRACK_PEER_SCENES");
    if (text == nullptr || *text == '\0') return std::size_t{10};
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end != '\0' || value <= 0 || value > 10000) {
      throw std::runtime_error(std::string("TOUCHTRACK_PEER_SCENES='") + text + "': expected a number of scenes 1..10000");
    }
    return static_cast<std::size_t>(value);
  }();
  return count;
}

const std::vector<PeerScene>& Scenes(bool mug) {
  if (mug) {
    static const std::vector<PeerScene> mug_scenes = MakeScenes(true);
    return mug_scenes;
  }
  static const std::vector<PeerScene> duck_scenes = MakeScenes(false);
  return duck_scenes;
}

double ErrorRatio(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth) {
  const PeerObject& object = Object(mug);
  const float error_m = mug ? testing::AddSError(object.mesh.vertices, camera_T_model_estimate, camera_T_model_truth)
                            : testing::AddError(object.mesh.vertices, camera_T_model_estimate, camera_T_model_truth);
  return static_cast<double>(error_m) / static_cast<double>(object.model.diameter_m);
}

void PeerRun::AddPose(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth) {
  const double error_ratio = ErrorRatio(mug, camera_T_model_estimate, camera_T_model_truth);
  error_ratios.push_back(error_ratio);
  ++n_found;
  n_success += static_cast<int>(error_ratio < kSuccessErrorRatio);
  static const bool verbose = [] {
    const char* text = std::getenv("TOUCHTRACK_PEER_VERBOSE");
    return text != nullptr && std::string(text) == "1";
  }();
  if (verbose) {
    std::fprintf(stderr, "%s scene %zu: error %.3f x diameter, %.1f ms\n", mug ? "mug" : "duck", times_ms.size() - 1,
                 error_ratio, times_ms.empty() ? 0.0 : times_ms.back());
  }
}

const PeerRun& OurRun(bool mug) {
  if (mug) {
    static const PeerRun mug_run = RunOurs(true);
    return mug_run;
  }
  static const PeerRun duck_run = RunOurs(false);
  return duck_run;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void Report(benchmark::State& state, const PeerRun& run, bool mug, bool ratio_to_ours) {
  const auto n = static_cast<double>(std::max<std::size_t>(1, run.times_ms.size()));
  const double median_ms = Median(run.times_ms);
  state.counters["scenes"] = static_cast<double>(run.times_ms.size());
  state.counters["success"] = run.n_success / n;
  state.counters["found"] = run.n_found / n;
  state.counters["median_ms"] = median_ms;
  state.counters["median_error"] = Median(run.error_ratios);  // × diameter, of the poses returned
  state.counters["prepare_ms"] = run.prepare_ms;
  if (ratio_to_ours) {
    const PeerRun& ours = OurRun(mug);
    const double our_median_ms = Median(ours.times_ms);
    state.counters["our_median_ms"] = our_median_ms;
    state.counters["our_success"] = ours.n_success / n;
    state.counters["time_ratio"] = our_median_ms > 0.0 ? median_ms / our_median_ms : 0.0;
  }
}

}  // namespace touchtrack::peer
