#include "touchtrack/sim/simulated_source.h"

#include <string>
#include <thread>

#include "touchtrack/core/error.h"

namespace touchtrack {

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
