// Peer: PCL 1.13's ICP (libpcl-dev), on the tracking frames of peer_track_bench.h:
// pcl::IterativeClosestPoint<PointXYZ> (point-to-point, SVD) and
// pcl::IterativeClosestPointWithNormals<PointNormal> (point-to-plane, linear least squares;
// or the symmetric objective). Source: the template (model frame, normals outward); target:
// the crop (camera frame, our normals towards the camera); initial guess: the start pose.
// Timed: the conversion into PCL's clouds, setInputSource/Target and align() (which builds
// the target's KD-tree).
//
// Converged: hasConverged(), which PCL also sets when the iterations run out.
// Debian's FLANN (behind pcl::KdTreeFLANN) opens an OpenMP parallel region for every single
// nearest-neighbour query: most of PCL's time here, as shipped.
//
// BM_PeerTrackPcl{Point,Plane}_{Mug,Duck}: the best parameters found; TOUCHTRACK_PEER_SWEEP=1
// registers the others tried (changes from "base") as BM_PeerTrackPclSweep/<method>/<object>/<setting>.
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "peer_track_bench.h"

namespace touchtrack::peer {
namespace {

struct PclIcpParams {
  std::string name;
  bool point_to_plane = false;
  bool symmetric = false;                   // point-to-plane only: the symmetric objective
  double max_correspondence_m = 0.02;
  int max_iterations = 30;
  double transformation_epsilon = 1e-8;     // squared change of the transform (PCL's unit)
  double fitness_epsilon = 1e-8;            // relative change of the mean squared error
};

// The starting point of the sweep: 20 mm pairs, 30 iterations, tight epsilons.
PclIcpParams BaseParams(bool point_to_plane) {
  PclIcpParams params;
  params.name = "base";
  params.point_to_plane = point_to_plane;
  return params;
}

// Chosen on the sweep (20 frames per object; success first, then the errors): point-to-point
// converges slowly and gains from 60 iterations; point-to-plane is best with the symmetric
// objective.
PclIcpParams BestParams(bool point_to_plane) {
  PclIcpParams params = BaseParams(point_to_plane);
  params.name = "best";
  if (point_to_plane) {
    params.symmetric = true;
  } else {
    params.max_iterations = 60;
  }
  return params;
}

std::vector<PclIcpParams> SweepParams(bool point_to_plane) {
  std::vector<PclIcpParams> sweep;
  const auto add = [&](std::string name, auto change) {
    PclIcpParams p = BaseParams(point_to_plane);
    p.name = std::move(name);
    change(p);
    sweep.push_back(p);
  };
  add("base", [](PclIcpParams&) {});
  add("dist10mm", [](PclIcpParams& p) { p.max_correspondence_m = 0.01; });
  add("dist15mm", [](PclIcpParams& p) { p.max_correspondence_m = 0.015; });
  add("dist30mm", [](PclIcpParams& p) { p.max_correspondence_m = 0.03; });
  add("dist50mm", [](PclIcpParams& p) { p.max_correspondence_m = 0.05; });
  add("iter10", [](PclIcpParams& p) { p.max_iterations = 10; });
  add("iter15", [](PclIcpParams& p) { p.max_iterations = 15; });
  add("iter60", [](PclIcpParams& p) { p.max_iterations = 60; });
  add("iter100", [](PclIcpParams& p) { p.max_iterations = 100; });
  add("eps1e-6", [](PclIcpParams& p) {
    p.transformation_epsilon = 1e-6;
    p.fitness_epsilon = 1e-6;
  });
  if (point_to_plane) add("symmetric", [](PclIcpParams& p) { p.symmetric = true; });
  return sweep;
}

template <class Icp>
void Configure(Icp& icp, const PclIcpParams& params) {
  icp.setMaxCorrespondenceDistance(params.max_correspondence_m);
  icp.setMaximumIterations(params.max_iterations);
  icp.setTransformationEpsilon(params.transformation_epsilon);
  icp.setEuclideanFitnessEpsilon(params.fitness_epsilon);
}

Pose ToPose(const Eigen::Matrix4f& m) {
  Pose pose = Pose::Identity();
  pose.matrix() = m;
  return pose;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToXyz(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  out->reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud.points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

pcl::PointCloud<pcl::PointNormal>::Ptr ToPointNormal(const PointCloud& cloud) {
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  out->reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    const Eigen::Vector3f& n = cloud.normals[i];
    out->push_back(pcl::PointNormal(p.x(), p.y(), p.z(), n.x(), n.y(), n.z()));
  }
  return out;
}

// camera_T_model and whether PCL reports convergence.
std::pair<Pose, bool> Register(const TrackCase& c, const PclIcpParams& params) {
  const Eigen::Matrix4f guess = c.camera_T_model_start.matrix();
  if (params.point_to_plane) {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    Configure(icp, params);
    icp.setUseSymmetricObjective(params.symmetric);
    // Our template normals point outward, the crop's towards the camera: both away from the
    // surface on the seen side, so the same direction (PCL's default assumption).
    icp.setEnforceSameDirectionNormals(true);
    icp.setInputSource(ToPointNormal(c.template_model));
    icp.setInputTarget(ToPointNormal(c.crop_camera));
    pcl::PointCloud<pcl::PointNormal> aligned;
    icp.align(aligned, guess);
    return {ToPose(icp.getFinalTransformation()), icp.hasConverged()};
  }
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  Configure(icp, params);
  icp.setInputSource(ToXyz(c.template_model));
  icp.setInputTarget(ToXyz(c.crop_camera));
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned, guess);
  return {ToPose(icp.getFinalTransformation()), icp.hasConverged()};
}

TrackRunResult RunPcl(bool mug, const PclIcpParams& params) {
  TrackRunResult run;
  for (const TrackCase& c : TrackCases(mug)) {
    if (c.crop_camera.size() < 3) {  // PCL refuses an empty target; count as the start pose
      run.Add(mug, c, c.camera_T_model_start, false, FrameTime{});
      continue;
    }
    FrameTime time;
    const auto [camera_T_model, converged] = Timed(time, [&] { return Register(c, params); });
    run.Add(mug, c, camera_T_model, converged, time);
  }
  return run;
}

void BM_PeerTrackPclPoint_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, true, [] { return RunPcl(true, BestParams(false)); });
}
void BM_PeerTrackPclPoint_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, true, [] { return RunPcl(false, BestParams(false)); });
}
void BM_PeerTrackPclPlane_Mug(benchmark::State& state) {
  RunAndReportTrack(state, true, true, [] { return RunPcl(true, BestParams(true)); });
}
void BM_PeerTrackPclPlane_Duck(benchmark::State& state) {
  RunAndReportTrack(state, false, true, [] { return RunPcl(false, BestParams(true)); });
}
BENCHMARK(BM_PeerTrackPclPoint_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackPclPoint_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackPclPlane_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerTrackPclPlane_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

const bool kSweepRegistered = [] {
  const char* sweep = std::getenv("TOUCHTRACK_PEER_SWEEP");
  if (sweep == nullptr || std::string(sweep) != "1") return false;
  for (const bool point_to_plane : {false, true}) {
    for (const PclIcpParams& params : SweepParams(point_to_plane)) {
      for (const bool mug : {true, false}) {
        const std::string name = std::string("BM_PeerTrackPclSweep/") + (point_to_plane ? "Plane/" : "Point/") +
                                 (mug ? "Mug/" : "Duck/") + params.name;
        benchmark::RegisterBenchmark(name.c_str(), [params, mug](benchmark::State& state) {
          RunAndReportTrack(state, mug, true, [&] { return RunPcl(mug, params); });
        })->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace touchtrack::peer
