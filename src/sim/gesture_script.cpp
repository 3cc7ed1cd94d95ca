#include "touchtrack/sim/gesture_script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"
#include "easing.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;

using sim_detail::Ease;

// How long after a movement ends its gesture may still come: the interpreter's time to live
// and the tracker's settling.
double SettleS(const GestureParams& gestures) { return static_cast<double>(gestures.time_to_live_s) + 0.5; }

}  // namespace

GestureScriptScenario::GestureScriptScenario(ScenarioModel model, const GestureScriptParams& params,
                                             const GestureParams& gestures)
    : models_{std::move(model)}, params_(params) {
  CheckParamRanges(params_);
  const Mesh& mesh = models_.front().mesh_m;
  if (mesh.vertices.empty()) throw Error("simulate gestures: the object has no vertices");
  const AxisAlignedBox box = BoundingBox(mesh.vertices);
  model_bottom_m_ = box.min.z();
  for (const Eigen::Vector3f& v : mesh.vertices) {
    if (v.z() < model_bottom_m_ + 0.005F) model_half_width_m_ = std::max(model_half_width_m_, v.head<2>().norm());
  }
  world_T_camera_ = LookAt(Eigen::Vector3f(0.0F, -params.distance_m, params.camera_height_m),
                           Eigen::Vector3f(0.0F, 0.0F, 0.5F * box.Size().z()));
  camera_T_world_ = world_T_camera_.inverse();
  table_.n_camera = camera_T_world_.linear() * Eigen::Vector3f::UnitZ();
  table_.d_m = table_.n_camera.dot(camera_T_world_.translation());

  // The script: each movement, then what the interpreter should say about it.
  const double settle_s = SettleS(gestures);
  const auto expect = [&](GestureType type, int direction, int count) {
    for (int i = 0; i < count; ++i) script_.push_back({type, direction, segments_.back().start_s, segments_.back().end_s + settle_s});
  };
  // Rotation steps counted as the interpreter counts them: from where the last step left the turn.
  const float step_deg = gestures.rotation_step_deg;
  const int steps_up = static_cast<int>(std::floor(params.turn_deg / step_deg));
  const float reference_deg = static_cast<float>(steps_up) * step_deg;
  const int steps_back = static_cast<int>(std::floor((reference_deg - (params.turn_deg - params.turn_back_deg)) / step_deg));

  Placement at{params.yaw_deg * kDegToRad, 0.0F, 0.0F};
  const auto turn_s = [&](float angle_deg) { return 1.5 * static_cast<double>(angle_deg / params.turn_speed_deg_s); };
  AddSegment(params.still_s, at);
  at.yaw_rad += params.turn_deg * kDegToRad;
  AddSegment(turn_s(params.turn_deg), at);
  expect(GestureType::kRotate, +1, steps_up);
  AddSegment(params.still_s, at);
  at.yaw_rad -= params.turn_back_deg * kDegToRad;
  AddSegment(turn_s(params.turn_back_deg), at);
  expect(GestureType::kRotate, -1, steps_back);
  AddSegment(params.still_s, at);

  const auto lean_and_back = [&](float angle_deg, float move_s, GestureType type) {
    at.lean_rad = angle_deg * kDegToRad;
    AddSegment(move_s, at);
    expect(type, 0, 1);
    AddSegment(params.hold_s, at);
    at.lean_rad = 0.0F;
    AddSegment(move_s, at);
    expect(GestureType::kUpright, 0, 1);
    AddSegment(params.still_s, at);
  };
  lean_and_back(params.tilt_deg, params.move_s, GestureType::kTilt);
  at.height_m = params.lift_m;
  AddSegment(params.move_s, at);
  expect(GestureType::kLift, 0, 1);
  AddSegment(params.hold_s, at);
  at.height_m = 0.0F;
  AddSegment(params.move_s, at);
  expect(GestureType::kPutDown, 0, 1);
  AddSegment(params.still_s, at);
  lean_and_back(params.flip_deg, params.flip_move_s, GestureType::kFlip);

  const int n_frames = static_cast<int>(std::ceil(segments_.back().end_s * static_cast<double>(params.rate_hz)));
  scenes_.push_back({1, n_frames, params.rate_hz, models_.front().name + " turned, tilted, lifted and flipped on a script"});
}

