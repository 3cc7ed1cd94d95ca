// Soak: many frames through the whole frame loop (pipeline/pipeline.h), watching the
// process' resident memory, threads and open files (issue 5: memory steady over 10,000
// frames; issue 9: 100,000). The frames are one lap of the mug on the thesis' track (full
// Kinect v1 model), simulated as they are needed, forwards and backwards in turn, so
// the object keeps moving and the tracker keeps working; every replay_break_frames frames a
// stretch without depth makes the tracker lose the object and search again (detector paths).
//
//   touchtrack_soak [--frames N] [--warmup N] [--report-every N] [--max-growth 0.05]
//
// Prints a line per report and a summary; exits 1 when the resident size after warm-up
// grew by more than --max-growth, or threads or file descriptors grew at all.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/allocator.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/pipeline/pipeline.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/track_study.h"

namespace touchtrack {
namespace {

struct Options {
  long frames = 10000;
  long warmup = 1000;
  long report_every = 1000;
  double max_growth = 0.05;
  long break_every = 2000;   // frames between stretches without the object
  long break_frames = 30;    //   of this many frames
};

struct ProcessUse {
  long rss_kib = 0;
  long threads = 0;
  long fds = 0;
};

// VmRSS and Threads from /proc/self/status, and the entries of /proc/self/fd.
ProcessUse MeasureProcess() {
  ProcessUse use;
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    const auto value = [&](std::string_view key) {
      long v = 0;
      const char* begin = line.c_str() + key.size();
      while (*begin == ' ' || *begin == '\t') ++begin;
      std::from_chars(begin, line.c_str() + line.size(), v);
      return v;
    };
    if (line.rfind("VmRSS:", 0) == 0) use.rss_kib = value("VmRSS:");
    if (line.rfind("Threads:", 0) == 0) use.threads = value("Threads:");
  }
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++use.fds;
  return use;
}

long ParseCount(std::string_view flag, const char* text) {
  long value = 0;
  const std::string_view s(text);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() || value < 0) {
    std::fprintf(stderr, "touchtrack_soak: %.*s '%s': expected a whole number >= 0\n", static_cast<int>(flag.size()),
                 flag.data(), text);
    std::exit(2);
  }
  return value;
}

Options ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag(argv[i]);
    if (i + 1 >= argc) {
      std::fprintf(stderr, "touchtrack_soak: %s needs a value\n", argv[i]);
      std::exit(2);
    }
    const char* value = argv[++i];
    if (flag == "--frames") o.frames = ParseCount(flag, value);
    else if (flag == "--warmup") o.warmup = ParseCount(flag, value);
    else if (flag == "--report-every") o.report_every = std::max(1L, ParseCount(flag, value));
    else if (flag == "--break-every") o.break_every = ParseCount(flag, value);
    else if (flag == "--max-growth") o.max_growth = std::strtod(value, nullptr);
    else {
      std::fprintf(stderr, "touchtrack_soak: unknown option %s (expected --frames, --warmup, --report-every, "
                   "--break-every, --max-growth)\n", argv[i - 1]);
      std::exit(2);
    }
  }
  return o;
}

// Replay position n: forwards, backwards, forwards, ... over the lap.
std::size_t PingPong(long n, std::size_t size) {
  const long period = 2 * static_cast<long>(size) - 2;
  const long k = n % period;
  return static_cast<std::size_t>(k < static_cast<long>(size) ? k : period - k);
}

int Run(const Options& o) {
  using Clock = std::chrono::steady_clock;
  TrackStudyParams study;
  study.n_orientations = 1;
  study.n_directions = 1;
  study.laps = 1.0F;
  const TrackStudyScenario scenario({ScenarioModel{1, "mug", MakeMug()}}, study);
  const auto lap_frames = static_cast<std::size_t>(scenario.scenes().front().n_frames);
  FrameSimulator simulator(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, KinectSensorParams{}));
  ScenarioFrame world;
  const PreparedModel model = Prepare(MakeMug());
  Pipeline pipeline({{&model, "mug"}}, PipelineParams{});
  std::printf("touchtrack_soak: %ld frames (a %zu-frame lap forwards and backwards; %ld frames without the object "
              "every %ld)\n", o.frames, lap_frames, o.break_frames, o.break_every);
  std::printf("%9s %10s %8s %5s %10s %14s\n", "frame", "rss_MiB", "threads", "fds", "tracking", "pipeline_ms");

  ProcessUse after_warmup;
  ProcessUse peak;
  long n_tracking = 0;
  double window_s = 0.0;
  RgbdFrame frame;  // simulated into, so its buffers are reused
  for (long n = 0; n < o.frames; ++n) {
    const int lap_index = static_cast<int>(PingPong(n, lap_frames));
    scenario.Frame(0, lap_index, world);
    if (world.light_camera_m) simulator.set_light_camera_m(*world.light_camera_m);
    simulator.SimulateInto(world.objects, world.planes, static_cast<int>(n), static_cast<double>(n) / 30.0, frame);
    if (o.break_every > 0 && n % o.break_every >= o.break_every - o.break_frames) {
      std::fill(frame.depth.pixels.begin(), frame.depth.pixels.end(), std::uint16_t{0});
    }
    const Clock::time_point start = Clock::now();
    const FrameResult result = pipeline.Process(frame);
    window_s += std::chrono::duration<double>(Clock::now() - start).count();
    n_tracking += result.objects.front().track.state == TrackState::kTracking ? 1 : 0;
    if (n + 1 == o.warmup) after_warmup = MeasureProcess();
    if ((n + 1) % o.report_every == 0 || n + 1 == o.frames) {
      const ProcessUse use = MeasureProcess();
      if (n + 1 > o.warmup) {
        peak.rss_kib = std::max(peak.rss_kib, use.rss_kib);
        peak.threads = std::max(peak.threads, use.threads);
        peak.fds = std::max(peak.fds, use.fds);
      }
      std::printf("%9ld %10.1f %8ld %5ld %9.1f%% %10.2f\n", n + 1, static_cast<double>(use.rss_kib) / 1024.0, use.threads,
                  use.fds, 100.0 * static_cast<double>(n_tracking) / static_cast<double>(n + 1),
                  1000.0 * window_s / static_cast<double>(o.report_every));
      window_s = 0.0;
      std::fflush(stdout);
    }
  }
  if (o.frames <= o.warmup) {
    std::printf("no frames after the warm-up (%ld): nothing to compare\n", o.warmup);
    return 0;
  }
  const double growth = static_cast<double>(peak.rss_kib - after_warmup.rss_kib) / static_cast<double>(after_warmup.rss_kib);
  std::printf("resident size after warm-up %.1f MiB, peak after %.1f MiB: %+.2f %% (limit %.0f %%); threads %ld -> %ld; "
              "file descriptors %ld -> %ld\n",
              static_cast<double>(after_warmup.rss_kib) / 1024.0, static_cast<double>(peak.rss_kib) / 1024.0,
              100.0 * growth, 100.0 * o.max_growth, after_warmup.threads, peak.threads, after_warmup.fds, peak.fds);
  const bool steady = growth <= o.max_growth && peak.threads <= after_warmup.threads && peak.fds <= after_warmup.fds;
  std::printf("%s\n", steady ? "steady" : "NOT steady");
  return steady ? 0 : 1;
}

}  // namespace
}  // namespace touchtrack

int main(int argc, char** argv) {
  touchtrack::KeepResidentSizeSteady();  // as the touchtrack binary does
  return touchtrack::Run(touchtrack::ParseOptions(argc, argv));
}
