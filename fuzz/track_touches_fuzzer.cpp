// Fuzzes ReadTrackTouches (eval/touch_eval.h), eval-touch's reader of `track --out` JSON
// lines, for objects 1 and 2, then evaluates what it read against a small fixed ground truth
// as `touchtrack eval-touch` does.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_input.h"
#include "touchtrack/eval/touch_eval.h"

namespace {

// Two sphere zones, two trials over frames 0..19 and every frame of them.
touchtrack::TouchTruth SmallTruth() {
  touchtrack::TouchTruth truth;
  truth.participant = 1;
  truth.n_zones = 2;
  truth.zones = touchtrack::ZoneSet({{1, "zone 1", touchtrack::SphereZone{Eigen::Vector3f(0.04F, 0.0F, 0.05F), 0.02F}},
                                     {2, "zone 2", touchtrack::SphereZone{Eigen::Vector3f(-0.04F, 0.0F, 0.05F), 0.02F}}});
  for (int t = 0; t < 2; ++t) {
    touchtrack::TouchTrial trial;
    trial.trial_index = t;
    trial.zone_id = t + 1;
    trial.start_im_id = 10 * t;
    trial.touch_start_im_id = 10 * t + 3;
    trial.touch_end_im_id = 10 * t + 7;
    trial.end_im_id = 10 * t + 10;
    truth.trials.push_back(trial);
  }
  for (int i = 0; i < 20; ++i) {
    touchtrack::TouchTruthFrame frame;
    frame.im_id = i;
    frame.timestamp_s = i / 30.0;
    frame.trial_index = i / 10;
    frame.instructed_zone_id = i / 10 + 1;
    frame.touching = i % 10 >= 3 && i % 10 < 7;
    frame.hovering = i % 10 == 2;
    if (frame.touching) {
      frame.touched_zone_id = frame.instructed_zone_id;
      frame.contact_model_m = Eigen::Vector3f(i < 10 ? 0.04F : -0.04F, 0.0F, 0.05F);
    }
    truth.frames.push_back(frame);
  }
  return truth;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("track_touches");
  static const touchtrack::TouchTruth truth = SmallTruth();
  const std::filesystem::path file = scratch.path() / "track.jsonl";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  for (const int object_id : {1, 2}) {
    touchtrack::fuzz::ExpectCleanOutcome([&] {
      touchtrack::TouchEvalScene scene;
      scene.detected = touchtrack::ReadTrackTouches(file, object_id);
      scene.truth = truth;
      (void)touchtrack::EvaluateTouches({scene});
    });
  }
  return 0;
}
