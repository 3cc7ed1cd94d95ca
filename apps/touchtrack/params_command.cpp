// `touchtrack params [stage]`: every parameter of every stage with its default, range and
// meaning, derived from the stages' own Params structs (core/params.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/params.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/scene/normal_estimation.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/sim/hand_model.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"
#include "touchtrack/sim/renderer.h"
#include "touchtrack/sim/static_scene.h"
#include "touchtrack/sim/stress_scenarios.h"
#include "touchtrack/sim/touch_study.h"
#include "touchtrack/interpret/gestures.h"
#include "touchtrack/output/event_output.h"
#include "touchtrack/touch/touch.h"
#include "touchtrack/touch/touch_events.h"
#include "touchtrack/track/icp.h"
#include "touchtrack/track/thesis_tracker.h"
#include "touchtrack/track/tracker.h"
#include "touchtrack/sim/track_study.h"

namespace touchtrack::app {
namespace {

// Every stage's parameters, in pipeline order. A new stage adds its Params type here.
std::vector<ParamInfo> AllParams() {
  std::vector<ParamInfo> all;
  const auto append = [&all](std::vector<ParamInfo> infos) {
    all.insert(all.end(), infos.begin(), infos.end());
  };
  append(DescribeParams<UnprojectParams>());
  append(DescribeParams<PcaNormalParams>());
  append(DescribeParams<PlaneFromPixelsParams>());
  append(DescribeParams<GroundPlaneParams>());
  append(DescribeParams<PrepareParams>());
  append(DescribeParams<DetectParams>());
  append(DescribeParams<IcpParams>());
  append(DescribeParams<TrackerParams>());
  append(DescribeParams<ThesisTrackerParams>());
  append(DescribeParams<TouchParams>());
  append(DescribeParams<ThesisTouchParams>());
  append(DescribeParams<TouchEventParams>());
  append(DescribeParams<GestureParams>());
  append(DescribeParams<OscParams>());
  append(DescribeParams<MugParams>());
  append(DescribeParams<DuckParams>());
  append(DescribeParams<HandParams>());
  append(DescribeParams<RenderParams>());
  append(DescribeParams<KinectSensorParams>());
  append(DescribeParams<StaticSceneParams>());
  append(DescribeParams<TrackStudyParams>());
  append(DescribeParams<StressParams>());
  append(DescribeParams<TouchStudyParams>());
  return all;
}

}  // namespace

void AddParamsCommand(CLI::App& app) {
  auto stage = std::make_shared<std::string>();
  CLI::App* params = app.add_subcommand("params", "Every parameter: stage.name, type, default, range and meaning");
  params->add_option("stage", *stage, "only this stage (e.g. scene.unproject) or stages under a prefix (scene)");
  params->callback([stage] {
    std::vector<ParamInfo> shown;
    std::vector<std::string> stages;
    for (const ParamInfo& info : AllParams()) {
      if (stages.empty() || stages.back() != info.stage) stages.push_back(info.stage);
      const bool match = stage->empty() || info.stage == *stage || info.stage.starts_with(*stage + ".");
      if (match) shown.push_back(info);
    }
    if (shown.empty()) {
      std::string known;
      for (const std::string& s : stages) known += (known.empty() ? "" : ", ") + s;
      throw Error("params: '" + *stage + "' is not a stage; expected one of " + known);
    }
    std::string current;
    for (const ParamInfo& info : shown) {
      if (info.stage != current) {
        std::cout << (current.empty() ? "" : "\n") << "[" << info.stage << "]\n";
        current = info.stage;
      }
      std::cout << "  " << info.name << " (" << info.type << ", default " << info.default_value << ", range "
                << info.range << ")\n      " << info.doc << "\n";
    }
  });
}

}  // namespace touchtrack::app
