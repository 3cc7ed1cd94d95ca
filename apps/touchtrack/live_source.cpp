#include "touchtrack/live_source.h"

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "touchtrack/core/error.h"
#include "touchtrack/sim/simulated_source.h"

namespace touchtrack::app {
namespace {
constexpr std::string_view kSimScheme = "sim://";
}  // namespace

bool IsLiveSourceUri(std::string_view uri) { return uri.starts_with(kSimScheme) || IsLiveCameraUri(uri); }

std::unique_ptr<FrameSource> OpenLiveSource(const std::string& uri, const std::optional<std::string>& calibration,
                                            const ScenarioOptions& scenario_options, std::string_view flag) {
  if (uri.starts_with(kSimScheme)) {
    const ScenarioEntry& entry = FindScenario(uri.substr(kSimScheme.size()), std::string(flag) + " sim://");
    RenderParams render;
    KinectSensorParams sensor;
    std::unique_ptr<Scenario> scenario = entry.build(scenario_options, render, sensor);
    return std::make_unique<SimulatedSource>(std::move(scenario), 0, render, sensor, /*paced=*/true);
  }
  if (IsLiveCameraUri(uri)) {
    return OpenLiveCamera(uri, calibration ? std::optional<std::filesystem::path>(*calibration) : std::nullopt);
  }
  throw Error(std::string(flag) + ": '" + uri + "' is not a live source; expected openni2://[DEVICE], freenect://[INDEX] or sim://SCENARIO");
}

struct LatestFrameSource::Shared {
  std::mutex mutex;
  std::condition_variable changed;
  std::optional<RgbdFrame> latest;
  bool ended = false;
  bool stopping = false;
  std::string error;
  std::size_t n_dropped = 0;
  std::thread reader;
};

LatestFrameSource::LatestFrameSource(std::unique_ptr<FrameSource> source)
    : source_(std::move(source)), shared_(std::make_shared<Shared>()) {
  shared_->reader = std::thread([shared = shared_, source = source_.get()] {
    for (;;) {
      std::optional<RgbdFrame> frame;
      std::string error;
      try {
        frame = source->Next();
      } catch (const Error& e) {
        error = e.what();
      }
      const std::lock_guard<std::mutex> lock(shared->mutex);
      if (!frame || shared->stopping) {
        shared->ended = true;
        shared->error = error;
        shared->changed.notify_all();
        return;
      }
      if (shared->latest) ++shared->n_dropped;
      shared->latest = std::move(frame);
      shared->changed.notify_all();
    }
  });
}

LatestFrameSource::~LatestFrameSource() {
  {
    const std::lock_guard<std::mutex> lock(shared_->mutex);
    shared_->stopping = true;
  }
  shared_->reader.join();  // the source's Next returns within a frame period
}

const FrameSourceInfo& LatestFrameSource::info() const { return source_->info(); }

std::optional<RgbdFrame> LatestFrameSource::Next() {
  std::unique_lock<std::mutex> lock(shared_->mutex);
  shared_->changed.wait(lock, [&] { return shared_->latest.has_value() || shared_->ended; });
  if (shared_->latest) {
    std::optional<RgbdFrame> frame = std::move(shared_->latest);
    shared_->latest.reset();
    return frame;
  }
  if (!shared_->error.empty()) throw Error(shared_->error);
  return std::nullopt;
}

std::size_t LatestFrameSource::n_dropped() const {
  const std::lock_guard<std::mutex> lock(shared_->mutex);
  return shared_->n_dropped;
}

}  // namespace touchtrack::app
