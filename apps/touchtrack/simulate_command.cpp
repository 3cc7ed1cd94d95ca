// `touchtrack simulate <scenario> -o DIR`: a simulated Kinect v1 sequence with ground truth,
// written as a BOP dataset: DIR/models/ (the object, mm) and DIR/test/000001/ (the scene).
#include <algorithm>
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
#include "touchtrack/io/image_file.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/preview.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/procedural_duck.h"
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
  if (object == "duck") return MakeDuck();
  const std::filesystem::path path(object);
  if (!std::filesystem::exists(path)) {
    throw Error("--object: '" + object + "' is neither a built-in object (mug, duck) nor an existing model file");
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
    std::string preview;
  };
  auto options = std::make_shared<Options>();
  CLI::App* simulate = app.add_subcommand("simulate", "Simulate a Kinect v1 sequence with ground truth (BOP format)");
  simulate->add_option("SCENARIO", options->scenario, "the scenario: static (an object still on a table)")->required();
  simulate->add_option("-o,--output", options->output, "the dataset folder to create (must be new or empty)")->required();
  simulate->add_option("--object", options->object, "mug or duck (built in), or a model file")->default_str("mug");
  simulate->add_flag("--ideal", options->ideal, "an ideal sensor: every effect of the sensor model off");
  simulate->add_option("--seed", options->seed, "seed of the sensor noise (sim.kinect.seed)");
  simulate->add_option("--set", options->settings,
                       "stage.name=value for sim.static_scene, sim.render or sim.kinect (see touchtrack params sim)");
  simulate->add_option("--preview", options->preview,
                       "a PNG contact sheet of the first, middle and last frames (colour | false-colour depth)");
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

    const int n_frames = scene_params.n_frames;
    const auto in_preview = [n_frames](int index) { return index == 0 || index == n_frames / 2 || index == n_frames - 1; };
    std::vector<RgbdFrame> preview_frames;
    const auto start = std::chrono::steady_clock::now();
    for (int index = 0; index < n_frames; ++index) {
      const double t_s = static_cast<double>(index) / static_cast<double>(scene_params.rate_hz);
      RgbdFrame frame = simulator.Simulate({object}, {scene.table}, index, t_s);
      writer.Write(frame, {GroundTruthPose{kObjectId, scene.camera_T_model}});
      if (!options->preview.empty() && in_preview(index)) preview_frames.push_back(std::move(frame));
    }
    writer.Finish();
    if (!options->preview.empty()) {
      // The colour ramp spans the depth the first frame holds.
      std::uint16_t lowest = 0xFFFF;
      std::uint16_t highest = 0;
      for (std::uint16_t raw : preview_frames.front().depth.pixels) {
        if (raw == 0) continue;
        lowest = std::min(lowest, raw);
        highest = std::max(highest, raw);
      }
      const float unit_m = preview_frames.front().depth_unit_m;
      SaveColorPng(options->preview, ContactSheet(preview_frames, static_cast<float>(lowest) * unit_m,
                                                  static_cast<float>(highest) * unit_m));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("wrote %d frames of 'static' to %s (models/, test/000001/), %.1f ms a frame with writing\n",
                scene_params.n_frames, output.string().c_str(), 1000.0 * seconds / scene_params.n_frames);
    if (!options->preview.empty()) std::printf("wrote the preview %s\n", options->preview.c_str());
  });
}

}  // namespace touchtrack::app
