// Peer: PCL 1.13's pcl::recognition::ObjRecRANSAC (libpcl-dev; Papazov & Burschka 2010,
// the algorithm ours follows), on the scenes of peer_detect_bench.h, measured as Debian ships
// it (not patched). Model: our dense oriented samples (addModel, prepare_ms). Scene: the points
// above the true table with our organised normals; recognize() with success probability 0.99.
// The pose kept is the output of highest match_confidence_. Seeds: recognize() draws with
// rand() (std::srand(seed) before each scene); addModel's ICP subsample is seeded by PCL with
// time(nullptr), which cannot be set.
//
// Debian's PCL 1.13 was reported to return no object on any input (ORROctreeZProjection::build(),
// since PCL 1.10): the counters found (share of scenes with an object) and sampled_pairs (of
// the first scene, enterTestModeSampleOPP) show what it does here. recognize() prints its
// progress on stdout (PCL is built so); stdout is sent to /dev/null around the call so that
// --benchmark_format=json stays parsable.
//
// BM_PeerDetectPclObjRec_{Mug,Duck}; TOUCHTRACK_PEER_SWEEP=1 registers the other settings
// tried as BM_PeerDetectPclObjRecSweep/<object>/<setting>.
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <list>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/recognition/ransac_based/obj_rec_ransac.h>

#include "peer_detect_bench.h"

namespace touchtrack::peer {
namespace {

using pcl::recognition::ObjRecRANSAC;

struct OrrParams {
  std::string name;
  float pair_width_ratio = 0.4F;  // × diameter
  float voxel_m = 0.004F;
  double success_probability = 0.99;
  unsigned seed = 1;
};

OrrParams BestParams() {
  OrrParams params;
  params.name = "best";
  return params;
}

std::vector<OrrParams> SweepParams() {
  std::vector<OrrParams> sweep;
  const auto add = [&](std::string name, float pair_width_ratio, float voxel_m) {
    OrrParams p = BestParams();
    p.name = std::move(name);
    p.pair_width_ratio = pair_width_ratio;
    p.voxel_m = voxel_m;
    sweep.push_back(p);
  };
  add("width0.25_voxel4mm", 0.25F, 0.004F);
  add("width0.6_voxel4mm", 0.6F, 0.004F);
  add("width0.4_voxel2.5mm", 0.4F, 0.0025F);
  add("width0.4_voxel6mm", 0.4F, 0.006F);
  return sweep;
}

void ToPcl(const PointCloud& cloud, pcl::PointCloud<pcl::PointXYZ>& points, pcl::PointCloud<pcl::Normal>& normals) {
  points.clear();
  normals.clear();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    points.push_back(pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()));
    normals.push_back(pcl::Normal(cloud.normals[i].x(), cloud.normals[i].y(), cloud.normals[i].z()));
  }
}

Pose ToPose(const float (&rigid_transform)[12]) {
  Pose pose = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = rigid_transform[3 * r + c];
    pose.translation()[r] = rigid_transform[9 + r];
  }
  return pose;
}

struct OrrRun {
  PeerRun run;
  double first_scene_sampled_pairs = 0.0;
};

// Runs `call` with file descriptor 1 on /dev/null (PCL's recognize() prints to it).
template <class Call>
void WithoutStdout(Call call) {
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  const int null_fd = ::open("/dev/null", O_WRONLY);
  if (saved < 0 || null_fd < 0) {
    call();
    return;
  }
  ::dup2(null_fd, STDOUT_FILENO);
  ::close(null_fd);
  call();
  std::fflush(stdout);
  ::dup2(saved, STDOUT_FILENO);
  ::close(saved);
}

OrrRun RunOrr(bool mug, const OrrParams& params) {
  OrrRun out;
  PeerRun& run = out.run;
  pcl::PointCloud<pcl::PointXYZ> model_points;
  pcl::PointCloud<pcl::Normal> model_normals;
  ToPcl(ModelSamples(mug), model_points, model_normals);
  const auto prepare_start = std::chrono::steady_clock::now();
  ObjRecRANSAC recogniser(params.pair_width_ratio * Object(mug).model.diameter_m, params.voxel_m);
  WithoutStdout([&] { recogniser.addModel(model_points, model_normals, Object(mug).name); });
  run.prepare_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start).count();
  pcl::PointCloud<pcl::PointXYZ> scene_points;
  pcl::PointCloud<pcl::Normal> scene_normals;
  for (const PeerScene& scene : Scenes(mug)) {
    ToPcl(scene.above_table_camera, scene_points, scene_normals);
    std::list<ObjRecRANSAC::Output> found;
    std::srand(params.seed);
    const auto start = std::chrono::steady_clock::now();
    WithoutStdout([&] { recogniser.recognize(scene_points, scene_normals, found, params.success_probability); });
    run.times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    const ObjRecRANSAC::Output* best = nullptr;
    for (const ObjRecRANSAC::Output& output : found) {
      if (best == nullptr || output.match_confidence_ > best->match_confidence_) best = &output;
    }
    if (best != nullptr) run.AddPose(mug, ToPose(best->rigid_transform_), scene.scene.camera_T_model);
    if (best != nullptr && std::getenv("TOUCHTRACK_PEER_VERBOSE") != nullptr) {
      const Pose pose = ToPose(best->rigid_transform_);
      Pose transposed = pose;
      transposed.linear() = pose.linear().transpose();
      std::fprintf(stderr, "  orr: %zu outputs, best confidence %.3f; error as inverse %.3f, rotation transposed %.3f\n",
                   found.size(), static_cast<double>(best->match_confidence_),
                   ErrorRatio(mug, pose.inverse(), scene.scene.camera_T_model),
                   ErrorRatio(mug, transposed, scene.scene.camera_T_model));
    }
  }
  // Where recognition stops: the oriented point pairs it samples from the first scene.
  if (!Scenes(mug).empty()) {
    ToPcl(Scenes(mug).front().above_table_camera, scene_points, scene_normals);
    std::list<ObjRecRANSAC::Output> found;
    std::srand(params.seed);
    recogniser.enterTestModeSampleOPP();
    WithoutStdout([&] { recogniser.recognize(scene_points, scene_normals, found, params.success_probability); });
    out.first_scene_sampled_pairs = static_cast<double>(recogniser.getSampledOrientedPointPairs().size());
    recogniser.leaveTestMode();
  }
  return out;
}

void RunBenchmark(benchmark::State& state, bool mug, const OrrParams& params) {
  OrrRun out;
  RunAndReport(state, mug, true, [&] {
    out = RunOrr(mug, params);
    return out.run;
  });
  state.counters["sampled_pairs"] = out.first_scene_sampled_pairs;
}

void BM_PeerDetectPclObjRec_Mug(benchmark::State& state) { RunBenchmark(state, true, BestParams()); }
void BM_PeerDetectPclObjRec_Duck(benchmark::State& state) { RunBenchmark(state, false, BestParams()); }
BENCHMARK(BM_PeerDetectPclObjRec_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerDetectPclObjRec_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

const bool kSweepRegistered = [] {
  const char* sweep = std::getenv("TOUCHTRACK_PEER_SWEEP");
  if (sweep == nullptr || std::string(sweep) != "1") return false;
  for (const OrrParams& params : SweepParams()) {
    for (const bool mug : {true, false}) {
      const std::string name = std::string("BM_PeerDetectPclObjRecSweep/") + (mug ? "Mug/" : "Duck/") + params.name;
      benchmark::RegisterBenchmark(name.c_str(), [params, mug](benchmark::State& state) {
        RunBenchmark(state, mug, params);
      })->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace touchtrack::peer
