// Live sources by URI, for the commands that run on them (`record`, `track`): cameras
// (openni2://, freenect://, io/frame_source.h) and the simulator played in real time
// (sim://SCENARIO, sim/simulated_source.h); and a sim:// scene read as a recorded sequence
// instead (`track --sim-unpaced`, sim/simulated_sequence.h).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "touchtrack/io/frame_source.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/scenarios.h"

namespace touchtrack::app {

// Whether `uri` names a live source: sim://…, openni2://…, freenect://….
[[nodiscard]] bool IsLiveSourceUri(std::string_view uri);

// Whether `uri` names a simulated scenario: sim://….
[[nodiscard]] bool IsSimulatedUri(std::string_view uri);
// Whether the scenario of the sim:// `uri` takes --object (track gives it its --model's);
// throws Error naming `flag` for an unknown scenario.
[[nodiscard]] bool SimulatedScenarioTakesObjects(std::string_view uri, std::string_view flag = "--input");

// Opens it; `calibration` (a camera.json) replaces a camera's intrinsics, `scenario` builds
// sim:// scenarios, of which the scene numbered `sim_scene_id` (1, 2, …: test/NNNNNN of
// `simulate`) is played. Throws Error naming `flag` for anything that is not a live source
// (naming --sim-scene for a scene the scenario does not have).
[[nodiscard]] std::unique_ptr<FrameSource> OpenLiveSource(const std::string& uri, const std::optional<std::string>& calibration,
                                                          const ScenarioOptions& scenario, int sim_scene_id = 1,
                                                          std::string_view flag = "--input");

// The scene numbered `scene_id` of the sim:// `uri` as a recorded sequence: every frame in
// order, as fast as it is read, with its ground truth, exactly the frames and poses that
// `touchtrack simulate` with the same --set writes to test/NNNNNN. Throws Error naming
// --sim-scene for a scene the scenario does not have.
[[nodiscard]] std::unique_ptr<SequenceReader> OpenSimulatedSequence(const std::string& uri, const ScenarioOptions& scenario,
                                                                    int scene_id, std::string_view flag = "--input");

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
