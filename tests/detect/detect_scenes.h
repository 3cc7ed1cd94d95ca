// Simulated detection scenes with ground truth, shared by the detection tests and
// bench/detect_bench.cpp: an object (mug or duck) at a random stable pose on a table, seen
// from 0.6–1.5 m at a random elevation and azimuth, among clutter (boxes of six sizes,
// optionally cylinders, and often the other object), with an occluder hiding up to max_occlusion of it, through the full
// Kinect v1 sensor model. Deterministic in the seed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/core/split_mix.h"
#include "touchtrack/detect/detector.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/eval/tracking_error.h"
#include "touchtrack/scene/ground_plane.h"
#include "touchtrack/sim/frame_simulator.h"
#include "touchtrack/sim/primitives.h"
#include "touchtrack/sim/renderer.h"
#include "touchtrack/sim/scenario.h"
#include "touchtrack/sim/static_scene.h"

namespace touchtrack::testing {

struct DetectSceneOptions {
  bool with_object = true;        // false: the same scene without the object (false-positive tests)
  float min_distance_m = 0.6F;    // camera to object
  float max_distance_m = 1.5F;
  float max_occlusion = 0.5F;     // the occluder is placed so that at most this much of the object is hidden
  int min_clutter = 2;            // boxes and cans on the table
  int max_clutter = 4;
  float distractor_probability = 0.5F;  // the other object is on the table too
  float occluder_probability = 0.6F;
  bool ideal_sensor = false;      // KinectSensorParams::Ideal() instead of the full model
};

struct DetectScene {
  RgbdFrame frame;
  bool has_object = false;
  Pose camera_T_model = Pose::Identity();  // the truth, when has_object
  Plane table;                              // camera frame
  float distance_m = 0.0F;                  // camera to the object's centre
  float occlusion = 0.0F;                   // hidden share of the object's silhouette
  int n_object_pixels = 0;                  // of the object in the ideal view
};

// The scene draws (the tests' own stream, independent of the detector's).
class SceneRng {
 public:
  explicit SceneRng(std::uint64_t seed) : rng_(seed * kSplitMixGamma + 0x1234567ULL) {}
  std::uint64_t Next() { return rng_.Next(); }
  float Uniform(float lo, float hi) { return lo + (hi - lo) * rng_.Unit(); }
  bool Chance(float p) { return Uniform(0.0F, 1.0F) < p; }

 private:
  SplitMix64 rng_;
};

class DetectSceneMaker {
 public:
  static constexpr Rgb8 kClutterColor{140, 120, 100};
  static constexpr Rgb8 kOccluderColor{90, 140, 90};

  // `object` is the model to find, `other` the distractor; both referenced, must outlive this.
  DetectSceneMaker(const Mesh& object, const Mesh& other, bool object_may_lie_on_side, bool with_cylinders = false)
      : object_(&object), other_(&other), may_lie_(object_may_lie_on_side) {
    for (int i = 0; i < 6; ++i) {  // boxes from 5 × 6 × 4 cm to 20 × 10 × 16.5 cm
      const auto f = static_cast<float>(i);
      clutter_.push_back(MakeBox(Eigen::Vector3f(0.05F + 0.03F * f, 0.06F + 0.02F * static_cast<float>(i % 3), 0.04F + 0.025F * f),
                                 kClutterColor));
    }
    if (with_cylinders) {
      // Cylinders (a bottle, a tin, a jar): with its handle hidden the mug is a cylinder, and
      // these are its hardest look-alikes; off by default, measured separately.
      clutter_.push_back(MakeCylinder(0.025F, 0.20F, kClutterColor));
      clutter_.push_back(MakeCylinder(0.075F, 0.05F, kClutterColor));
      clutter_.push_back(MakeCylinder(0.06F, 0.22F, kClutterColor));
    }
  }

