// The simulated scenarios by name, for the commands that make frames (`simulate` writes
// them as a dataset, `record --input sim://NAME` plays them in real time), and the rule that
// a recording is never written over.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/renderer.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack::app {

// Throws FileError unless `folder` is new or an empty folder (nothing is overwritten).
void RequireNewOrEmptyFolder(const std::filesystem::path& folder);

// What a scenario is built from: --object and --set.
struct ScenarioOptions {
  std::vector<std::string> objects;
  std::vector<std::string> settings;
};

// One entry per scenario: its name, a line of help, whether --object chooses its objects
// (touch-study has its own mug), and how to build it from the options (its own parameter
// stage and the renderer's and sensor's take --set).
struct ScenarioEntry {
  std::string_view name;
  std::string_view help;
  bool takes_objects = true;
  std::function<std::unique_ptr<Scenario>(const ScenarioOptions&, RenderParams&, KinectSensorParams&)> build;
};

[[nodiscard]] const std::vector<ScenarioEntry>& Scenarios();
// The entry called `name`; throws Error naming `what` and listing the scenarios otherwise.
[[nodiscard]] const ScenarioEntry& FindScenario(std::string_view name, std::string_view what);

}  // namespace touchtrack::app
