// Frames of a simulated scenario for the tracker tests: one scene through the full Kinect
// v1 sensor model, frame by frame.
#pragma once
#include <cstdint>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack::testing {

// Frames of one scene of a scenario through the full sensor model, one at a time.
class ScenarioFrames {
 public:
  ScenarioFrames(const Scenario& scenario, std::uint64_t seed)
      : scenario_(scenario),
        simulator_(CameraIntrinsics::KinectV1(), RenderParams{}, scenario.SensorFor(0, WithSeed(seed))) {}

  [[nodiscard]] int size() const { return scenario_.scenes().front().n_frames; }
  const RgbdFrame& Frame(int i) {
    scenario_.Frame(0, i, world_);
    if (world_.light_camera_m) simulator_.set_light_camera_m(*world_.light_camera_m);
    simulator_.SimulateInto(world_.objects, world_.planes, i, world_.timestamp_s, frame_);
    return frame_;
  }
  [[nodiscard]] const ScenarioFrame& world() const { return world_; }

 private:
  static KinectSensorParams WithSeed(std::uint64_t seed) {
    KinectSensorParams sensor;
    sensor.seed = seed;
    return sensor;
  }
  const Scenario& scenario_;
  FrameSimulator simulator_;
  ScenarioFrame world_;
  RgbdFrame frame_;
};

}  // namespace touchtrack::testing