  DetectScene Make(std::uint64_t seed, const DetectSceneOptions& options) {
    SceneRng rng(seed);
    DetectScene scene;
    occluders_.clear();
    const float kPi = std::numbers::pi_v<float>;

    // The object on the table (world: table z = 0), upright or (mug) on its side.
    Pose world_T_model = Pose::Identity();
    Eigen::Matrix3f rest = Eigen::Matrix3f::Identity();
    if (may_lie_ && rng.Chance(0.3F)) rest = Eigen::AngleAxisf(0.5F * kPi, Eigen::Vector3f::UnitX()).toRotationMatrix();
    world_T_model.linear() = Eigen::AngleAxisf(rng.Uniform(0.0F, 2.0F * kPi), Eigen::Vector3f::UnitZ()).toRotationMatrix() * rest;
    float min_z = std::numeric_limits<float>::infinity();
    for (const Eigen::Vector3f& v : object_->vertices) min_z = std::min(min_z, (world_T_model.linear() * v).z());
    world_T_model.translation() = Eigen::Vector3f(0.0F, 0.0F, -min_z);
    const AxisAlignedBox box = BoundingBox(object_->vertices);
    const Eigen::Vector3f centre_world = world_T_model * box.Center();
    const float object_radius = 0.5F * std::hypot(box.Size().x(), box.Size().y()) + 0.01F;

    // The camera.
    const float distance = rng.Uniform(options.min_distance_m, options.max_distance_m);
    const float elevation = rng.Uniform(20.0F, 65.0F) * kPi / 180.0F;
    const float azimuth = rng.Uniform(0.0F, 2.0F * kPi);
    const Eigen::Vector3f towards_camera(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                                         std::sin(elevation));
    const Eigen::Vector3f eye = centre_world + distance * towards_camera;
    const Eigen::Vector3f target =
        centre_world + Eigen::Vector3f(rng.Uniform(-0.12F, 0.12F) * distance, rng.Uniform(-0.12F, 0.12F) * distance,
                                       rng.Uniform(-0.06F, 0.06F) * distance);
    const Pose world_T_camera = LookAt(eye, target);
    const Pose camera_T_world = world_T_camera.inverse();
    scene.distance_m = distance;
    scene.has_object = options.with_object;
    scene.camera_T_model = camera_T_world * world_T_model;

    GroundPlane table;
    table.n_camera = camera_T_world.linear() * Eigen::Vector3f::UnitZ();
    table.d_m = table.n_camera.dot(camera_T_world.translation());
    scene.table.n_camera = table.n_camera;
    scene.table.d_m = table.d_m;

    // Clutter around the object, not overlapping it.
    std::vector<SceneObject> objects;
    if (options.with_object) objects.push_back({object_, scene.camera_T_model, Rgb8{25, 40, 110}, 1});
    const int n_clutter = options.min_clutter +
                          static_cast<int>(rng.Next() % static_cast<std::uint64_t>(options.max_clutter - options.min_clutter + 1));
    const auto place = [&](const Mesh* mesh) {
      const AxisAlignedBox b = BoundingBox(mesh->vertices);
      const float r = 0.5F * std::hypot(b.Size().x(), b.Size().y());
      const float angle = rng.Uniform(0.0F, 2.0F * kPi);
      const float reach = rng.Uniform(object_radius + r + 0.01F, object_radius + r + 0.3F);
      Pose world_T_clutter = Pose::Identity();
      world_T_clutter.linear() = Eigen::AngleAxisf(rng.Uniform(0.0F, 2.0F * kPi), Eigen::Vector3f::UnitZ()).toRotationMatrix();
      world_T_clutter.translation() =
          Eigen::Vector3f(centre_world.x() + reach * std::cos(angle), centre_world.y() + reach * std::sin(angle), -b.min.z());
      objects.push_back({mesh, camera_T_world * world_T_clutter, kClutterColor, kClutterLabel});
    };
    for (int i = 0; i < n_clutter; ++i) place(&clutter_[rng.Next() % clutter_.size()]);
    if (rng.Chance(options.distractor_probability)) place(other_);

    // An occluder between the camera and the object, hiding at most max_occlusion of it.
    const std::vector<GroundPlane> planes{table};
    const CameraIntrinsics intrinsics = CameraIntrinsics::KinectV1();
    const auto object_pixels = [&](const std::vector<SceneObject>& scene_objects) {
      Render(intrinsics, scene_objects, planes, RenderParams{}, view_);
      return static_cast<int>(std::count(view_.labels.begin(), view_.labels.end(), 1));
    };
    if (options.with_object) {
      const int alone = object_pixels({objects.front()});
      scene.n_object_pixels = alone;
      const bool want_occluder = rng.Chance(options.occluder_probability);
      std::vector<SceneObject> trial = objects;
      int visible = object_pixels(trial);
      if (want_occluder) {
        for (int attempt = 0; attempt < 12; ++attempt) {
          const float size_x = rng.Uniform(0.04F, 0.15F);
          const float size_y = rng.Uniform(0.02F, 0.06F);
          const float size_z = rng.Uniform(0.05F, 0.16F);
          occluders_.push_back(MakeBox(Eigen::Vector3f(size_x, size_y, size_z), kOccluderColor));
          const Eigen::Vector3f ground_dir = Eigen::Vector3f(towards_camera.x(), towards_camera.y(), 0.0F).normalized();
          const Eigen::Vector3f side(-ground_dir.y(), ground_dir.x(), 0.0F);
          const float along = rng.Uniform(object_radius + 0.04F, object_radius + 0.25F);
          const float lateral = rng.Uniform(-0.08F, 0.08F);
          Pose world_T_occluder = Pose::Identity();
          world_T_occluder.linear().col(0) = side;
          world_T_occluder.linear().col(1) = ground_dir;
          world_T_occluder.linear().col(2) = Eigen::Vector3f::UnitZ();
          world_T_occluder.translation() = Eigen::Vector3f(centre_world.x(), centre_world.y(), 0.0F) + along * ground_dir + lateral * side;
          std::vector<SceneObject> with = objects;
          with.push_back({&occluders_.back(), camera_T_world * world_T_occluder, kOccluderColor, kClutterLabel});
          const int seen = object_pixels(with);
          if (alone > 0 && 1.0F - static_cast<float>(seen) / static_cast<float>(alone) <= options.max_occlusion) {
            trial = std::move(with);
            visible = seen;
            break;
          }
        }
      }
      // Clutter alone may hide too much: drop clutter from the back of the list until it does not.
      while (alone > 0 && 1.0F - static_cast<float>(visible) / static_cast<float>(alone) > options.max_occlusion &&
             trial.size() > 1) {
        trial.pop_back();
        visible = object_pixels(trial);
      }
      objects = std::move(trial);
      scene.occlusion = alone > 0 ? 1.0F - static_cast<float>(visible) / static_cast<float>(alone) : 1.0F;
    }

    KinectSensorParams sensor = options.ideal_sensor ? KinectSensorParams::Ideal() : KinectSensorParams{};
    sensor.seed = seed + 1;
    FrameSimulator simulator(intrinsics, RenderParams{}, sensor);
    simulator.SimulateInto(objects, planes, 0, 0.0, scene.frame);
    return scene;
  }

