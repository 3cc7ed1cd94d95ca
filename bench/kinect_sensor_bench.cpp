// The Kinect v1 sensor model (every effect on) on a 640×480 view of a floor and a box, the
// projector's view ray-cast analytically. Budget: render + sensor ≤ 5 ms, the sensor ≤ 2.5 ms.
// Run pinned to one core: taskset -c 1 touchtrack_bench --benchmark_filter=KinectSensor
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <benchmark/benchmark.h>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {
namespace {

// The view from a camera at (origin_x_m, 0, 0), pitched 30° down, of a floor 0.9 m below it
// and the camera-facing front of a box (0.3 m × 0.3 m at 1.1 m depth, standing on the floor).
RenderedView FloorAndBox(const CameraIntrinsics& intrinsics, float origin_x_m) {
  RenderedView view = RenderedView::Empty(intrinsics.width_px, intrinsics.height_px);
  const float pitch_rad = 30.0F * 3.14159265F / 180.0F;
  const Eigen::Vector3f up_camera(0.0F, -std::cos(pitch_rad), -std::sin(pitch_rad));
  const float floor_offset_m = -0.9F;  // up · p on the floor
  const Eigen::Vector3f origin(origin_x_m, 0.0F, 0.0F);
  const Eigen::Vector3f box_normal(0.0F, 0.0F, -1.0F);
  const float box_z_m = 1.1F;
  for (int y = 0; y < view.height_px; ++y) {
    for (int x = 0; x < view.width_px; ++x) {
      const Eigen::Vector3f ray = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), 1.0F);
      const std::size_t i = view.Index(x, y);
      float best_t = 0.0F;
      const float floor_denominator = up_camera.dot(ray);
      if (floor_denominator < 0.0F) {
        const float t = (floor_offset_m - up_camera.dot(origin)) / floor_denominator;
        if (t > 0.0F) {
          best_t = t;
          view.normals_camera[i] = up_camera;
          view.labels[i] = -2;
          const Eigen::Vector3f p = origin + t * ray;
          const bool checker = (static_cast<int>(std::floor(p.x() / 0.1F)) + static_cast<int>(std::floor(p.z() / 0.1F))) % 2 == 0;
          view.color.at(x, y) = checker ? Rgb8{150, 140, 120} : Rgb8{120, 110, 95};
        }
      }
      const Eigen::Vector3f p_box = origin + box_z_m * ray;  // t = z since ray.z = 1
      const float floor_height_at_box_m = up_camera.dot(p_box) - floor_offset_m;
      if (std::abs(p_box.x()) <= 0.15F && floor_height_at_box_m >= 0.0F && floor_height_at_box_m <= 0.3F &&
          (best_t == 0.0F || box_z_m < best_t)) {
        best_t = box_z_m;
        view.normals_camera[i] = box_normal;
        view.labels[i] = 1;
        view.color.at(x, y) = Rgb8{30, 40, 110};
      }
      view.depth_m[i] = best_t;
    }
  }
  return view;
}

void BM_KinectSensorModel(benchmark::State& state) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const KinectSensorParams params;  // every default effect on
  const RenderedView camera_view = FloorAndBox(intrinsics, 0.0F);
  const RenderedView projector_view = FloorAndBox(intrinsics, params.baseline_m);
  std::int64_t frame_index = 0;
  RgbdFrame frame;  // the frame loop's form: one frame kept, its buffers reused
  for (auto _ : state) {
    SimulateKinectInto(camera_view, &projector_view, intrinsics, frame_index, 0.0, params, frame);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
    benchmark::DoNotOptimize(frame.color.pixels.data());
    benchmark::ClobberMemory();
    ++frame_index;
  }
  std::size_t n_valid = 0;
  for (const std::uint16_t d : frame.depth.pixels) n_valid += d != 0 ? 1U : 0U;
  state.counters["valid_px"] = static_cast<double>(n_valid);
}
BENCHMARK(BM_KinectSensorModel)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

// A fresh frame every call: adds allocating and first touching its 1.5 MB, whatever the
// allocator and the kernel's page faults cost on the machine.
void BM_KinectSensorModelFreshFrame(benchmark::State& state) {
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  const KinectSensorParams params;
  const RenderedView camera_view = FloorAndBox(intrinsics, 0.0F);
  const RenderedView projector_view = FloorAndBox(intrinsics, params.baseline_m);
  std::int64_t frame_index = 0;
  for (auto _ : state) {
    const RgbdFrame frame = SimulateKinect(camera_view, &projector_view, intrinsics, frame_index, 0.0, params);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
    benchmark::ClobberMemory();
    ++frame_index;
  }
}
BENCHMARK(BM_KinectSensorModelFreshFrame)->Unit(benchmark::kMillisecond)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
