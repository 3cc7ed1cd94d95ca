// Peer: OpenCV contrib's rgbd module (4.6) on the same frame as unproject_bench.cpp:
// cv::rgbd::depthTo3d (points) and RgbdNormals (normals of the organised points, FALS, the
// default method, window 5). Built only where libopencv-contrib-dev is installed; never
// linked into touchtrack itself. Ratios: bench/compare.py.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include "bench_scenes.h"

namespace touchtrack {
namespace {

struct PeerInput {
  cv::Mat depth_mm;  // CV_16U, millimetres (what depthTo3d takes)
  cv::Mat camera_matrix;
};

PeerInput MakePeerInput() {
  const RgbdFrame frame = bench::TabletopFrame();
  PeerInput input;
  input.depth_mm = cv::Mat(frame.depth.height, frame.depth.width, CV_16U,
                           const_cast<std::uint16_t*>(frame.depth.pixels.data()))
                       .clone();
  const CameraIntrinsics& k = frame.intrinsics;
  input.camera_matrix = (cv::Mat_<float>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  return input;
}

void BM_PeerOpenCvDepthTo3d(benchmark::State& state) {
  const PeerInput input = MakePeerInput();
  cv::Mat points;
  for (auto _ : state) {
    cv::rgbd::depthTo3d(input.depth_mm, input.camera_matrix, points);
    benchmark::DoNotOptimize(points.data);
  }
}

void BM_PeerOpenCvDepthTo3dAndNormals(benchmark::State& state) {
  const PeerInput input = MakePeerInput();
  cv::rgbd::RgbdNormals estimator(input.depth_mm.rows, input.depth_mm.cols, CV_32F, input.camera_matrix, 5,
                                  cv::rgbd::RgbdNormals::RGBD_NORMALS_METHOD_FALS);
  estimator.initialize();
  cv::Mat points;
  cv::Mat normals;
  for (auto _ : state) {
    cv::rgbd::depthTo3d(input.depth_mm, input.camera_matrix, points);
    estimator(points, normals);
    benchmark::DoNotOptimize(normals.data);
  }
}

BENCHMARK(BM_PeerOpenCvDepthTo3d)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);
BENCHMARK(BM_PeerOpenCvDepthTo3dAndNormals)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
