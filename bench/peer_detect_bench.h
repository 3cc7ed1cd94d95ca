// Shared by the peer detection benchmarks (touchtrack_peer_bench, built with
// -DTOUCHTRACK_PEERS=ON): the objects, the scenes, success scoring and the counters, so that
// every detector (ours in peer_detect_ours_bench.cpp, the peers in peer_detect_*_bench.cpp)
// runs on the same scenes in the same program.
//
// Scenes: seeds 1000, 1001, ... of testing::DetectSceneMaker (BM_DetectStudy's first
// scenes), TOUCHTRACK_PEER_SCENES of them per object (default 10). Success: ADD (ADD-S for
// the mug) of the best pose < 10 % of the model's diameter. Times are wall-clock per scene of
// the detection only; counters median_ms, success, prepare_ms and, for peers,
// time_ratio = peer median / our median on the same scenes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/detect/detect_scenes.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/point_cloud.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/detect/object_model.h"

namespace touchtrack::peer {

struct PeerObject {
  std::string name;     // "mug", "duck"
  bool is_mug = false;  // scored by ADD-S
  Mesh mesh;            // metres
  PreparedModel model;  // ours; its dense oriented samples are what the peers are given
};

// The mug or the duck, prepared once.
[[nodiscard]] const PeerObject& Object(bool mug);

// The model the peers get: our dense oriented surface samples (spacing 0.025 × diameter),
// model frame, normals unit and outward.
[[nodiscard]] const PointCloud& ModelSamples(bool mug);

struct PeerScene {
  testing::DetectScene scene;  // the frame and the truth
  // The frame unprojected (touchtrack's Unproject, organised normals towards the camera)
  // with the points within kTableCropM above the scene's true table plane, or below it,
  // removed: what the peers search (ours searches the full frame and fits its own plane).
  PointCloud above_table_camera;
};
inline constexpr float kTableCropM = 0.01F;

// TOUCHTRACK_PEER_SCENES (default 10); an unparsable or non-positive value is an error.
[[nodiscard]] std::size_t SceneCount();
// The scenes of one object, made once.
[[nodiscard]] const std::vector<PeerScene>& Scenes(bool mug);

// ADD (ADD-S for the mug) of an estimate over the model's diameter; success is < 0.1.
[[nodiscard]] double ErrorRatio(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth);
inline constexpr double kSuccessErrorRatio = 0.1;


// One detector's run over the scenes of one object.
struct PeerRun {
  std::vector<double> times_ms;  // per scene, detection only
  std::vector<double> error_ratios;  // per scene where a pose was returned (ErrorRatio)
  int n_success = 0;
  int n_found = 0;               // scenes where the detector returned any pose
  double prepare_ms = 0.0;       // model preparation (training), once

  // Counts a returned pose (TOUCHTRACK_PEER_VERBOSE=1: one line per scene on stderr).
  void AddPose(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth);
};

// Our Detector (default DetectParams) on the scenes, run once per program and cached so that
// every peer's ratio refers to the same run.
[[nodiscard]] const PeerRun& OurRun(bool mug);

[[nodiscard]] double Median(std::vector<double> values);

// Runs `run_scenes` once as the benchmark's one iteration, its manual time the median per
// scene (so bench/compare.py's medians and ratios are per-scene medians), and sets the
// counters; time_ratio (peer median / ours) when `ratio_to_ours`.
template <class RunScenes>
void RunAndReport(benchmark::State& state, bool mug, bool ratio_to_ours, RunScenes run_scenes);
void Report(benchmark::State& state, const PeerRun& run, bool mug, bool ratio_to_ours);

template <class RunScenes>
void RunAndReport(benchmark::State& state, bool mug, bool ratio_to_ours, RunScenes run_scenes) {
  (void)Scenes(mug);  // objects, our preparation and the scenes before any timing
  (void)ModelSamples(mug);
  PeerRun run;
  for (auto _ : state) {
    run = run_scenes();
    state.SetIterationTime(Median(run.times_ms) * 1e-3);
  }
  Report(state, run, mug, ratio_to_ours);
}

}  // namespace touchtrack::peer
