// Peer: Open3D 0.16's RegistrationICP (libopen3d-dev), on the tracking frames of
// peer_track_bench.h, with TransformationEstimationPointToPlane and PointToPoint. Source:
// the template (model frame, normals outward); target: the crop (camera frame, our normals
// towards the camera, which point-to-plane needs on the target); init: the start pose.
// Timed: the conversion into Open3D's clouds (double) and RegistrationICP (which builds the
// target's KD-tree). Converged: a non-zero fitness (Open3D reports no convergence flag).
// Its correspondence search is OpenMP parallel; taskset -c 1 leaves it one thread.
//
// BM_PeerTrackOpen3d{Plane,Point}_{Mug,Duck}: the best parameters found;
// TOUCHTRACK_PEER_SWEEP=1 registers the others tried (changes from "base") as
// BM_PeerTrackOpen3dSweep/<method>/<object>/<setting>.
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/RobustKernel.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include "peer_track_bench.h"

namespace touchtrack::peer {
namespace {

namespace reg = open3d::pipelines::registration;

struct Open3dIcpParams {
  std::string name;
  bool point_to_plane = true;
  double max_correspondence_m = 0.02;
  int max_iterations = 30;
  double relative_fitness = 1e-6;
  double relative_rmse = 1e-6;
  double tukey_m = 0.0;  // point-to-plane only: a Tukey robust kernel of this width (0: none)
};

// The starting point of the sweep: 20 mm pairs, 30 iterations, Open3D's default criteria.
Open3dIcpParams BaseParams(bool point_to_plane) {
  Open3dIcpParams params;
  params.name = "base";
  params.point_to_plane = point_to_plane;
  return params;
}

// Chosen on the sweep (20 frames per object; success first, then the errors): point-to-plane
// with a 5 mm Tukey kernel; point-to-point with 60 iterations (it converges slowly).
Open3dIcpParams BestParams(bool point_to_plane) {
  Open3dIcpParams params = BaseParams(point_to_plane);
  params.name = "best";
  if (point_to_plane) {
    params.tukey_m = 0.005;
  } else {
    params.max_iterations = 60;
  }
  return params;
}

std::vector<Open3dIcpParams> SweepParams(bool point_to_plane) {
  std::vector<Open3dIcpParams> sweep;
  const auto add = [&](std::string name, auto change) {
    Open3dIcpParams p = BaseParams(point_to_plane);
    p.name = std::move(name);
    change(p);
    sweep.push_back(p);
  };
  add("base", [](Open3dIcpParams&) {});
  add("dist10mm", [](Open3dIcpParams& p) { p.max_correspondence_m = 0.01; });
  add("dist15mm", [](Open3dIcpParams& p) { p.max_correspondence_m = 0.015; });
  add("dist30mm", [](Open3dIcpParams& p) { p.max_correspondence_m = 0.03; });
  add("dist50mm", [](Open3dIcpParams& p) { p.max_correspondence_m = 0.05; });
  add("iter10", [](Open3dIcpParams& p) { p.max_iterations = 10; });
  add("iter15", [](Open3dIcpParams& p) { p.max_iterations = 15; });
  add("iter60", [](Open3dIcpParams& p) { p.max_iterations = 60; });
  add("iter100", [](Open3dIcpParams& p) { p.max_iterations = 100; });
  add("eps1e-4", [](Open3dIcpParams& p) {
    p.relative_fitness = 1e-4;
    p.relative_rmse = 1e-4;
  });
  if (point_to_plane) {
    add("tukey5mm", [](Open3dIcpParams& p) { p.tukey_m = 0.005; });
    add("tukey10mm", [](Open3dIcpParams& p) { p.tukey_m = 0.010; });
    add("tukey5mm_iter10", [](Open3dIcpParams& p) {
      p.tukey_m = 0.005;
      p.max_iterations = 10;
    });
  }
  return sweep;
}

std::shared_ptr<open3d::geometry::PointCloud> ToOpen3d(const PointCloud& cloud, bool with_normals) {
  auto out = std::make_shared<open3d::geometry::PointCloud>();
  out->points_.reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud.points) out->points_.push_back(p.cast<double>());
  if (with_normals) {
    out->normals_.reserve(cloud.size());
    for (const Eigen::Vector3f& n : cloud.normals) out->normals_.push_back(n.cast<double>());
  }
  return out;
}

Pose ToPose(const Eigen::Matrix4d& m) {
  Pose pose = Pose::Identity();
  pose.matrix() = m.cast<float>();
  return pose;
}

reg::RegistrationResult Register(const TrackCase& c, const Open3dIcpParams& params) {
  const auto source = ToOpen3d(c.template_model, params.point_to_plane);
  const auto target = ToOpen3d(c.crop_camera, params.point_to_plane);
  const Eigen::Matrix4d init = c.camera_T_model_start.matrix().cast<double>();
  const reg::ICPConvergenceCriteria criteria(params.relative_fitness, params.relative_rmse, params.max_iterations);
  if (!params.point_to_plane) {
    return reg::RegistrationICP(*source, *target, params.max_correspondence_m, init,
                                reg::TransformationEstimationPointToPoint(false), criteria);
  }
  if (params.tukey_m > 0.0) {
    return reg::RegistrationICP(*source, *target, params.max_correspondence_m, init,
                                reg::TransformationEstimationPointToPlane(std::make_shared<reg::TukeyLoss>(params.tukey_m)),
                                criteria);
  }
  return reg::RegistrationICP(*source, *target, params.max_correspondence_m, init,
                              reg::TransformationEstimationPointToPlane(), criteria);
}

TrackRunResult RunOpen3d(bool mug, const Open3dIcpParams& params) {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  TrackRunResult run;
  for (const TrackCase& c : TrackCases(mug)) {
    FrameTime time;
    const reg::RegistrationResult result = Timed(time, [&] { return Register(c, params); });
    run.Add(mug, c, ToPose(result.transformation_), result.fitness_ > 0.0, time);
  }
  return run;
}

void BM_PeerTrackOpen3dPlane_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, true, [] { return RunOpen3d(true, BestParams(true)); });
}
void BM_PeerTrackOpen3dPlane_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, true, [] { return RunOpen3d(false, BestParams(true)); });
}
void BM_PeerTrackOpen3dPoint_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, true, [] { return RunOpen3d(true, BestParams(false)); });
}
void BM_PeerTrackOpen3dPoint_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, true, [] { return RunOpen3d(false, BestParams(false)); });
}
BENCHMARK(BM_PeerTrackOpen3dPlane_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOpen3dPlane_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOpen3dPoint_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackOpen3dPoint_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

const bool kSweepRegistered = [] {
  const char* sweep = std::getenv("TOUCHTRACK_PEER_SWEEP");
  if (sweep == nullptr || std::string(sweep) != "1") return false;
  for (const bool point_to_plane : {true, false}) {
    for (const Open3dIcpParams& params : SweepParams(point_to_plane)) {
      for (const bool mug : {true, false}) {
        const std::string name = std::string("BM_PeerTrackOpen3dSweep/") + (point_to_plane ? "Plane/" : "Point/") +
                                 (mug ? "Mug/" : "Duck/") + params.name;
        benchmark::RegisterBenchmark(name.c_str(), [params, mug](benchmark::State& state) {
          RunAndReportTrack(state, mug, true, [&] { return RunOpen3d(mug, params); });
        })->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace touchtrack::peer
