// Peer: Open3D 0.16 (libopen3d-dev) global registration, RANSAC over FPFH feature matches
// (RegistrationRANSACBasedOnFeatureMatching) then point-to-plane ICP, on the scenes of
// peer_detect_bench.h — Open3D's documented global-registration pipeline.
//
// Model: our dense oriented samples, voxel-downsampled (normals averaged, renormalised), FPFH
// (prepare_ms). Scene: the points above the true table, voxel-downsampled, normals by
// EstimateNormals (hybrid radius 2 × voxel) oriented towards the camera, FPFH (radius
// 5 × voxel); RANSAC (ransac_n 3, correspondences within 1.5 × voxel, edge-length 0.9 and
// distance checkers, RANSACConvergenceCriteria(max_iterations, 0.999)); ICP point-to-plane
// within icp_distance × voxel. All of that is timed. Open3D's RANSAC draws from its global
// generator, seeded with utility::random::Seed(seed) before each scene; its loop is OpenMP
// parallel (taskset -c 1 leaves one thread, which makes it deterministic).
//
// BM_PeerDetectOpen3dFpfh_{Mug,Duck}: the best parameters found; TOUCHTRACK_PEER_SWEEP=1
// registers the others tried as BM_PeerDetectOpen3dFpfhSweep/<object>/<setting>.
#include <chrono>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>
#include <open3d/utility/Random.h>

#include "peer_detect_bench.h"

namespace touchtrack::peer {
namespace {

namespace reg = open3d::pipelines::registration;

struct Open3dParams {
  std::string name;
  double voxel_m = 0.007;  // of the settings tried (3, 4, 5, 7, 10 mm), 7 mm found most (20 + 20 scenes)
  double normal_radius_voxels = 2.0;
  double feature_radius_voxels = 5.0;
  double match_distance_voxels = 1.5;
  bool mutual_filter = false;
  int max_iterations = 100000;
  double confidence = 0.999;
  double icp_distance_voxels = 1.0;
  int seed = 1;
};

Open3dParams BestParams() {
  Open3dParams params;
  params.name = "best";
  return params;
}

std::vector<Open3dParams> SweepParams() {
  std::vector<Open3dParams> sweep;
  const auto add = [&](std::string name, auto change) {
    Open3dParams p = BestParams();
    p.name = std::move(name);
    change(p);
    sweep.push_back(p);
  };
  add("voxel3mm", [](Open3dParams& p) { p.voxel_m = 0.003; });
  add("voxel4mm", [](Open3dParams& p) { p.voxel_m = 0.004; });
  add("voxel5mm", [](Open3dParams& p) { p.voxel_m = 0.005; });
  add("voxel10mm", [](Open3dParams& p) { p.voxel_m = 0.010; });
  add("mutual", [](Open3dParams& p) { p.mutual_filter = true; });
  add("iter1M", [](Open3dParams& p) { p.max_iterations = 1000000; });
  add("feature3", [](Open3dParams& p) { p.feature_radius_voxels = 3.0; });
  add("feature8", [](Open3dParams& p) { p.feature_radius_voxels = 8.0; });
  // (mutual, iter1M, feature3 and feature8 were measured at 5 mm voxels.)
  return sweep;
}

std::shared_ptr<open3d::geometry::PointCloud> ToOpen3d(const PointCloud& cloud, bool with_normals) {
  auto out = std::make_shared<open3d::geometry::PointCloud>();
  out->points_.reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud.points) out->points_.push_back(p.cast<double>());
  if (with_normals) {
    for (const Eigen::Vector3f& n : cloud.normals) out->normals_.push_back(n.cast<double>());
  }
  return out;
}

struct PreparedSource {
  std::shared_ptr<open3d::geometry::PointCloud> cloud;
  std::shared_ptr<reg::Feature> features;
};

PreparedSource PrepareModel(bool mug, const Open3dParams& params) {
  PreparedSource source;
  source.cloud = ToOpen3d(ModelSamples(mug), true)->VoxelDownSample(params.voxel_m);
  source.cloud->NormalizeNormals();
  source.features = reg::ComputeFPFHFeature(
      *source.cloud, open3d::geometry::KDTreeSearchParamHybrid(params.feature_radius_voxels * params.voxel_m, 100));
  return source;
}

Pose ToPose(const Eigen::Matrix4d& m) {
  Pose pose = Pose::Identity();
  pose.matrix() = m.cast<float>();
  return pose;
}

// camera_T_model of the best registration, or nullopt when RANSAC found no correspondence set.
std::optional<Pose> Register(const PreparedSource& source, const PointCloud& scene_camera, const Open3dParams& params) {
  const double voxel = params.voxel_m;
  auto target = ToOpen3d(scene_camera, false)->VoxelDownSample(voxel);
  target->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(params.normal_radius_voxels * voxel, 30));
  target->OrientNormalsTowardsCameraLocation(Eigen::Vector3d::Zero());
  const auto target_features =
      reg::ComputeFPFHFeature(*target, open3d::geometry::KDTreeSearchParamHybrid(params.feature_radius_voxels * voxel, 100));
  const double match_distance = params.match_distance_voxels * voxel;
  const reg::CorrespondenceCheckerBasedOnEdgeLength edge_check(0.9);
  const reg::CorrespondenceCheckerBasedOnDistance distance_check(match_distance);
  open3d::utility::random::Seed(params.seed);
  const reg::RegistrationResult coarse = reg::RegistrationRANSACBasedOnFeatureMatching(
      *source.cloud, *target, *source.features, *target_features, params.mutual_filter, match_distance,
      reg::TransformationEstimationPointToPoint(false), 3, {edge_check, distance_check},
      reg::RANSACConvergenceCriteria(params.max_iterations, params.confidence));
  if (coarse.correspondence_set_.empty()) return std::nullopt;
  const reg::RegistrationResult fine =
      reg::RegistrationICP(*source.cloud, *target, params.icp_distance_voxels * voxel, coarse.transformation_,
                           reg::TransformationEstimationPointToPlane());
  return ToPose(fine.fitness_ > 0.0 ? fine.transformation_ : coarse.transformation_);
}

