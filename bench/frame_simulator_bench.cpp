// One simulated frame, FrameSimulator::SimulateInto with the default (full) sensor model, and
// its three stages alone on the same scene: the camera view (Render), the projector's view
// (only its depth is used, for the IR shadow) and the sensor model. Budget: the whole frame
// ≤ 5 ms median on one core. Scenes: 0 = the mug on a table (render_bench's), 1 = the
// tabletop of bench_scenes.h (four boxes, the mug, the table and a wall).
// Run pinned to one core: taskset -c 1 touchtrack_bench --benchmark_filter=Simulate
#include <cstddef>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_scenes.h"
#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

struct SceneRef {
  const std::vector<SceneObject>* objects = nullptr;
  const std::vector<GroundPlane>* planes = nullptr;
};

SceneRef Scene(std::int64_t index) {
  static const bench::MugOnTableScene mug_on_table;
  static const bench::TabletopScene tabletop;
  if (index == 0) return {&mug_on_table.objects, &mug_on_table.planes};
  return {&tabletop.objects, &tabletop.planes};
}

// The scene moved into the projector's frame (as FrameSimulator does it).
void ToProjector(const KinectSensorParams& sensor, const SceneRef& scene, std::vector<SceneObject>& objects,
                 std::vector<GroundPlane>& planes) {
  const Pose projector_T_camera = ProjectorFromCamera(sensor);
  objects = *scene.objects;
  for (SceneObject& object : objects) object.camera_T_model = projector_T_camera * object.camera_T_model;
  planes = *scene.planes;
  for (GroundPlane& plane : planes) {
    const Eigen::Vector3f n_projector = projector_T_camera.linear() * plane.n_camera;
    plane.d_m = plane.d_m + n_projector.dot(projector_T_camera.translation());
    plane.n_camera = n_projector;
  }
}

void BM_SimulateFrame(benchmark::State& state) {
  const SceneRef scene = Scene(state.range(0));
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, KinectSensorParams{});
  RgbdFrame frame;  // the frame loop's form: one frame kept, its buffers reused
  std::int64_t frame_index = 0;
  for (auto _ : state) {
    simulator.SimulateInto(*scene.objects, *scene.planes, frame_index, 0.0, frame);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
    benchmark::DoNotOptimize(frame.color.pixels.data());
    benchmark::ClobberMemory();
    ++frame_index;
  }
  std::size_t n_valid = 0;
  for (const std::uint16_t d : frame.depth.pixels) n_valid += d != 0 ? 1U : 0U;
  state.counters["valid_px"] = static_cast<double>(n_valid);
}
BENCHMARK(BM_SimulateFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_SimulateCameraRender(benchmark::State& state) {
  const SceneRef scene = Scene(state.range(0));
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  RenderedView view;
  for (auto _ : state) {
    Render(intrinsics, *scene.objects, *scene.planes, RenderParams{}, view);
    benchmark::DoNotOptimize(view.depth_m.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SimulateCameraRender)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_SimulateProjectorRender(benchmark::State& state) {
  const SceneRef scene = Scene(state.range(0));
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const KinectSensorParams sensor;
  std::vector<SceneObject> objects;
  std::vector<GroundPlane> planes;
  RenderedView view;
  for (auto _ : state) {
    ToProjector(sensor, scene, objects, planes);
    RenderDepth(intrinsics, objects, planes, RenderParams{}, view);
    benchmark::DoNotOptimize(view.depth_m.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SimulateProjectorRender)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_SimulateSensorModel(benchmark::State& state) {
  const SceneRef scene = Scene(state.range(0));
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const KinectSensorParams sensor;
  RenderedView camera_view;
  RenderedView projector_view;
  Render(intrinsics, *scene.objects, *scene.planes, RenderParams{}, camera_view);
  std::vector<SceneObject> objects;
  std::vector<GroundPlane> planes;
  ToProjector(sensor, scene, objects, planes);
  Render(intrinsics, objects, planes, RenderParams{}, projector_view);
  RgbdFrame frame;
  std::int64_t frame_index = 0;
  for (auto _ : state) {
    SimulateKinectInto(camera_view, &projector_view, intrinsics, frame_index, 0.0, sensor, frame);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
    benchmark::DoNotOptimize(frame.color.pixels.data());
    benchmark::ClobberMemory();
    ++frame_index;
  }
}
BENCHMARK(BM_SimulateSensorModel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