void GestureScriptScenario::AddSegment(double duration_s, const Placement& to) {
  const double start_s = segments_.empty() ? 0.0 : segments_.back().end_s;
  const Placement from = segments_.empty() ? to : segments_.back().to;
  segments_.push_back({start_s, start_s + duration_s, from, to});
}

GestureScriptScenario::Placement GestureScriptScenario::PlacementAt(double t_s) const {
  const auto segment = std::find_if(segments_.begin(), segments_.end(), [&](const Segment& s) { return t_s < s.end_s; });
  if (segment == segments_.end()) return segments_.back().to;
  const double length_s = segment->end_s - segment->start_s;
  const float f = length_s > 0.0 ? Ease(static_cast<float>((t_s - segment->start_s) / length_s)) : 1.0F;
  const auto mix = [f](float a, float b) { return a + f * (b - a); };
  return {mix(segment->from.yaw_rad, segment->to.yaw_rad), mix(segment->from.lean_rad, segment->to.lean_rad),
          mix(segment->from.height_m, segment->to.height_m)};
}

Pose GestureScriptScenario::CameraFromModel(double t_s) const {
  const Placement p = PlacementAt(t_s);
  // Tipped about the bottom edge on the camera's left (−x of the world), lifted, turned
  // about the vertical, the model's bottom on the table.
  const Eigen::Vector3f pivot_world(-model_half_width_m_, 0.0F, 0.0F);
  Pose world_T_model = Pose::Identity();
  world_T_model.translate(pivot_world);
  world_T_model.rotate(Eigen::AngleAxisf(-p.lean_rad, Eigen::Vector3f::UnitY()));
  world_T_model.translate(Eigen::Vector3f(-pivot_world.x(), 0.0F, p.height_m));
  world_T_model.rotate(Eigen::AngleAxisf(p.yaw_rad, Eigen::Vector3f::UnitZ()));
  world_T_model.translate(Eigen::Vector3f(0.0F, 0.0F, -model_bottom_m_));
  return camera_T_world_ * world_T_model;
}

void GestureScriptScenario::Frame(std::size_t /*scene*/, int frame_index, ScenarioFrame& frame) const {
  const ScenarioModel& model = models_.front();
  frame.timestamp_s = static_cast<double>(frame_index) / static_cast<double>(params_.rate_hz);
  const Pose camera_T_model = CameraFromModel(frame.timestamp_s);
  frame.objects.assign({SceneObject{&model.mesh_m, camera_T_model, Rgb8{128, 128, 128}, model.obj_id}});
  frame.planes.assign({table_});
  frame.truth.assign({GroundTruthPose{model.obj_id, camera_T_model}});
  frame.light_camera_m.reset();
}

void GestureScriptScenario::WriteSceneExtras(std::size_t /*scene*/, const std::filesystem::path& scene_folder) const {
  nlohmann::json gestures = nlohmann::json::array();
  for (const ScriptedGesture& g : script_) {
    nlohmann::json entry = {{"type", std::string(GestureTypeName(g.type))}, {"start_s", g.start_s}, {"end_s", g.end_s}};
    if (g.type == GestureType::kRotate) entry["direction"] = g.direction;
    gestures.push_back(std::move(entry));
  }
  const nlohmann::json document = {{"format", "touchtrack-gestures-gt"}, {"version", 1},
                                   {"obj_id", models_.front().obj_id}, {"gestures", gestures}};
  const std::filesystem::path path = scene_folder / "gestures_gt.json";
  std::ofstream out(path);
  out << document.dump(2) << '\n';
  if (!out) throw FileError(path, "could not be written");
}

std::unique_ptr<Scenario> MakeGestureScriptScenario(ScenarioModel model, const GestureScriptParams& params) {
  return std::make_unique<GestureScriptScenario>(std::move(model), params);
}

}  // namespace touchtrack
