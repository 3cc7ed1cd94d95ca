// The renderer on the simulator's standard scene: the procedural mug 1 m in front of a
// Kinect v1 camera, standing on a table plane. Run pinned to one core:
//   taskset -c 0 touchtrack_bench --benchmark_filter=Render

#include <benchmark/benchmark.h>

#include <vector>

#include <Eigen/Geometry>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

// The view is reused across iterations, as in the simulator's frame loop.
void BM_RenderMugOnTable(benchmark::State& state) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const Mesh mug = MakeMug();
  // Camera 1 m from the mug, looking 20° down at it; the mug's +z axis is the world's up.
  Pose camera_T_model = Pose::Identity();
  camera_T_model.linear() =
      Eigen::AngleAxisf(0.5F * 3.14159265F + 0.35F, Eigen::Vector3f::UnitX()).toRotationMatrix();
  camera_T_model.translation() = Eigen::Vector3f(0.0F, 0.05F, 1.0F);
  SceneObject object;
  object.mesh = &mug;
  object.camera_T_model = camera_T_model;
  object.label = 1;
  // The table: the plane through the mug's bottom with its normal along the mug's axis.
  GroundPlane table;
  table.n_camera = camera_T_model.linear() * Eigen::Vector3f::UnitZ();
  table.d_m = table.n_camera.dot(camera_T_model.translation());
  const std::vector<SceneObject> objects{object};
  const std::vector<GroundPlane> planes{table};
  const RenderParams params;
  RenderedView view;
  for (auto _ : state) {
    Render(intrinsics, objects, planes, params, view);
    benchmark::DoNotOptimize(view.depth_m.data());
    benchmark::ClobberMemory();
  }
  std::size_t n_mug_pixels = 0;
  for (const std::int32_t label : view.labels) n_mug_pixels += label == 1 ? 1U : 0U;
  state.counters["mug_pixels"] = static_cast<double>(n_mug_pixels);
  state.counters["triangles"] = static_cast<double>(mug.n_faces());
}
BENCHMARK(BM_RenderMugOnTable)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
