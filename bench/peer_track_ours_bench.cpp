// touchtrack_peer_bench: the shared tracking frames (peer_track_bench.h) and our ICP on
// them, BM_PeerTrackOurs_{Mug,Duck} (default IcpParams, as the tracker runs it), the
// reference of every tracking peer's time_ratio; BM_PeerTrackOursNearest_{Mug,Duck}: with 3
// nearest-neighbour iterations first (the wider basin); BM_PeerTrackStart_{Mug,Duck}: the
// errors of the start poses themselves (no registration).
//
//   TOUCHTRACK_PEER_FRAMES=60 taskset -c 1 build/peers/bench/touchtrack_peer_bench --benchmark_filter=PeerTrack
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "peer_detect_bench.h"
#include "peer_track_bench.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/track_study.h"
#include "touchtrack/track/icp.h"

namespace touchtrack::peer {
namespace {

constexpr std::uint64_t kPerturbSeed = 5;
constexpr double kPi = 3.14159265358979323846;

// The previous frame's true pose, its centre moved 5–10 mm and turned 2–5° about it.
Pose Perturbed(const Pose& camera_T_model, const Eigen::Vector3f& center_model, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal(0.0F, 1.0F);
  std::uniform_real_distribution<float> shift_m(0.005F, 0.010F);
  std::uniform_real_distribution<float> turn_deg(2.0F, 5.0F);
  const auto random_unit = [&] {
    Eigen::Vector3f v(normal(rng), normal(rng), normal(rng));
    return Eigen::Vector3f(v.normalized());
  };
  const Eigen::Vector3f shift = random_unit() * shift_m(rng);
  const float angle_rad = turn_deg(rng) * static_cast<float>(kPi / 180.0);
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(angle_rad, random_unit()).toRotationMatrix();
  Pose start = camera_T_model;
  const Eigen::Vector3f center_camera = camera_T_model * center_model;
  start.linear() = turn * camera_T_model.linear();
  start.translation() = center_camera + shift - start.linear() * center_model;
  return start;
}

void CropAndTemplate(const PreparedModel& model, TrackCase& c) {
  const double cpu_start_ms = ProcessCpuMs();
  const PointCloud cloud = Unproject(c.frame).cloud_camera;
  const Pose model_T_camera = c.camera_T_model_start.inverse();
  const Eigen::Vector3f box_min = model.box_min_model.array() - kCropToleranceM;
  const Eigen::Vector3f box_max = model.box_max_model.array() + kCropToleranceM;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f q_model = model_T_camera * cloud.points[i];
    if ((q_model.array() < box_min.array()).any() || (q_model.array() > box_max.array()).any()) continue;
    c.crop_camera.points.push_back(cloud.points[i]);
    c.crop_camera.normals.push_back(cloud.normals[i]);
    c.crop_camera.pixel_index.push_back(cloud.pixel_index[i]);
  }
  c.crop_ms = ProcessCpuMs() - cpu_start_ms;
  const Eigen::Vector3f camera_model = model_T_camera.translation();
  const std::size_t view = model.NearestView(camera_model - model.center_model);
  c.template_subset.assign(model.view_points.begin() + model.view_start[view],
                           model.view_points.begin() + model.view_start[view + 1]);
  for (const std::uint32_t i : c.template_subset) {
    c.template_model.points.push_back(model.points_model[i]);
    c.template_model.normals.push_back(model.normals_model[i]);
  }
}

std::vector<TrackCase> MakeTrackCases(bool mug) {
  const PeerObject& object = Object(mug);
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = 1.0F;
  const TrackStudyScenario scenario({ScenarioModel{1, object.name, object.mesh}}, study);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, KinectSensorParams{}));
  const int n_frames = scenario.scenes().front().n_frames;
  const auto n = static_cast<int>(TrackFrameCount());
  std::vector<TrackCase> cases;
  ScenarioFrame world;
  for (int k = 0; k < n; ++k) {
    TrackCase c;
    c.frame_index = 1 + static_cast<int>(static_cast<long>(k) * (n_frames - 2) / std::max(1, n));
    scenario.Frame(0, c.frame_index - 1, world);
    const Pose previous_truth = world.truth.front().camera_T_model;
    scenario.Frame(0, c.frame_index, world);
    c.camera_T_model_truth = world.truth.front().camera_T_model;
    simulator.SimulateInto(world.objects, world.planes, c.frame_index, world.timestamp_s, c.frame);
    c.camera_T_model_start =
        Perturbed(previous_truth, object.model.center_model, kPerturbSeed * 1000003ULL + static_cast<std::uint64_t>(c.frame_index));
    CropAndTemplate(object.model, c);
    cases.push_back(std::move(c));
  }
  return cases;
}

