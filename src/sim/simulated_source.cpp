#include "touchtrack/sim/simulated_source.h"

#include <string>
#include <thread>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// A scenario whose frames from fail_after_frames on throw, as an unplugged camera's do.
class FailingScenario final : public Scenario {
 public:
  FailingScenario(std::unique_ptr<Scenario> inner, int fail_after_frames)
      : inner_(std::move(inner)), fail_after_frames_(fail_after_frames) {}
  [[nodiscard]] std::string_view name() const override { return inner_->name(); }
  [[nodiscard]] const std::vector<ScenarioModel>& models() const override { return inner_->models(); }
  [[nodiscard]] const std::vector<ScenarioScene>& scenes() const override { return inner_->scenes(); }
  void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const override {
    if (frame_index >= fail_after_frames_) {
      throw Error("sim://" + std::string(inner_->name()) + ": the simulated camera stopped delivering frames after " +
                  std::to_string(fail_after_frames_) + " frames (sim.source.fail_after_frames); unplugged?");
    }
    inner_->Frame(scene, frame_index, frame);
  }
  [[nodiscard]] KinectSensorParams SensorFor(std::size_t scene, const KinectSensorParams& sensor) const override {
    return inner_->SensorFor(scene, sensor);
  }
  void WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const override {
    inner_->WriteSceneExtras(scene, scene_folder);
  }
  void WriteDatasetExtras(const std::filesystem::path& dataset_folder) const override {
    inner_->WriteDatasetExtras(dataset_folder);
  }

 private:
  std::unique_ptr<Scenario> inner_;
  int fail_after_frames_;
};

}  // namespace

std::unique_ptr<Scenario> WithSourceFaults(std::unique_ptr<Scenario> scenario, const SimSourceParams& params) {
  if (params.fail_after_frames <= 0) return scenario;
  return std::make_unique<FailingScenario>(std::move(scenario), params.fail_after_frames);
}

SimulatedSource::SimulatedSource(std::unique_ptr<Scenario> scenario, std::size_t scene, const RenderParams& render,
                                 const KinectSensorParams& sensor, bool paced)
    : scenario_(std::move(scenario)),
      scene_(scene),
      simulator_(CameraIntrinsics::KinectV1(), render, scenario_->SensorFor(scene < scenario_->scenes().size() ? scene : 0, sensor)),
      paced_(paced) {
  if (scene >= scenario_->scenes().size()) {
    throw Error("sim://" + std::string(scenario_->name()) + ": no scene " + std::to_string(scene + 1) + "; it has " +
                std::to_string(scenario_->scenes().size()));
  }
  info_.uri = "sim://" + std::string(scenario_->name());
  info_.description = "simulated Kinect v1: " + scenario_->scenes()[scene].description;
  info_.rate_hz = scenario_->scenes()[scene].rate_hz;
  info_.intrinsics = CameraIntrinsics::KinectV1();
  info_.has_color = true;
}

std::optional<RgbdFrame> SimulatedSource::Next() {
  if (next_ >= scenario_->scenes()[scene_].n_frames) return std::nullopt;
  scenario_->Frame(scene_, next_, world_);
  if (world_.light_camera_m) simulator_.set_light_camera_m(*world_.light_camera_m);
  RgbdFrame frame;
  simulator_.SimulateInto(world_.objects, world_.planes, next_, world_.timestamp_s, frame);
  if (paced_) {
    if (next_ == 0) start_ = std::chrono::steady_clock::now();
    std::this_thread::sleep_until(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(world_.timestamp_s)));
  }
  ++next_;
  return frame;
}

}  // namespace touchtrack
