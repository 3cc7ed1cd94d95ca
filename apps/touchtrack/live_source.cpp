#include "touchtrack/live_source.h"

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/sim/simulated_sequence.h"
#include "touchtrack/sim/simulated_source.h"

namespace touchtrack::app {
namespace {
constexpr std::string_view kSimScheme = "sim://";

const ScenarioEntry& SimulatedScenarioEntry(std::string_view uri, std::string_view flag) {
  return FindScenario(uri.substr(kSimScheme.size()), std::string(flag) + " sim://");
}

// The position in scenario.scenes() of the scene numbered `scene_id`.
std::size_t ScenePosition(const Scenario& scenario, int scene_id, std::string_view uri) {
  const std::vector<ScenarioScene>& scenes = scenario.scenes();
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    if (scenes[i].scene_id == scene_id) return i;
  }
  throw Error("--sim-scene: " + std::to_string(scene_id) + " is not a scene of " + std::string(uri) + "; expected " +
              (scenes.size() == 1 ? std::to_string(scenes.front().scene_id)
                                  : std::to_string(scenes.front().scene_id) + " to " + std::to_string(scenes.back().scene_id)) +
              " (its scenes with these --sim-set settings)");
}

}  // namespace

bool IsSimulatedUri(std::string_view uri) { return uri.starts_with(kSimScheme); }

bool IsLiveSourceUri(std::string_view uri) { return IsSimulatedUri(uri) || IsLiveCameraUri(uri); }

bool SimulatedScenarioTakesObjects(std::string_view uri, std::string_view flag) {
  return SimulatedScenarioEntry(uri, flag).takes_objects;
}

std::unique_ptr<FrameSource> OpenLiveSource(const std::string& uri, const std::optional<std::string>& calibration,
                                            const ScenarioOptions& scenario_options, int sim_scene_id, std::string_view flag) {
  if (IsSimulatedUri(uri)) {
    const ScenarioEntry& entry = SimulatedScenarioEntry(uri, flag);
    RenderParams render;
    KinectSensorParams sensor;
    std::unique_ptr<Scenario> scenario = entry.build(scenario_options, render, sensor);
    const std::size_t scene = ScenePosition(*scenario, sim_scene_id, uri);
    return std::make_unique<SimulatedSource>(std::move(scenario), scene, render, sensor, /*paced=*/true);
  }
  if (IsLiveCameraUri(uri)) {
    return OpenLiveCamera(uri, calibration ? std::optional<std::filesystem::path>(*calibration) : std::nullopt);
  }
  throw Error(std::string(flag) + ": '" + uri + "' is not a live source; expected openni2://[DEVICE], freenect://[INDEX] or sim://SCENARIO");
}

std::unique_ptr<SequenceReader> OpenSimulatedSequence(const std::string& uri, const ScenarioOptions& scenario_options,
                                                      int scene_id, std::string_view flag) {
  if (!IsSimulatedUri(uri)) throw Error(std::string(flag) + ": '" + uri + "' is not a simulated scenario; expected sim://SCENARIO");
  const ScenarioEntry& entry = SimulatedScenarioEntry(uri, flag);
  // Built as `simulate` builds it (the same defaults, then --set), so that the frames are those it writes.
  RenderParams render;
  KinectSensorParams sensor;
  std::unique_ptr<Scenario> scenario = entry.build(scenario_options, render, sensor);
  const std::size_t scene = ScenePosition(*scenario, scene_id, uri);
  return std::make_unique<SimulatedSequence>(std::move(scenario), scene, render, sensor);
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
