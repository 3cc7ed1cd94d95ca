#include "touchtrack/sim/simulated_sequence.h"

#include <cstdio>
#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// The scene's sensor, or (for a scene the scenario does not have, which the constructor
// then rejects) the first scene's, so that the simulator member can be built first.
KinectSensorParams SceneSensor(const Scenario& scenario, std::size_t scene, const KinectSensorParams& sensor) {
  return scenario.SensorFor(scene < scenario.scenes().size() ? scene : 0, sensor);
}

}  // namespace

SimulatedSequence::SimulatedSequence(std::unique_ptr<Scenario> scenario, std::size_t scene, const RenderParams& render,
                                     const KinectSensorParams& sensor)
    : scenario_(std::move(scenario)),
      scene_(scene),
      simulator_(CameraIntrinsics::KinectV1(), render, SceneSensor(*scenario_, scene, sensor)) {
  const std::vector<ScenarioScene>& scenes = scenario_->scenes();
  if (scene >= scenes.size()) {
    throw Error("sim://" + std::string(scenario_->name()) + ": no scene " + std::to_string(scene + 1) + "; it has " +
                std::to_string(scenes.size()));
  }
  const ScenarioScene& info = scenes[scene];
  const KinectSensorParams scene_sensor = scenario_->SensorFor(scene, sensor);
  const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
  char scene_name[16];
  std::snprintf(scene_name, sizeof scene_name, "%06d", info.scene_id);
  info_.path = std::filesystem::path("sim://" + std::string(scenario_->name())) / scene_name;
  info_.format = SequenceFormat::kSimulated;
  info_.n_frames = static_cast<std::size_t>(info.n_frames);
  info_.intrinsics = intrinsics;
  info_.depth_width_px = intrinsics.width_px;
  info_.depth_height_px = intrinsics.height_px;
  info_.depth_unit_m = scene_sensor.depth_unit_m;
  info_.has_color = true;
  info_.n_frames_with_color = info_.n_frames;
  info_.has_timestamps = true;
  info_.nominal_rate_hz = info.rate_hz;
  info_.intrinsics_source = "simulated Kinect v1";
  for (const ScenarioModel& model : scenario_->models()) info_.obj_ids.push_back(model.obj_id);
  info_.has_object_ground_truth = !info_.obj_ids.empty();

  // Times, poses and the light of every frame up front: the scenario is cheap next to the
  // rendering, and this is what the ground truth of a written scene is (scene_gt.json).
  // WriteScenario's simulator keeps the last light a frame set; each frame's is that.
  Eigen::Vector3f light_camera_m(render.light_x_m, render.light_y_m, render.light_z_m);
  timestamps_s_.reserve(info_.n_frames);
  truth_.reserve(info_.n_frames);
  light_camera_m_.reserve(info_.n_frames);
  for (int index = 0; index < info.n_frames; ++index) {
    info_.frame_ids.push_back(index);
    scenario_->Frame(scene, index, world_);
    timestamps_s_.push_back(world_.timestamp_s);
    std::vector<GroundTruthPose> truth = world_.truth;
    for (GroundTruthPose& pose : truth) pose.camera_T_model = BopStoredPose(pose.camera_T_model);
    truth_.push_back(std::move(truth));
    if (world_.light_camera_m) light_camera_m = *world_.light_camera_m;
    light_camera_m_.push_back(light_camera_m);
  }
}

RgbdFrame SimulatedSequence::ReadFrame(std::size_t position) {
  if (position >= info_.n_frames) {
    throw Error(info_.path.string() + ": no frame at position " + std::to_string(position) + "; it has " +
                std::to_string(info_.n_frames));
  }
  const int index = static_cast<int>(position);
  scenario_->Frame(scene_, index, world_);
  simulator_.set_light_camera_m(light_camera_m_[position]);
  RgbdFrame frame;
  simulator_.SimulateInto(world_.objects, world_.planes, index, world_.timestamp_s, frame);
  return frame;
}

double SimulatedSequence::TimestampS(std::size_t position) const { return timestamps_s_.at(position); }

std::vector<GroundTruthPose> SimulatedSequence::ObjectGroundTruth(std::size_t position) const { return truth_.at(position); }

}  // namespace touchtrack
