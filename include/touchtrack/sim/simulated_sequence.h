// One scene of a scenario read as a recorded sequence (io/sequence.h): every frame in
// order, simulated when it is read (no images on disk), with its ground truth. The frames,
// timestamps and poses are those `touchtrack simulate` writes for that scene (WriteScenario:
// the same FrameSimulator and per-scene sensor seed), so tracking the stream gives what
// tracking the written scene folder gives, without the PNG encoding and decoding.
//
//   SimulatedSequence scene(std::move(scenario), /*scene=*/0, render, sensor);
//   FramePrefetcher frames(scene);  // simulates ahead on its thread, like decoding
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

class SimulatedSequence final : public SequenceReader {
 public:
  // Scene `scene` (0-based position in scenario->scenes()) of `scenario`, which it keeps;
  // `render` and `sensor` as given to WriteScenario (the scene's sensor is SensorFor(scene)).
  // Throws Error for a scene the scenario does not have.
  SimulatedSequence(std::unique_ptr<Scenario> scenario, std::size_t scene, const RenderParams& render,
                    const KinectSensorParams& sensor);

  // path is "sim://NAME/NNNNNN" (the scene folder simulate would write: its number is the scene id).
  [[nodiscard]] const SequenceInfo& info() const override { return info_; }
  // Simulates that frame. Any position in any order gives the same frame (the only state the
  // simulator carries between frames, a moving light, is set for each frame from the
  // scenario's); sequential reads are what the frame loop does.
  [[nodiscard]] RgbdFrame ReadFrame(std::size_t position) override;
  [[nodiscard]] double TimestampS(std::size_t position) const override;
  // The scenario's camera_T_model of its models, as scene_gt.json holds them (BopStoredPose).
  [[nodiscard]] std::vector<GroundTruthPose> ObjectGroundTruth(std::size_t position) const override;
  [[nodiscard]] std::optional<Pose> CameraGroundTruth(std::size_t /*position*/) const override { return std::nullopt; }

 private:
  std::unique_ptr<Scenario> scenario_;
  std::size_t scene_;
  FrameSimulator simulator_;
  ScenarioFrame world_;  // reused between frames
  SequenceInfo info_;
  std::vector<double> timestamps_s_;                       // per frame, from the scenario
  std::vector<std::vector<GroundTruthPose>> truth_;        // per frame
  std::vector<Eigen::Vector3f> light_camera_m_;            // per frame: the light WriteScenario's simulator has then
};

}  // namespace touchtrack