 private:
  const Mesh* object_;
  const Mesh* other_;
  bool may_lie_;
  std::vector<Mesh> clutter_;
  std::deque<Mesh> occluders_;  // stable addresses while a scene refers to them
  RenderedView view_;
};

// ADD and ADD-S (eval/tracking_error.h) of an estimate, in metres.
inline float AddError(const std::vector<Eigen::Vector3f>& points_model, const Pose& estimate, const Pose& truth) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3f& p : points_model) points.push_back(p.cast<double>());
  return static_cast<float>(ModelDistance(std::move(points)).Add(estimate.cast<double>(), truth.cast<double>()));
}
inline float AddSError(const std::vector<Eigen::Vector3f>& points_model, const Pose& estimate, const Pose& truth) {
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3f& p : points_model) points.push_back(p.cast<double>());
  return static_cast<float>(ModelDistance(std::move(points)).AddS(estimate.cast<double>(), truth.cast<double>()));
}

// The detection study (issue 4): `n_with` scenes of the object (seeds first_seed …) and
// `n_without` without it (seeds first_seed + 1000 …). Success: the best instance within 10 %
// of the diameter by ADD-S (`symmetric`, the mug) or ADD; a false detection: any accepted
// instance in a scene without the object.
struct DetectStudyOutcome {
  int n_with = 0;
  int n_success = 0;
  int n_success_add = 0;      // by ADD, whatever `symmetric` says (the mug's turn about its axis right too)
  int n_without = 0;
  int n_false = 0;
  std::vector<double> times_with_ms;
  std::vector<double> times_without_ms;
  std::string failures;       // one line per failed scene
};

inline DetectStudyOutcome RunDetectStudy(const Mesh& object, const Mesh& other, bool symmetric, const PreparedModel& model,
                                         std::uint64_t first_seed, int n_with, int n_without) {
  DetectSceneMaker maker(object, other, symmetric);
  Detector detector(model, DetectParams{});
  const float limit_m = 0.1F * model.diameter_m;
  DetectStudyOutcome outcome;
  for (int i = 0; i < n_with; ++i) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    const DetectScene scene = maker.Make(seed, {});
    const DetectResult result = detector.Detect(scene.frame);
    ++outcome.n_with;
    outcome.times_with_ms.push_back(result.timings.total_s * 1e3);
    float error = -1.0F;
    if (result.valid) {
      const Pose& estimate = result.instances.front().camera_T_model;
      const float add = AddError(object.vertices, estimate, scene.camera_T_model);
      error = symmetric ? AddSError(object.vertices, estimate, scene.camera_T_model) : add;
      outcome.n_success_add += add < limit_m ? 1 : 0;
      if (error < limit_m) {
        ++outcome.n_success;
        continue;
      }
    }
    outcome.failures += "seed " + std::to_string(seed) + " at " + std::to_string(scene.distance_m) + " m, " +
                        std::to_string(scene.occlusion) + " hidden: " +
                        (result.valid ? "error " + std::to_string(error) + " m" : result.reason) + "\n";
  }
  DetectSceneOptions empty;
  empty.with_object = false;
  for (int i = 0; i < n_without; ++i) {
    const std::uint64_t seed = first_seed + 1000 + static_cast<std::uint64_t>(i);
    const DetectResult result = detector.Detect(maker.Make(seed, empty).frame);
    ++outcome.n_without;
    outcome.times_without_ms.push_back(result.timings.total_s * 1e3);
    if (result.valid) {
      ++outcome.n_false;
      outcome.failures += "seed " + std::to_string(seed) + " without the object: score " +
                          std::to_string(result.instances.front().score) + "\n";
    }
  }
  return outcome;
}

}  // namespace touchtrack::testing
