// Reading one frame of a sequence: two PNG decodes (uint16 depth and 8-bit colour) through
// the public reader, reported apart from unprojection (unproject_bench.cpp).
#include <cmath>
#include <filesystem>
#include <memory>

#include <benchmark/benchmark.h>

#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace {

// A 640×480 BOP scene of 8 frames with Kinect-like depth (a tilted floor and a box) and a
// smooth colour gradient, written once per process under the system's temporary folder.
std::filesystem::path SyntheticScene() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "touchtrack-bench-scene";
    std::filesystem::remove_all(dir);
    BopSceneWriter writer(dir);
    for (int index = 0; index < 8; ++index) {
      RgbdFrame frame;
      frame.depth = DepthImage(640, 480);
      frame.color = ColorImage(640, 480);
      frame.frame_index = index;
      frame.timestamp_s = index / 30.0;
      for (int y = 0; y < 480; ++y) {
        for (int x = 0; x < 640; ++x) {
          const bool box = x > 250 + index && x < 390 + index && y > 180 && y < 320;
          const double z_mm = box ? 900.0 + 0.05 * x : 1000.0 + 1.5 * (480 - y);
          frame.depth.at(x, y) = static_cast<std::uint16_t>(std::lround(z_mm));
          frame.color.at(x, y) = Rgb8{static_cast<std::uint8_t>(x / 3), static_cast<std::uint8_t>(y / 2),
                                      static_cast<std::uint8_t>(box ? 200 : 60)};
        }
      }
      writer.Write(frame);
    }
    writer.Finish();
    return dir;
  }();
  return folder;
}

void BM_ReadFrameSynthetic(benchmark::State& state) {
  const std::unique_ptr<SequenceReader> reader = OpenSequence(SyntheticScene());
  std::size_t position = 0;
  for (auto _ : state) {
    RgbdFrame frame = reader->ReadFrame(position);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
    position = (position + 1) % reader->size();
  }
}
BENCHMARK(BM_ReadFrameSynthetic)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The real Kinect frame of pcl-milk, where the shared data is present.
void BM_ReadFramePclMilk(benchmark::State& state) {
  const std::filesystem::path root = std::filesystem::path(TOUCHTRACK_SHARED_DATA_DIR) / "real" / "pcl-milk";
  if (!std::filesystem::exists(root)) {
    state.SkipWithError(("real data absent: " + root.string()).c_str());
    return;
  }
  const std::unique_ptr<SequenceReader> reader = OpenSequence(root);
  for (auto _ : state) {
    RgbdFrame frame = reader->ReadFrame(0);
    benchmark::DoNotOptimize(frame.depth.pixels.data());
  }
}
BENCHMARK(BM_ReadFramePclMilk)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace touchtrack
