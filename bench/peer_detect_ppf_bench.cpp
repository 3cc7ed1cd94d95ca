// Peer: OpenCV contrib's surface_matching (cv::ppf_match_3d, Drost et al. 2010's point pair
// features with voting), libopencv-contrib-dev 4.6, on the scenes of peer_detect_bench.h.
// The model: our dense oriented samples as an N×6 CV_32F Mat (trainModel). The scene: the
// points above the true table with our organised normals (towards the camera), N×6.
// match() samples the scene on a grid of relativeSceneDistance × the scene's extent per
// axis, so that fraction is set per scene to give cells of the model's sampling step. Then
// cv::ppf_match_3d::ICP on the best n_icp results; the pose kept is the best after ICP
// (most votes, or least ICP residual). PPF3DDetector and ICP draw no random numbers (no seed).
//
// OpenCV 4.6's PPF is slow here: trainModel is quadratic in the sampled model points and its
// hash chains grow long on a surface of revolution (mug, relative sampling 0.025: > 9 min;
// 0.05: minutes; duck 0.05: ~1 min), and match() pairs every reference with every sampled
// scene point (cells of the model's step and 1/5 of them as references: ~130 s per duck
// scene). BestParams() is the fastest setting that still votes on the object's scale.
//
// BM_PeerDetectPpf_{Mug,Duck}: BestParams(). With TOUCHTRACK_PEER_SWEEP=1 the other settings
// are registered too, BM_PeerDetectPpfSweep/<object>/<setting>.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/surface_matching.hpp>
#include <opencv2/surface_matching/ppf_helpers.hpp>

#include "peer_detect_bench.h"

namespace touchtrack::peer {
namespace {

struct PpfParams {
  std::string name;
  double relative_sampling = 0.05;    // model sampling step × diameter (0.025: trainModel ran > 9 min on the mug)
  double relative_distance = 0.05;    // pair distance quantisation × diameter
  double n_angles = 30.0;             // angle quantisation
  double scene_reference_step = 0.1;  // share of the sampled scene points used as references
  double scene_cell_ratio = 2.0;      // scene sampling cell, × the model's sampling step
  int n_icp = 5;                      // top results refined by ICP
  bool rank_by_residual = false;      // after ICP: least residual (true) or most votes (false)
};

PpfParams BestParams() {
  PpfParams params;
  params.name = "best";
  return params;
}

std::vector<PpfParams> SweepParams() {
  std::vector<PpfParams> sweep;
  const auto add = [&](std::string name, auto change) {
    PpfParams p = BestParams();
    p.name = std::move(name);
    change(p);
    sweep.push_back(p);
  };
  add("samp0.035", [](PpfParams& p) { p.relative_sampling = 0.035; });
  add("cell1_ref0.2", [](PpfParams& p) {  // OpenCV's default reference share; cells of the model's step
    p.scene_cell_ratio = 1.0;
    p.scene_reference_step = 0.2;
  });
  add("ref0.2", [](PpfParams& p) { p.scene_reference_step = 0.2; });
  add("icp1", [](PpfParams& p) { p.n_icp = 1; });
  add("icp10_residual", [](PpfParams& p) {
    p.n_icp = 10;
    p.rank_by_residual = true;
  });
  add("residual", [](PpfParams& p) { p.rank_by_residual = true; });
  return sweep;
}

cv::Mat ToMat(const PointCloud& cloud) {
  cv::Mat mat(static_cast<int>(cloud.size()), 6, CV_32F);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto* row = mat.ptr<float>(static_cast<int>(i));
    for (int k = 0; k < 3; ++k) {
      row[k] = cloud.points[i][k];
      row[3 + k] = cloud.normals[i][k];
    }
  }
  return mat;
}

Pose ToPose(const cv::Matx44d& m) {
  Pose pose = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = static_cast<float>(m(r, c));
    pose.translation()[r] = static_cast<float>(m(r, 3));
  }
  return pose;
}

// Largest extent of the scene along an axis (what match() divides into cells).
float MaxExtentM(const PointCloud& cloud) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9F);
  Eigen::Vector3f hi = -lo;
  for (const Eigen::Vector3f& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).maxCoeff();
}

