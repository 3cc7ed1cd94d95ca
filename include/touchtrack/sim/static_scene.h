// The simplest scenario: one object resting on a table in front of the camera, still, for
// a number of frames (the sensor noise differs frame to frame). The first scenario of
// `touchtrack simulate`; the thesis' studies follow the same shape.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/sim/renderer.h"
#include "touchtrack/sim/scenario.h"

namespace touchtrack {

// world_T_camera of an OpenCV camera at `eye_world` looking at `target_world`, its image
// "up" (−y) towards `up_world` as far as possible.
[[nodiscard]] Pose LookAt(const Eigen::Vector3f& eye_world, const Eigen::Vector3f& target_world,
                          const Eigen::Vector3f& up_world = Eigen::Vector3f::UnitZ());

struct StaticSceneParams {
  static constexpr std::string_view kStage = "sim.static_scene";

  float distance_m = 1.0F;       // from the camera to the object, along the ground
  float camera_height_m = 0.5F;  // of the camera above the table
  float yaw_deg = 30.0F;         // the object's turn about the table's normal
  int n_frames = 30;
  float rate_hz = 30.0F;

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("distance_m", distance_m, ParamRange{0.2, 5.0}, "camera to object along the ground");
    v("camera_height_m", camera_height_m, ParamRange{0.0, 3.0}, "camera above the table");
    v("yaw_deg", yaw_deg, ParamRange{-360.0, 360.0}, "object's turn about the table normal");
    v("n_frames", n_frames, ParamRange{1, 100000}, "frames to simulate");
    v("rate_hz", rate_hz, ParamRange{1.0, 240.0}, "frame rate");
  }
};

// The world of the static scene: the camera pose, the table plane (in the camera frame)
// and the object's pose on it (model frame origin at the object's lowest point's level:
// the model's minimum z rests on the table).
struct StaticScene {
  Pose world_T_camera = Pose::Identity();
  Pose camera_T_model = Pose::Identity();
  GroundPlane table;
};
[[nodiscard]] StaticScene MakeStaticScene(const Mesh& model_m, const StaticSceneParams& params);

// The `static` scenario: one scene of `model` still on the table (obj_id of the model).
[[nodiscard]] std::unique_ptr<Scenario> MakeStaticScenario(ScenarioModel model, const StaticSceneParams& params);

}  // namespace touchtrack