PeerRun RunOpen3d(bool mug, const Open3dParams& params) {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  PeerRun run;
  const auto prepare_start = std::chrono::steady_clock::now();
  const PreparedSource source = PrepareModel(mug, params);
  run.prepare_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start).count();
  for (const PeerScene& scene : Scenes(mug)) {
    const auto start = std::chrono::steady_clock::now();
    const std::optional<Pose> camera_T_model = Register(source, scene.above_table_camera, params);
    run.times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (camera_T_model) run.AddPose(mug, *camera_T_model, scene.scene.camera_T_model);
  }
  return run;
}

void BM_PeerDetectOpen3dFpfh_Mug(benchmark::State& state) {
  RunAndReport(state, true, true, [] { return RunOpen3d(true, BestParams()); });
}
void BM_PeerDetectOpen3dFpfh_Duck(benchmark::State& state) {
  RunAndReport(state, false, true, [] { return RunOpen3d(false, BestParams()); });
}
BENCHMARK(BM_PeerDetectOpen3dFpfh_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerDetectOpen3dFpfh_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

const bool kSweepRegistered = [] {
  const char* sweep = std::getenv("TOUCHTRACK_PEER_SWEEP");
  if (sweep == nullptr || std::string(sweep) != "1") return false;
  for (const Open3dParams& params : SweepParams()) {
    for (const bool mug : {true, false}) {
      const std::string name = std::string("BM_PeerDetectOpen3dFpfhSweep/") + (mug ? "Mug/" : "Duck/") + params.name;
      benchmark::RegisterBenchmark(name.c_str(), [params, mug](benchmark::State& state) {
        RunAndReport(state, mug, true, [&] { return RunOpen3d(mug, params); });
      })->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace touchtrack::peer
