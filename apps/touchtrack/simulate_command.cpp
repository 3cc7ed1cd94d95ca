// `touchtrack simulate <scenario> -o DIR [--truth-only]`: a simulated Kinect v1 sequence with
// ground truth, written as a BOP dataset: DIR/models/ (the object, mm) and DIR/test/000001/
// (the scene); with --truth-only the ground truth and metadata without images, to score the
// scenes tracked from `track --input sim://SCENARIO --sim-scene N --sim-unpaced`.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/image_file.h"
#include "touchtrack/preview.h"
#include "touchtrack/scenarios.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack::app {
namespace {

struct SimulateOptions : ScenarioOptions {
  std::string scenario;
  std::string output;
  bool ideal = false;
  bool truth_only = false;
  std::optional<std::uint64_t> seed;
  std::string preview;
};

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  std::string scenario_help = "the scenario:";
  for (const ScenarioEntry& entry : Scenarios()) {
    scenario_help += "\n  ";
    scenario_help += entry.name;
    scenario_help += ": ";
    scenario_help += entry.help;
  }
  CLI::App* simulate = app.add_subcommand("simulate", "Simulate a Kinect v1 sequence with ground truth (BOP format)");
  simulate->add_option("SCENARIO", options->scenario, scenario_help)->required();
  simulate->add_option("-o,--output", options->output, "the dataset folder to create (must be new or empty)")->required();
  simulate->add_option("--object", options->objects,
                       "mug or duck (built in), or a model file; repeat for several (default: the scenario's)");
  simulate->add_flag("--ideal", options->ideal, "an ideal sensor: every effect of the sensor model off");
  simulate->add_option("--seed", options->seed, "seed of the sensor noise (sim.kinect.seed)");
  simulate->add_option("--set", options->settings,
                       "stage.name=value for the scenario's stage, sim.render or sim.kinect (see touchtrack params sim)");
  simulate->add_flag("--truth-only", options->truth_only,
                     "write the ground truth and metadata (models/, scene_gt.json, frames.json, scene_camera.json, touch_gt.json) "
                     "but no images; the frames are streamed by track --input sim://SCENARIO --sim-scene N --sim-unpaced");
  simulate->add_option("--preview", options->preview,
                       "a PNG contact sheet of the first scene's first, middle and last frames (colour | false-colour depth)");
  simulate->callback([options] {
    const ScenarioEntry* entry = &FindScenario(options->scenario, "simulate");
    const std::filesystem::path output(options->output);
    if (options->truth_only && !options->preview.empty()) {
      throw Error("--preview: shows images, and --truth-only writes none; expected one of the two");
    }
    RequireNewOrEmptyFolder(output);

    ScenarioWriteOptions write;
    write.sensor = options->ideal ? KinectSensorParams::Ideal() : KinectSensorParams{};
    if (options->seed) write.sensor.seed = *options->seed;
    write.write_images = !options->truth_only;
    const std::unique_ptr<Scenario> scenario = entry->build(*options, write.render, write.sensor);

    const int n_first = scenario->scenes().front().n_frames;
    const auto in_preview = [n_first](int index) { return index == 0 || index == n_first / 2 || index == n_first - 1; };
    std::vector<RgbdFrame> preview_frames;
    if (!options->preview.empty()) {
      write.on_frame = [&](std::size_t scene, int index, const RgbdFrame& frame) {
        if (scene == 0 && in_preview(index)) preview_frames.push_back(frame);
      };
    }
    const ScenarioWriteResult result = WriteScenario(*scenario, output, write);
    if (!options->preview.empty()) {
      const DepthRange range = PreviewDepthRange(preview_frames.front());  // the first frame's, for all
      SaveColorPng(options->preview, ContactSheet(preview_frames, range.near_m, range.far_m));
    }
    const double ms_per_frame = 1000.0 * result.seconds / static_cast<double>(std::max<std::size_t>(1, result.n_frames));
    if (options->truth_only) {
      std::printf("wrote the ground truth of %zu frames of '%s' in %zu scene%s to %s (models/, test/; no images), "
                  "%.3f ms a frame\n",
                  result.n_frames, options->scenario.c_str(), result.n_scenes, result.n_scenes == 1 ? "" : "s",
                  output.string().c_str(), ms_per_frame);
    } else {
      std::printf("wrote %zu frames of '%s' in %zu scene%s to %s (models/, test/), %.1f ms a frame with writing\n",
                  result.n_frames, options->scenario.c_str(), result.n_scenes, result.n_scenes == 1 ? "" : "s",
                  output.string().c_str(), ms_per_frame);
    }
    if (!options->preview.empty()) std::printf("wrote the preview %s\n", options->preview.c_str());
  });
}

}  // namespace touchtrack::app
