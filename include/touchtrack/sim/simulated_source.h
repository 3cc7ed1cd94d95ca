// A scenario played as a live source (io/frame_source.h): frames simulated one by one and,
// when paced, delivered at the scene's rate as a camera would (`record --input sim://NAME`),
// so that recording and the frame loop can be tested without a device.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string_view>

#include "touchtrack/core/params.h"

#include "touchtrack/io/frame_source.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

// How a simulated camera misbehaves, for fault tests (`--set sim.source.fail_after_frames=N`).
struct SimSourceParams {
  static constexpr std::string_view kStage = "sim.source";

  int fail_after_frames = 0;  // > 0: the source throws, like an unplugged camera, when asked for frame N + 1

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("fail_after_frames", fail_after_frames, ParamRange{0, 100000000},
      "0: never; N: after N frames the source fails as an unplugged camera does (fault tests)");
  }
};

// `scenario` as it is, or (fail_after_frames > 0) wrapped so that asking it for frame N of
// any scene throws Error("sim://NAME: the simulated camera stopped delivering frames after N
// frames (sim.source.fail_after_frames); unplugged?"), as a live camera that stops does.
[[nodiscard]] std::unique_ptr<Scenario> WithSourceFaults(std::unique_ptr<Scenario> scenario, const SimSourceParams& params);

class SimulatedSource final : public FrameSource {
 public:
  // Plays scene `scene` of `scenario` (which it keeps). Throws Error for a scene it does not have.
  SimulatedSource(std::unique_ptr<Scenario> scenario, std::size_t scene, const RenderParams& render,
                  const KinectSensorParams& sensor, bool paced);

  [[nodiscard]] const FrameSourceInfo& info() const override { return info_; }
  // The next frame, at its time when paced; nullopt after the scene's last frame.
  [[nodiscard]] std::optional<RgbdFrame> Next() override;

 private:
  std::unique_ptr<Scenario> scenario_;
  std::size_t scene_;
  FrameSimulator simulator_;
  ScenarioFrame world_;
  bool paced_;
  int next_ = 0;
  std::chrono::steady_clock::time_point start_;
  FrameSourceInfo info_;
};

}  // namespace touchtrack
