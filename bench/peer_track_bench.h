// Shared by the peer tracking benchmarks (touchtrack_peer_bench, built with
// -DTOUCHTRACK_PEERS=ON): ICP from the same start, on the same crop and the same template,
// for ours (peer_track_ours_bench.cpp) and the peers' ICPs (peer_track_*_bench.cpp).
//
// Frames: the mug and the duck on the thesis' track (TrackStudyScenario, one lap, first
// orientation, counter-clockwise), the full Kinect v1 sensor model; TOUCHTRACK_PEER_FRAMES
// frames per object (default 60) spread evenly over the lap (0.6–1.2 m away, every side).
// Per frame: the start is the previous frame's true pose moved by a seeded perturbation
// (its centre by 5–10 mm in a random direction, turned 2–5° about a random axis through it);
// the crop is the frame's points (touchtrack's Unproject, normals towards the camera) inside
// the model's bounding box at the start, grown by 20 mm (the thesis' crop); the template is
// the dense samples of the prepared view nearest the camera's direction at the start (what
// our tracker uses), with their normals. Ours gets the depth image itself (projective
// association); the peers get the crop. The crop is made before timing and not counted.
//
// Errors against the true pose of the frame: translation of the model's bounding-box centre
// (mm), rotation angle (deg). Success: ≤ 5 mm and ≤ 5°. Counters per method: median_ms,
// p95_ms (wall clock), cpu_median_ms (process CPU time), t_median_mm, t_p95_mm, r_median_deg,
// r_p95_deg, success, converged (the method's own flag), and for peers time_ratio = peer
// median / our median on the same frames (cpu_time_ratio: of the CPU times).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <ctime>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "touchtrack/core/point_cloud.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack::peer {

struct TrackCase {
  int frame_index = 0;
  RgbdFrame frame;                      // the simulated frame (full sensor model)
  Pose camera_T_model_truth = Pose::Identity();
  Pose camera_T_model_start = Pose::Identity();   // the previous frame's truth, perturbed
  PointCloud crop_camera;               // points (and normals) in the grown box at the start
  std::vector<std::uint32_t> template_subset;  // indices into the prepared model's dense samples
  PointCloud template_model;            // those samples and their normals (model frame)
  double crop_ms = 0.0;                 // Unproject + box test (CPU time): shared preprocessing, not timed
};

inline constexpr float kCropToleranceM = 0.02F;
inline constexpr double kSuccessTranslationMm = 5.0;
inline constexpr double kSuccessRotationDeg = 5.0;

// TOUCHTRACK_PEER_FRAMES (default 60); an unparsable or non-positive value is an error.
[[nodiscard]] std::size_t TrackFrameCount();
// The frames of one object, simulated once.
[[nodiscard]] const std::vector<TrackCase>& TrackCases(bool mug);

// Errors of an estimate against a case's truth.
[[nodiscard]] double TranslationErrorMm(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth);
[[nodiscard]] double RotationErrorDeg(const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth);

// Wall-clock and process CPU time of one registration. The CPU time (all threads: Open3D's
// OpenMP ones too) is what the method costs on its core when other processes share it.
struct FrameTime {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};
[[nodiscard]] inline double ProcessCpuMs() {
  std::timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}
// Runs `call`, stores its time in `time` and returns its result.
template <class Call>
auto Timed(FrameTime& time, Call call) {
  const double cpu_start_ms = ProcessCpuMs();
  const auto start = std::chrono::steady_clock::now();
  auto result = call();
  time.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  time.cpu_ms = ProcessCpuMs() - cpu_start_ms;
  return result;
}

// One method's run over the frames of one object.
struct TrackRunResult {
  std::vector<double> times_ms;              // per frame, the registration only (wall clock)
  std::vector<double> cpu_times_ms;          // the same, process CPU time
  std::vector<double> translation_errors_mm;
  std::vector<double> rotation_errors_deg;
  int n_success = 0;
  int n_converged = 0;

  // Counts one frame (TOUCHTRACK_PEER_VERBOSE=1: one line per frame on stderr; 2: and our
  // ICP iteration by iteration on the frames it fails).
  void Add(bool mug, const TrackCase& c, const Pose& camera_T_model_estimate, bool converged, const FrameTime& time);
};

// Our RunIcp (default IcpParams, as the tracker uses it) on the frames, run once per
// program and cached so that every peer's ratio refers to the same run.
[[nodiscard]] const TrackRunResult& OurTrackRun(bool mug);

// The errors of the start poses themselves (no registration): the baseline to beat.
[[nodiscard]] TrackRunResult StartRun(bool mug);

// Runs `run_frames` once as the benchmark's one iteration, its manual time the median per
// frame, and sets the counters; time_ratio (median / ours) when `ratio_to_ours`.
void ReportTrack(benchmark::State& state, const TrackRunResult& run, bool mug, bool ratio_to_ours);

template <class RunFrames>
void RunAndReportTrack(benchmark::State& state, bool mug, bool ratio_to_ours, RunFrames run_frames) {
  (void)TrackCases(mug);  // frames, crops and templates before any timing
  TrackRunResult run;
  for (auto _ : state) {
    run = run_frames();
    std::vector<double> sorted = run.times_ms;
    std::sort(sorted.begin(), sorted.end());
    state.SetIterationTime(sorted.empty() ? 0.0 : sorted[sorted.size() / 2] * 1e-3);
  }
  ReportTrack(state, run, mug, ratio_to_ours);
}

}  // namespace touchtrack::peer