// TOUCHTRACK_PEER_VERBOSE: 0 (unset), 1 (a line per frame), 2 (and our ICP iteration by
// iteration on the frames it fails).
int VerboseLevel() {
  static const int level = [] {
    const char* text = std::getenv("TOUCHTRACK_PEER_VERBOSE");
    return text == nullptr ? 0 : std::atoi(text);
  }();
  return level;
}

// Where our ICP goes on a frame it fails: the errors after 1, 2, … iterations, the turn
// about the model's z axis (a mug's symmetry axis) in the error, and how well the normal
// equations constrain the pose (smallest / largest eigenvalue of JᵀWJ).
void TraceOurs(bool mug, const TrackCase& c, const IcpTemplate& icp_template, const IcpScene& scene,
               const IcpParams& params) {
  for (int k = 1; k <= params.max_iterations; ++k) {
    IcpParams limited = params;
    limited.max_iterations = k;
    const IcpResult r = RunIcp(icp_template, scene, c.camera_T_model_start, limited);
    const Eigen::Matrix3f error_model = c.camera_T_model_truth.linear().transpose() * r.camera_T_model.linear();
    const Eigen::Vector3f error_rad = LogSO3(error_model);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<float, 6, 6>> eigen(r.hessian);
    const float ratio = eigen.eigenvalues()(5) > 0.0F ? eigen.eigenvalues()(0) / eigen.eigenvalues()(5) : 0.0F;
    std::fprintf(stderr, "  iteration %d: %.2f mm, %.2f deg (about model z %.2f deg), pairs %d of %d, occluded %d, "
                 "eigenvalue ratio %.2e\n", k, TranslationErrorMm(mug, r.camera_T_model, c.camera_T_model_truth),
                 RotationErrorDeg(r.camera_T_model, c.camera_T_model_truth), static_cast<double>(error_rad.z()) * 180.0 / kPi,
                 r.n_correspondences, r.n_candidates, r.n_occluded, static_cast<double>(ratio));
  }
}

TrackRunResult RunOurs(bool mug, const IcpParams& params) {
  const PreparedModel& model = Object(mug).model;
  TrackRunResult run;
  for (const TrackCase& c : TrackCases(mug)) {
    const IcpTemplate icp_template{&model.points_model, &model.normals_model, &c.template_subset};
    const IcpScene scene{&c.frame.depth, c.frame.depth_unit_m, c.frame.intrinsics};
    FrameTime time;
    const IcpResult result = Timed(time, [&] { return RunIcp(icp_template, scene, c.camera_T_model_start, params); });
    run.Add(mug, c, result.camera_T_model, result.converged, time);
    if (VerboseLevel() >= 2 && (run.translation_errors_mm.back() > kSuccessTranslationMm ||
                                run.rotation_errors_deg.back() > kSuccessRotationDeg)) {
      TraceOurs(mug, c, icp_template, scene, params);
    }
  }
  return run;
}

double Percentile(std::vector<double> values, double share) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto i = static_cast<std::size_t>(share * static_cast<double>(values.size()));
  return values[std::min(values.size() - 1, i)];
}

void BM_PeerTrackOurs_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, false, [] { return OurTrackRun(true); });
}
void BM_PeerTrackOurs_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, false, [] { return OurTrackRun(false); });
}
// Ours with the tracker's large-motion fallback: nearest-neighbour iterations first.
IcpParams NearestParams() {
  IcpParams params;
  params.nearest_iterations = 3;
  return params;
}
void BM_PeerTrackOursNearest_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, true, [] { return RunOurs(true, NearestParams()); });
}
void BM_PeerTrackOursNearest_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, true, [] { return RunOurs(false, NearestParams()); });
}
void BM_PeerTrackStart_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, false, [] { return StartRun(true); });
}
void BM_PeerTrackStart_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, false, [] { return StartRun(false); });
}
BENCHMARK(BM_PeerTrackOurs_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOurs_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOursNearest_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOursNearest_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackStart_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackStart_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

}  // namespace

std::size_t TrackFrameCount() {
  static const std::size_t count = [] {
    const char* text = std::getenv("TOUCHTRACK_PEER_FRAMES");
    if (text == nullptr || *text == '\0') return std::size_t{60};
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end != '\0' || value <= 0 || value > 100000) {
      throw std::runtime_error(std::string("TOUCHTRACK_PEER_FRAMES='") + text + "': expected a number of frames 1..100000");
    }
    return static_cast<std::size_t>(value);
  }();
  return count;
}

