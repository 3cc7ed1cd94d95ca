// `touchtrack simulate <scenario> -o DIR`: a simulated Kinect v1 sequence with ground truth,
// written as a BOP dataset: DIR/models/ (the object, mm) and DIR/test/000001/ (the scene).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/bop_models.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack::app {
namespace {

// A recording is never overwritten: the output folder must be new or empty.
void RequireNewOrEmptyFolder(const std::filesystem::path& folder) {
  if (!std::filesystem::exists(folder)) return;
  if (!std::filesystem::is_directory(folder)) throw FileError(folder, "exists and is not a folder; expected a new folder");
  if (!std::filesystem::is_empty(folder)) {
    throw FileError(folder, "exists and is not empty; expected a new or empty folder (nothing is overwritten)");
  }
}

Mesh LoadObject(const std::string& object) {
  if (object == "mug") return MakeMug();
  const std::filesystem::path path(object);
  if (!std::filesystem::exists(path)) {
    throw Error("--object: '" + object + "' is neither a built-in object (mug) nor an existing model file");
  }
  return LoadModel(path).mesh;
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  struct Options {
    std::string scenario;
    std::string output;
    std::string object = "mug";
    bool ideal = false;
    std::optional<std::uint64_t> seed;
    std::vector<std::string> settings;
  };
  auto options = std::make_shared<Options>();
  CLI::App* simulate = app.add_subcommand("simulate", "Simulate a Kinect v1 sequence with ground truth (BOP format)");
  simulate->add_option("SCENARIO", options->scenario, "the scenario: static (an object still on a table)")->required();
  simulate->add_option("-o,--output", options->output, "the dataset folder to create (must be new or empty)")->required();
  simulate->add_option("--object", options->object, "mug (built in) or a model file")->default_str("mug");
  simulate->add_flag("--ideal", options->ideal, "an ideal sensor: every effect of the sensor model off");
  simulate->add_option("--seed", options->seed, "seed of the sensor noise (sim.kinect.seed)");
  simulate->add_option("--set", options->settings,
                       "stage.name=value for sim.static_scene, sim.render or sim.kinect (see touchtrack params sim)");
  simulate->callback([options] {
    if (options->scenario != "static") {
      throw Error("simulate: '" + options->scenario + "' is not a scenario; expected static");
    }
    const std::filesystem::path output(options->output);
    RequireNewOrEmptyFolder(output);
    const Mesh model = LoadObject(options->object);

    StaticSceneParams scene_params;
    RenderParams render;
    KinectSensorParams sensor = options->ideal ? KinectSensorParams::Ideal() : KinectSensorParams{};
    if (options->seed) sensor.seed = *options->seed;
    ApplyStageSettings(options->settings, "--set", scene_params, render, sensor);

    const StaticScene scene = MakeStaticScene(model, scene_params);
    constexpr int kObjectId = 1;
    WriteBopModels(output / "models", {{kObjectId, &model}});
    BopWriterOptions writer_options;
    writer_options.depth_unit_m = sensor.depth_unit_m;
    BopSceneWriter writer(output / "test" / "000001", writer_options);
    FrameSimulator simulator(CameraIntrinsics::KinectV1(), render, sensor);
    const SceneObject object{&model, scene.camera_T_model, Rgb8{128, 128, 128}, kObjectId};

    const auto start = std::chrono::steady_clock::now();
    for (int index = 0; index < scene_params.n_frames; ++index) {
      const double t_s = static_cast<double>(index) / static_cast<double>(scene_params.rate_hz);
      const RgbdFrame frame = simulator.Simulate({object}, {scene.table}, index, t_s);
      writer.Write(frame, {GroundTruthPose{kObjectId, scene.camera_T_model}});
    }
    writer.Finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %d frames of 'static' to %s (models/, test/000001/), %.1f ms a frame with writing\n",
                scene_params.n_frames, output.string().c_str(), 1000.0 * seconds / scene_params.n_frames);
  });
}

}  // namespace touchtrack::app
