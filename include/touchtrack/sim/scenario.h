// A scenario: a scripted, deterministic set of scenes over time: what is where at every
// frame, and the ground truth to write beside the images. Generated frame by frame, so the
// demo can feed a scenario straight to the tracker and `touchtrack simulate` can write it
// as a BOP dataset (WriteScenario) without holding it in memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/io/sequence.h"
#include "touchtrack/sim/kinect_sensor.h"
#include "touchtrack/sim/renderer.h"

namespace touchtrack {

// Labels of scene parts that are not a scenario model (models use their obj_id ≥ 1).
inline constexpr std::int32_t kHandLabel = -3;
inline constexpr std::int32_t kClutterLabel = -4;

// An object whose pose is ground truth, written to the dataset's models/ folder.
struct ScenarioModel {
  int obj_id = 1;
  std::string name;  // "mug", "duck" or the model file's stem
  Mesh mesh_m;
};

// One scene of the scenario: one BOP scene folder test/NNNNNN.
struct ScenarioScene {
  int scene_id = 1;
  int n_frames = 0;
  double rate_hz = 30.0;
  std::string description;  // one line, e.g. "mug, start 60°, clockwise, 3 laps"
};

// What is in front of the camera at one frame. Reused between frames (cleared by Frame()).
struct ScenarioFrame {
  double timestamp_s = 0.0;
  std::vector<SceneObject> objects;      // models (label = obj_id), the hand, clutter
  std::vector<GroundPlane> planes;       // the floor or table, camera frame
  std::vector<GroundTruthPose> truth;    // camera_T_model of the scenario's models
  std::optional<Eigen::Vector3f> light_camera_m;  // overrides RenderParams' light position
};

class Scenario {
 public:
  virtual ~Scenario() = default;

  [[nodiscard]] virtual std::string_view name() const = 0;
  [[nodiscard]] virtual const std::vector<ScenarioModel>& models() const = 0;
  [[nodiscard]] virtual const std::vector<ScenarioScene>& scenes() const = 0;

  // Fills `frame` with the scene at `frame_index` of scenes()[scene] (0 ≤ frame_index < n_frames).
  // Deterministic: the same arguments give the same frame, in any order of calls.
  virtual void Frame(std::size_t scene, int frame_index, ScenarioFrame& frame) const = 0;

  // The sensor for scene `scene`: `sensor` with what the scenario changes (e.g. lighting)
  // and a seed of its own per scene, so scenes do not repeat each other's noise.
  [[nodiscard]] virtual KinectSensorParams SensorFor(std::size_t scene, const KinectSensorParams& sensor) const;

  // Ground truth beyond poses (touch_gt.json, motion-capture files), written once all of a
  // scene's frames are; and files that belong to the whole dataset. Nothing by default.
  virtual void WriteSceneExtras(std::size_t scene, const std::filesystem::path& scene_folder) const;
  virtual void WriteDatasetExtras(const std::filesystem::path& dataset_folder) const;
};

struct ScenarioWriteOptions {
  RenderParams render;
  KinectSensorParams sensor;
  int n_encoder_threads = 2;  // PNG encoding in the background (BopWriterOptions), 0: inline
  // false: the ground truth and metadata only (models/, scene_camera.json, scene_gt.json,
  // frames.json, the extras), nothing simulated, no images: a dataset to score a streamed
  // run against (SimulatedSequence gives the frames), in a fraction of the time.
  bool write_images = true;
  // Called after each frame is written (previews, progress); may be empty.
  std::function<void(std::size_t scene, int frame_index, const RgbdFrame& frame)> on_frame;
};

struct ScenarioWriteResult {
  std::size_t n_scenes = 0;
  std::size_t n_frames = 0;
  double seconds = 0.0;  // simulating and writing (or, without images, writing the ground truth)
};

// Writes the scenario as a BOP dataset: dataset/models/ and dataset/test/NNNNNN/ per scene
// (depth, rgb, scene_camera.json, scene_gt.json, frames.json), then the extras. on_frame is
// not called without images.
ScenarioWriteResult WriteScenario(const Scenario& scenario, const std::filesystem::path& dataset_folder,
                                  const ScenarioWriteOptions& options);

}  // namespace touchtrack