const std::vector<TrackCase>& TrackCases(bool mug) {
  if (mug) {
    static const std::vector<TrackCase> mug_cases = MakeTrackCases(true);
    return mug_cases;
  }
  static const std::vector<TrackCase> duck_cases = MakeTrackCases(false);
  return duck_cases;
}

double TranslationErrorMm(bool mug, const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth) {
  const Eigen::Vector3f& center_model = Object(mug).model.center_model;
  return 1e3 * static_cast<double>((camera_T_model_estimate * center_model - camera_T_model_truth * center_model).norm());
}

double RotationErrorDeg(const Pose& camera_T_model_estimate, const Pose& camera_T_model_truth) {
  const Eigen::Matrix3d difference =
      camera_T_model_estimate.linear().cast<double>() * camera_T_model_truth.linear().cast<double>().transpose();
  const double cosine = std::clamp((difference.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(cosine) * 180.0 / kPi;
}

void TrackRunResult::Add(bool mug, const TrackCase& c, const Pose& camera_T_model_estimate, bool converged,
                         const FrameTime& time) {
  const double t_mm = TranslationErrorMm(mug, camera_T_model_estimate, c.camera_T_model_truth);
  const double r_deg = RotationErrorDeg(camera_T_model_estimate, c.camera_T_model_truth);
  times_ms.push_back(time.wall_ms);
  cpu_times_ms.push_back(time.cpu_ms);
  translation_errors_mm.push_back(t_mm);
  rotation_errors_deg.push_back(r_deg);
  n_success += static_cast<int>(t_mm <= kSuccessTranslationMm && r_deg <= kSuccessRotationDeg);
  n_converged += static_cast<int>(converged);
  if (VerboseLevel() >= 1) {
    std::fprintf(stderr, "%s frame %d: %.2f mm, %.2f deg, %.3f ms, crop %zu, template %zu%s\n", mug ? "mug" : "duck",
                 c.frame_index, t_mm, r_deg, time.wall_ms, c.crop_camera.size(), c.template_model.size(),
                 converged ? "" : " (not converged)");
  }
}

const TrackRunResult& OurTrackRun(bool mug) {
  if (mug) {
    static const TrackRunResult mug_run = RunOurs(true, IcpParams{});
    return mug_run;
  }
  static const TrackRunResult duck_run = RunOurs(false, IcpParams{});
  return duck_run;
}

TrackRunResult StartRun(bool mug) {
  TrackRunResult run;
  for (const TrackCase& c : TrackCases(mug)) run.Add(mug, c, c.camera_T_model_start, false, FrameTime{});
  return run;
}

void ReportTrack(benchmark::State& state, const TrackRunResult& run, bool mug, bool ratio_to_ours) {
  const auto n = static_cast<double>(std::max<std::size_t>(1, run.times_ms.size()));
  const double median_ms = Percentile(run.times_ms, 0.5);
  state.counters["frames"] = static_cast<double>(run.times_ms.size());
  state.counters["median_ms"] = median_ms;
  state.counters["p95_ms"] = Percentile(run.times_ms, 0.95);
  const double cpu_median_ms = Percentile(run.cpu_times_ms, 0.5);
  state.counters["cpu_median_ms"] = cpu_median_ms;
  state.counters["t_median_mm"] = Percentile(run.translation_errors_mm, 0.5);
  state.counters["t_p95_mm"] = Percentile(run.translation_errors_mm, 0.95);
  state.counters["r_median_deg"] = Percentile(run.rotation_errors_deg, 0.5);
  state.counters["r_p95_deg"] = Percentile(run.rotation_errors_deg, 0.95);
  state.counters["success"] = run.n_success / n;
  state.counters["converged"] = run.n_converged / n;
  if (ratio_to_ours) {
    const TrackRunResult& ours = OurTrackRun(mug);
    const double our_median_ms = Percentile(ours.times_ms, 0.5);
    state.counters["our_median_ms"] = our_median_ms;
    state.counters["our_success"] = ours.n_success / n;
    state.counters["time_ratio"] = our_median_ms > 0.0 ? median_ms / our_median_ms : 0.0;
    const double our_cpu_median_ms = Percentile(ours.cpu_times_ms, 0.5);
    state.counters["cpu_time_ratio"] = our_cpu_median_ms > 0.0 ? cpu_median_ms / our_cpu_median_ms : 0.0;
  } else {
    std::vector<double> crop_ms;
    for (const TrackCase& c : TrackCases(mug)) crop_ms.push_back(c.crop_ms);
    state.counters["crop_ms"] = Percentile(crop_ms, 0.5);  // shared preprocessing of the peers' input
  }
}

}  // namespace touchtrack::peer
