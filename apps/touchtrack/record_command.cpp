// `touchtrack record --input URI -o DIR`: records a live source as a BOP scene folder at
// the source's rate. Frames go through a bounded queue to a writer thread (PNG encoding on
// background threads); a frame that finds the queue full is dropped and counted, never
// waited for. The scene's metadata is rewritten every second, and finalised on Ctrl-C, at
// the source's end or when it fails, so a cut recording replays: what was written stays
// readable.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/frame_source.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/live_source.h"
#include "touchtrack/scenarios.h"
#include "touchtrack/sim/simulated_source.h"
#include "touchtrack/stop_signal.h"

namespace touchtrack::app {
namespace {

struct Options {
  std::string input;
  std::string output;
  std::optional<std::string> calibration;
  std::optional<long> max_frames;
  int queue_frames = 90;
  ScenarioOptions scenario;  // for sim://
};

// Frames from the capture loop to the writer; Push never waits.
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : capacity_(capacity) {}
  // False when the queue is full (the frame is dropped).
  bool TryPush(RgbdFrame&& frame) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (frames_.size() >= capacity_) return false;
      frames_.push_back(std::move(frame));
    }
    ready_.notify_one();
    return true;
  }
  // The next frame, waiting for one; nullopt once closed and empty.
  std::optional<RgbdFrame> Pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return !frames_.empty() || closed_; });
    if (frames_.empty()) return std::nullopt;
    RgbdFrame frame = std::move(frames_.front());
    frames_.pop_front();
    return frame;
  }
  void Close() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<RgbdFrame> frames_;
  bool closed_ = false;
};

std::unique_ptr<FrameSource> OpenSource(const Options& o) { return OpenLiveSource(o.input, o.calibration, o.scenario); }

void Run(const Options& o) {
  const std::filesystem::path output(o.output);
  RequireNewOrEmptyFolder(output);
  const std::unique_ptr<FrameSource> source = OpenSource(o);
  const FrameSourceInfo& info = source->info();
  std::fprintf(stderr, "recording %s (%s, %.0f Hz) to %s; Ctrl-C stops\n", info.uri.c_str(), info.description.c_str(),
               info.rate_hz, output.string().c_str());

  BopWriterOptions writer_options;
  writer_options.n_encoder_threads = 2;
  writer_options.max_pending_frames = 8;
  BopSceneWriter writer(output, writer_options);
  FrameQueue queue(static_cast<std::size_t>(o.queue_frames));
  std::atomic<bool> writer_failed{false};
  std::string writer_error;
  std::thread writing([&] {
    try {
      auto checkpoint = std::chrono::steady_clock::now();
      while (std::optional<RgbdFrame> frame = queue.Pop()) {
        writer.Write(*frame);
        if (std::chrono::steady_clock::now() - checkpoint > std::chrono::seconds(1)) {
          writer.Finish();  // the metadata so far: a cut recording replays
          checkpoint = std::chrono::steady_clock::now();
        }
      }
    } catch (const Error& e) {
      writer_error = e.what();
      writer_failed.store(true);
      while (queue.Pop()) {
      }  // let the capture loop finish
    }
  });

  const StopSignal stop;
  std::size_t n_captured = 0;
  std::size_t n_dropped = 0;
  std::string source_error;
  const auto start = std::chrono::steady_clock::now();
  while (!stop.requested() && !writer_failed.load() && (!o.max_frames || static_cast<long>(n_captured) < *o.max_frames)) {
    std::optional<RgbdFrame> frame;
    try {
      frame = source->Next();
    } catch (const Error& e) {
      source_error = e.what();
      break;
    }
    if (!frame) break;
    ++n_captured;
    if (!queue.TryPush(std::move(*frame))) ++n_dropped;
  }
  const double capture_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  queue.Close();
  writing.join();
  std::string finish_error;
  try {
    writer.Finish();
  } catch (const Error& e) {
    finish_error = e.what();
  }
  std::fprintf(stderr, "recorded %zu frames to %s in %.1f s (%.1f fps captured); %zu dropped%s%s\n", writer.n_written(),
               output.string().c_str(), capture_s, static_cast<double>(n_captured) / std::max(capture_s, 1e-9), n_dropped,
               n_dropped > 0 ? " (the writer fell behind: a faster disk, or --queue)" : "",
               stop.requested() ? "; stopped by Ctrl-C" : "");
  if (!source_error.empty()) throw Error(source_error + "; the recording holds the frames before it");
  if (writer_failed.load()) throw Error(writer_error + "; the recording holds the frames written before it");
  if (!finish_error.empty()) throw Error(finish_error);
}

}  // namespace

void AddRecordCommand(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* record = app.add_subcommand("record", "Record a live source as a BOP scene folder (Ctrl-C stops and finalises)");
  record->add_option("--input", o->input, "openni2://[DEVICE], freenect://[INDEX] or sim://SCENARIO (a simulated camera)")
      ->required();
  record->add_option("-o,--output", o->output, "the scene folder to create (must be new or empty)")->required();
  record->add_option("--calibration", o->calibration, "a camera.json (fx, fy, cx, cy, width, height) replacing the device's intrinsics");
  record->add_option("--frames", o->max_frames, "stop after this many frames (default: until Ctrl-C or the source ends)")
      ->check(CLI::PositiveNumber);
  record->add_option("--queue", o->queue_frames, "frames the writer may fall behind before frames are dropped")
      ->default_str("90")
      ->check(CLI::Range(1, 10000));
  record->add_option("--object", o->scenario.objects, "sim:// only: the scenario's objects (mug, duck or a model file)");
  record->add_option("--set", o->scenario.settings, "sim:// only: stage.name=value of the scenario, sim.render or sim.kinect");
  record->callback([o] { Run(*o); });
}

}  // namespace touchtrack::app