PeerRun RunPpf(bool mug, const PpfParams& params) {
  PeerRun run;
  const cv::Mat model = ToMat(ModelSamples(mug));
  if (std::getenv("TOUCHTRACK_PEER_VERBOSE") != nullptr) {
    cv::Vec2f ranges[3];
    for (int k = 0; k < 3; ++k) {
      double lo = 0.0;
      double hi = 0.0;
      cv::minMaxLoc(model.col(k), &lo, &hi);
      ranges[k] = cv::Vec2f(static_cast<float>(lo), static_cast<float>(hi));
    }
    cv::Vec2f& x_range = ranges[0];
    cv::Vec2f& y_range = ranges[1];
    cv::Vec2f& z_range = ranges[2];
    const cv::Mat sampled = cv::ppf_match_3d::samplePCByQuantization(model, x_range, y_range, z_range,
                                                                      static_cast<float>(params.relative_sampling));
    std::fprintf(stderr, "ppf %s: model %d points, %d after sampling\n", params.name.c_str(), model.rows, sampled.rows);
  }
  const auto prepare_start = std::chrono::steady_clock::now();
  cv::ppf_match_3d::PPF3DDetector detector(params.relative_sampling, params.relative_distance, params.n_angles);
  detector.trainModel(model);
  run.prepare_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start).count();
  const double model_step_m = params.relative_sampling * Object(mug).model.diameter_m;
  cv::ppf_match_3d::ICP icp(100, 0.005F, 2.5F, 8);
  for (const PeerScene& scene : Scenes(mug)) {
    const cv::Mat scene_mat = ToMat(scene.above_table_camera);
    const double cell_ratio = params.scene_cell_ratio * model_step_m / MaxExtentM(scene.above_table_camera);
    const auto start = std::chrono::steady_clock::now();
    std::vector<cv::ppf_match_3d::Pose3DPtr> results;
    detector.match(scene_mat, results, params.scene_reference_step, cell_ratio);
    std::vector<cv::ppf_match_3d::Pose3DPtr> top(results.begin(),
                                                 results.begin() + std::min<std::ptrdiff_t>(params.n_icp, std::ssize(results)));
    const bool verbose = std::getenv("TOUCHTRACK_PEER_VERBOSE") != nullptr;
    if (verbose && !top.empty()) {
      std::fprintf(stderr, "  ppf: %zu results, before ICP the first's error %.3f (%zu votes)\n", results.size(),
                   ErrorRatio(mug, ToPose(top.front()->pose), scene.scene.camera_T_model), top.front()->numVotes);
    }
    if (!top.empty()) icp.registerModelToScene(model, scene_mat, top);
    const cv::ppf_match_3d::Pose3DPtr* best = nullptr;
    for (const cv::ppf_match_3d::Pose3DPtr& pose : top) {
      if (best == nullptr || (params.rank_by_residual ? pose->residual < (*best)->residual : pose->numVotes > (*best)->numVotes)) {
        best = &pose;
      }
    }
    run.times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (best != nullptr) run.AddPose(mug, ToPose((*best)->pose), scene.scene.camera_T_model);
  }
  return run;
}

void BM_PeerDetectPpf_Mug(benchmark::State& state) {
  RunAndReport(state, true, true, [] { return RunPpf(true, BestParams()); });
}
void BM_PeerDetectPpf_Duck(benchmark::State& state) {
  RunAndReport(state, false, true, [] { return RunPpf(false, BestParams()); });
}
BENCHMARK(BM_PeerDetectPpf_Mug)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
BENCHMARK(BM_PeerDetectPpf_Duck)->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();

const bool kSweepRegistered = [] {
  const char* sweep = std::getenv("TOUCHTRACK_PEER_SWEEP");
  if (sweep == nullptr || std::string(sweep) != "1") return false;
  for (const PpfParams& params : SweepParams()) {
    for (const bool mug : {true, false}) {
      const std::string name = std::string("BM_PeerDetectPpfSweep/") + (mug ? "Mug/" : "Duck/") + params.name;
      benchmark::RegisterBenchmark(name.c_str(), [params, mug](benchmark::State& state) {
        RunAndReport(state, mug, true, [&] { return RunPpf(mug, params); });
      })->Unit(benchmark::kMillisecond)->Iterations(1)->UseManualTime();
    }
  }
  return true;
}();

}  // namespace
}  // namespace touchtrack::peer
