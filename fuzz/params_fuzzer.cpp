// Fuzzes the parameter settings of the command line (apps/touchtrack/param_settings.h and
// core/params.h): each line of the input is one `--set` string, "stage.name=value", applied
// to every stage's Params; then each line is applied as a bare "name=value" to one stage, the
// way `generate --set` does, and the stages' ranges are checked.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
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
#include "touchtrack/param_settings.h"

namespace {

std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.emplace_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace touchtrack;
  const std::vector<std::string> settings = Lines(fuzz::AsText(data, size));
  fuzz::ExpectCleanOutcome([&] {
    UnprojectParams unproject;
    PcaNormalParams pca;
    PlaneFromPixelsParams plane_from_pixels;
    GroundPlaneParams ground_plane;
    PrepareParams prepare;
    DetectParams detect;
    IcpParams icp;
    TrackerParams tracker;
    ThesisTrackerParams thesis_tracker;
    TouchParams touch;
    ThesisTouchParams thesis_touch;
    TouchEventParams touch_events;
    GestureParams gestures;
    OscParams osc;
    MugParams mug;
    DuckParams duck;
    HandParams hand;
    RenderParams render;
    KinectSensorParams kinect;
    StaticSceneParams static_scene;
    TrackStudyParams track_study;
    StressParams stress;
    TouchStudyParams touch_study;
    app::ApplyStageSettings(settings, "--set", unproject, pca, plane_from_pixels, ground_plane, prepare, detect, icp,
                            tracker, thesis_tracker, touch, thesis_touch, touch_events, gestures, osc, mug, duck, hand,
                            render, kinect, static_scene, track_study, stress, touch_study);
    CheckParamRanges(unproject);
    CheckParamRanges(detect);
    CheckParamRanges(touch);
    CheckParamRanges(render);
  });
  fuzz::ExpectCleanOutcome([&] {
    MugParams mug;
    app::ApplyParamSettings(mug, settings, "--set");
    CheckParamRanges(mug);
  });
  return 0;
}
