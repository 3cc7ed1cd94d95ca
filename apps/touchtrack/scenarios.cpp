#include "touchtrack/scenarios.h"

#include <algorithm>
#include <string>

#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/sim/gesture_script.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/simulated_source.h"
#include "touchtrack/sim/static_scene.h"
#include "touchtrack/sim/stress_scenarios.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/sim/track_study.h"

namespace touchtrack::app {
namespace {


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
      {"static", "one object still on a table", true,
       [](const ScenarioOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         StaticSceneParams params;
         SimSourceParams source;
         ApplyStageSettings(o.settings, "--set", params, render, sensor, source);
         std::vector<ScenarioModel> models = LoadObjects(o.objects, {"mug"});
         if (models.size() != 1) throw Error("simulate static: takes one --object, not " + std::to_string(models.size()));
         return WithSourceFaults(MakeStaticScenario(std::move(models.front()), params), source);
       }},
      {"track-study", "the thesis' chapter 4: objects on a toy train around an oval track, motion-capture truth", true,
       [](const ScenarioOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         TrackStudyParams params;
         SimSourceParams source;
         ApplyStageSettings(o.settings, "--set", params, render, sensor, source);
         return WithSourceFaults(std::make_unique<TrackStudyScenario>(LoadObjects(o.objects, {"mug", "duck"}), params), source);
       }},
      {"touch-study", "the thesis' chapter 5: a mug with 1, 2, 4, 6 zones, 16 participants touching each zone 10 times", false,
       [](const ScenarioOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         if (!o.objects.empty()) throw Error("simulate touch-study: uses the built-in mug (its zones are on it); no --object");
         TouchStudyParams params;
         MugParams mug;
         HandParams hand;
         SimSourceParams source;
         ApplyStageSettings(o.settings, "--set", params, mug, hand, render, sensor, source);
         return WithSourceFaults(MakeTouchStudyScenario(params, mug, hand), source);
       }},
  };
  scenarios.push_back(
      {"gestures", "an object turned in 15° steps and back, tilted, lifted and flipped on a script (issue 7)", true,
       [](const ScenarioOptions& o, RenderParams& render, KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
         GestureScriptParams params;
         SimSourceParams source;
         ApplyStageSettings(o.settings, "--set", params, render, sensor, source);
         std::vector<ScenarioModel> models = LoadObjects(o.objects, {"mug"});
         if (models.size() != 1) throw Error("simulate gestures: takes one --object, not " + std::to_string(models.size()));
         return WithSourceFaults(MakeGestureScriptScenario(std::move(models.front()), params), source);
       }});
  for (const StressKind kind : AllStressKinds()) {
    scenarios.push_back({StressScenarioName(kind), StressHelp(kind), true,
                         [kind](const ScenarioOptions& o, RenderParams& render,
                                KinectSensorParams& sensor) -> std::unique_ptr<Scenario> {
                           StressParams params;
                           SimSourceParams source;
                           ApplyStageSettings(o.settings, "--set", params, render, sensor, source);
                           std::vector<ScenarioModel> models = LoadObjects(o.objects, {"mug"});
                           if (models.size() != 1) {
                             throw Error("simulate " + std::string(StressScenarioName(kind)) + ": takes one --object, not " +
                                         std::to_string(models.size()));
                           }
                           return WithSourceFaults(MakeStressScenario(kind, std::move(models.front()), params), source);
                         }});
  }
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

// A recording is never overwritten: the output folder must be new or empty.
void RequireNewOrEmptyFolder(const std::filesystem::path& folder) {
  if (!std::filesystem::exists(folder)) return;
  if (!std::filesystem::is_directory(folder)) throw FileError(folder, "exists and is not a folder; expected a new folder");
  if (!std::filesystem::is_empty(folder)) {
    throw FileError(folder, "exists and is not empty; expected a new or empty folder (nothing is overwritten)");
  }
}

const std::vector<ScenarioEntry>& Scenarios() {
  static const std::vector<ScenarioEntry> scenarios = MakeScenarios();
  return scenarios;
}

const ScenarioEntry& FindScenario(std::string_view name, std::string_view what) {
  const auto entry = std::find_if(Scenarios().begin(), Scenarios().end(), [&](const ScenarioEntry& e) { return e.name == name; });
  if (entry == Scenarios().end()) {
    throw Error(std::string(what) + ": '" + std::string(name) + "' is not a scenario; expected one of " + ScenarioNames());
  }
  return *entry;
}

}  // namespace touchtrack::app
