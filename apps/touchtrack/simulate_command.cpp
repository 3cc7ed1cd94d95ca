// `touchtrack simulate <scenario> -o DIR`: a simulated Kinect v1 sequence with ground truth,
// written as a BOP dataset: DIR/models/ (the object, mm) and DIR/test/000001/ (the scene).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/image_file.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/preview.h"
#include "touchtrack/sim/scenario.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/static_scene.h"
#include "touchtrack/sim/stress_scenarios.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/sim/track_study.h"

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

ScenarioModel LoadObject(const std::string& object, int obj_id) {
  if (object == "mug") return {obj_id, "mug", MakeMug()};
  if (object == "duck") return {obj_id, "duck", MakeDuck()};
  const std::filesystem::path path(object);
  if (!std::filesystem::exists(path)) {
    throw Error("--object: '" + object + "' is neither a built-in object (mug, duck) nor an existing model file");
  }
  return {obj_id, path.stem().string(), LoadModel(path).mesh};
}

// The scenario's objects, obj_id 1, 2, … in the order given; `defaults` when none is given.
std::vector<ScenarioModel> LoadObjects(const std::vector<std::string>& objects, const std::vector<std::string>& defaults) {
  std::vector<ScenarioModel> models;
  for (const std::string& object : objects.empty() ? defaults : objects) {
    models.push_back(LoadObject(object, static_cast<int>(models.size()) + 1));
  }
  return models;
}

struct SimulateOptions {
  std::string scenario;
  std::string output;
  std::vector<std::string> objects;
  bool ideal = false;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> settings;
  std::string preview;
};

// One entry per scenario: its name, a line of help, and how to build it from the options
// (its own parameter stage and the renderer's and sensor's take --set).
struct ScenarioEntry {
  std::string_view name;
  std::string_view help;
  std::function<std::unique_ptr<Scenario>(const SimulateOptions&, RenderParams&, KinectSensorParams&)> build;
};

std::string_view StressHelp(StressKind kind) {
  switch (kind) {
    case StressKind::kFastMotion: return "the object slides fast, spins, is lifted and tilted";
    case StressKind::kHandOcclusion: return "a hand sweeps down between the camera and the object";
    case StressKind::kLeaveView: return "the object slides out of the view and comes back turned";
    case StressKind::kClutter: return "boxes and another object stand around the object";
    case StressKind::kLighting: return "the light circles the scene and the sensor's gain drifts";
  }
  return "";
}

std::vector<ScenarioEntry> MakeScenarios() {
  std::vector<ScenarioEntry> scenarios = {
      {"static", "one object still on a table",
       [](const SimulateOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         StaticSceneParams params;
         ApplyStageSettings(o.settings, "--set", params, render, sensor);
         std::vector<ScenarioModel> models = LoadObjects(o.objects, {"mug"});
         if (models.size() != 1) throw Error("simulate static: takes one --object, not " + std::to_string(models.size()));
         return MakeStaticScenario(std::move(models.front()), params);
       }},
      {"track-study", "the thesis' chapter 4: objects on a toy train around an oval track, motion-capture truth",
       [](const SimulateOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         TrackStudyParams params;
         ApplyStageSettings(o.settings, "--set", params, render, sensor);
         return std::make_unique<TrackStudyScenario>(LoadObjects(o.objects, {"mug", "duck"}), params);
       }},
      {"touch-study", "the thesis' chapter 5: a mug with 1, 2, 4, 6 zones, 16 participants touching each zone 10 times",
       [](const SimulateOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         if (!o.objects.empty()) throw Error("simulate touch-study: uses the built-in mug (its zones are on it); no --object");
         TouchStudyParams params;
         MugParams mug;
         HandParams hand;
         ApplyStageSettings(o.settings, "--set", params, mug, hand, render, sensor);
         return MakeTouchStudyScenario(params, mug, hand);
       }},
  };
  for (const StressKind kind : AllStressKinds()) {
    scenarios.push_back({StressScenarioName(kind), StressHelp(kind),
                         [kind](const SimulateOptions& o, RenderParams& render,
                                KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
                           StressParams params;
                           ApplyStageSettings(o.settings, "--set", params, render, sensor);
                           std::vector<ScenarioModel> models = LoadObjects(o.objects, {"mug"});
                           if (models.size() != 1) {
                             throw Error("simulate " + std::string(StressScenarioName(kind)) + ": takes one --object, not " +
                                         std::to_string(models.size()));
                           }
                           return MakeStressScenario(kind, std::move(models.front()), params);
                         }});
  }
  return scenarios;
}

const std::vector<ScenarioEntry>& Scenarios() {
  static const std::vector<ScenarioEntry> scenarios = MakeScenarios();
  return scenarios;
}

std::string ScenarioNames() {
  std::string names;
  for (const ScenarioEntry& entry : Scenarios()) {
    if (!names.empty()) names += ", ";
    names += entry.name;
  }
  return names;
}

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
  simulate->add_option("--preview", options->preview,
                       "a PNG contact sheet of the first scene's first, middle and last frames (colour | false-colour depth)");
  simulate->callback([options] {
    const auto entry = std::find_if(Scenarios().begin(), Scenarios().end(),
                                    [&](const ScenarioEntry& e) { return e.name == options->scenario; });
    if (entry == Scenarios().end()) {
      throw Error("simulate: '" + options->scenario + "' is not a scenario; expected one of " + ScenarioNames());
    }
    const std::filesystem::path output(options->output);
    RequireNewOrEmptyFolder(output);

    ScenarioWriteOptions write;
    write.sensor = options->ideal ? KinectSensorParams::Ideal() : KinectSensorParams{};
    if (options->seed) write.sensor.seed = *options->seed;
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
    std::printf("wrote %zu frames of '%s' in %zu scene%s to %s (models/, test/), %.1f ms a frame with writing\n",
                result.n_frames, options->scenario.c_str(), result.n_scenes, result.n_scenes == 1 ? "" : "s",
                output.string().c_str(), 1000.0 * result.seconds / static_cast<double>(std::max<std::size_t>(1, result.n_frames)));
    if (!options->preview.empty()) std::printf("wrote the preview %s\n", options->preview.c_str());
  });
}

}  // namespace touchtrack::app
