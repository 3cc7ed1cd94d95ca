#include "touchtrack/sim/scenario.h"

#include <chrono>
#include <cstdio>

#include "touchtrack/core/error.h"
#include "touchtrack/io/bop_models.h"
#include "touchtrack/sim/frame_simulator.h"

namespace touchtrack {

KinectSensorParams Scenario::SensorFor(std::size_t scene, const KinectSensorParams& sensor) const {
  KinectSensorParams scene_sensor = sensor;
  // Scenes restart their frame index at 0: give each its own stream of noise.
  scene_sensor.seed = sensor.seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(scene);
  return scene_sensor;
}

void Scenario::WriteSceneExtras(std::size_t /*scene*/, const std::filesystem::path& /*scene_folder*/) const {}
void Scenario::WriteDatasetExtras(const std::filesystem::path& /*dataset_folder*/) const {}

ScenarioWriteResult WriteScenario(const Scenario& scenario, const std::filesystem::path& dataset_folder,
                                  const ScenarioWriteOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<BopModel> bop_models;
  for (const ScenarioModel& model : scenario.models()) bop_models.push_back({model.obj_id, &model.mesh_m});
  WriteBopModels(dataset_folder / "models", bop_models);

  ScenarioWriteResult result;
  ScenarioFrame state;
  RgbdFrame frame;
  const std::vector<ScenarioScene>& scenes = scenario.scenes();
  for (std::size_t scene = 0; scene < scenes.size(); ++scene) {
    const ScenarioScene& info = scenes[scene];
    const KinectSensorParams sensor = scenario.SensorFor(scene, options.sensor);
    char scene_name[16];
    std::snprintf(scene_name, sizeof scene_name, "%06d", info.scene_id);
    const std::filesystem::path scene_folder = dataset_folder / "test" / scene_name;
    BopWriterOptions writer_options;
    writer_options.depth_unit_m = sensor.depth_unit_m;
    writer_options.n_encoder_threads = options.write_images ? options.n_encoder_threads : 0;
    writer_options.write_images = options.write_images;
    BopSceneWriter writer(scene_folder, writer_options);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), options.render, sensor);
    for (int index = 0; index < info.n_frames; ++index) {
      scenario.Frame(scene, index, state);
      if (!options.write_images) {  // what the writer keeps of a frame: its camera, time and id
        RgbdFrame metadata;
        metadata.intrinsics = CameraIntrinsics::KinectV1();
        metadata.depth_unit_m = sensor.depth_unit_m;
        metadata.timestamp_s = state.timestamp_s;
        metadata.frame_index = index;
        writer.Write(metadata, state.truth);
        continue;
      }
      if (state.light_camera_m) simulator.set_light_camera_m(*state.light_camera_m);
      simulator.SimulateInto(state.objects, state.planes, index, state.timestamp_s, frame);
      writer.Write(frame, state.truth);
      if (options.on_frame) options.on_frame(scene, index, frame);
    }
    writer.Finish();
    scenario.WriteSceneExtras(scene, scene_folder);
    ++result.n_scenes;
    result.n_frames += static_cast<std::size_t>(info.n_frames);
  }
  scenario.WriteDatasetExtras(dataset_folder);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace touchtrack
