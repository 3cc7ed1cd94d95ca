// Live sources by URI, for the commands that run on them (`record`, `track`): cameras
// (openni2://, freenect://, io/frame_source.h) and the simulator played in real time
// (sim://SCENARIO, sim/simulated_source.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "touchtrack/io/frame_source.h"
#include "touchtrack/scenarios.h"

namespace touchtrack::app {

// Whether `uri` names a live source: sim://…, openni2://…, freenect://….
[[nodiscard]] bool IsLiveSourceUri(std::string_view uri);

// Opens it; `calibration` (a camera.json) replaces a camera's intrinsics, `scenario` builds
// sim:// scenarios. Throws Error naming `flag` for anything that is not a live source.
[[nodiscard]] std::unique_ptr<FrameSource> OpenLiveSource(const std::string& uri, const std::optional<std::string>& calibration,
                                                          const ScenarioOptions& scenario, std::string_view flag = "--input");

// A source read on a background thread that keeps only the newest frame: a frame loop
// slower than the source gets the latest frame (older ones are dropped and counted), as a
// camera's consumer should; the source's own work (simulation, decoding) overlaps the loop's.
class LatestFrameSource final : public FrameSource {
 public:
  explicit LatestFrameSource(std::unique_ptr<FrameSource> source);
  ~LatestFrameSource() override;
  LatestFrameSource(const LatestFrameSource&) = delete;
  LatestFrameSource& operator=(const LatestFrameSource&) = delete;

  [[nodiscard]] const FrameSourceInfo& info() const override;
  // The newest frame not yet returned, waiting for one; nullopt once the source has ended.
  // Rethrows the source's Error.
  [[nodiscard]] std::optional<RgbdFrame> Next() override;
  [[nodiscard]] std::size_t n_dropped() const;

 private:
  struct Shared;
  std::unique_ptr<FrameSource> source_;
  std::shared_ptr<Shared> shared_;
};

}  // namespace touchtrack::app
