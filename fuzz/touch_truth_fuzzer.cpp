// Fuzzes ReadTouchTruth (io/touch_truth.h) on touch_gt.json, then evaluates a small fixed
// detection against what it read, as `touchtrack eval-touch` does (eval/touch_eval.h).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_input.h"
#include "touchtrack/eval/touch_eval.h"
#include "touchtrack/io/touch_truth.h"

namespace {

// Frames 0..9, touching zone 1 in frames 3..6 with a touch_down at 3 and a touch_up at 7.
std::vector<touchtrack::TouchFrameRecord> SmallDetection() {
  std::vector<touchtrack::TouchFrameRecord> frames;
  for (int i = 0; i < 10; ++i) {
    touchtrack::TouchFrameRecord frame;
    frame.frame = i;
    frame.timestamp_s = i / 30.0;
    frame.touching = i >= 3 && i < 7;
    if (frame.touching) {
      frame.zone_id = 1;
      frame.contact_model_m = Eigen::Vector3f(0.04F, 0.0F, 0.05F);
    }
    if (i == 3) frame.events.push_back({touchtrack::TouchEventType::kDown, 1, frame.contact_model_m, 0.0});
    if (i == 7) frame.events.push_back({touchtrack::TouchEventType::kUp, 1, std::nullopt, 0.13});
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("touch_truth");
  static const std::vector<touchtrack::TouchFrameRecord> detected = SmallDetection();
  const std::filesystem::path file = scratch.path() / "touch_gt.json";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] {
    touchtrack::TouchEvalScene scene;
    scene.truth = touchtrack::ReadTouchTruth(file);
    for (const touchtrack::TouchTruthFrame& frame : scene.truth.frames) {
      (void)scene.truth.zones.ZoneIdAt(frame.fingertip_tip_model_m);
    }
    scene.detected = detected;
    (void)touchtrack::EvaluateTouches({scene});
  });
  return 0;
}
