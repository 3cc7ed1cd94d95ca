#include "touchtrack/track/thesis_tracker.h"

#include <chrono>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "touchtrack/scene/kd_tree.h"
#include "touchtrack/scene/unproject.h"

namespace touchtrack {

ThesisTracker::ThesisTracker(const PreparedModel& model, const ThesisTrackerParams& params, const DetectParams& detect)
    : model_(&model), params_(params), detector_(model, detect) {}

void ThesisTracker::Start(const Pose& camera_T_model, double /*timestamp_s*/) {
  camera_T_model_ = camera_T_model;
  state_ = TrackState::kTracking;
}

TrackResult ThesisTracker::Follow(const RgbdFrame& frame) {
  TrackResult result;
  // The scene: its points inside the model's box at the last pose, grown by the tolerance.
  UnprojectParams unproject;
  unproject.compute_normals = false;
  const PointCloud cloud = Unproject(frame, unproject).cloud_camera;
  const Pose model_T_camera = camera_T_model_.inverse();
  const Eigen::Vector3f box_min = model_->box_min_model.array() - params_.crop_tolerance_m;
  const Eigen::Vector3f box_max = model_->box_max_model.array() + params_.crop_tolerance_m;
  std::vector<Eigen::Vector3f> crop;
  for (const Eigen::Vector3f& p : cloud.points) {
    const Eigen::Vector3f q = model_T_camera * p;
    if ((q.array() >= box_min.array()).all() && (q.array() <= box_max.array()).all()) crop.push_back(p);
  }
  if (static_cast<int>(crop.size()) < params_.min_points) return result;
  const KdTree scene(std::move(crop));

  // The template: the model's points facing the camera (Eq. 3.3: n · (c − p) > 0).
  const Eigen::Vector3f camera_model = model_T_camera.translation();
  std::vector<Eigen::Vector3f> template_model;
  for (std::size_t i = 0; i < model_->points_model.size(); ++i) {
    if (model_->normals_model[i].dot(camera_model - model_->points_model[i]) > 0.0F) {
      template_model.push_back(model_->points_model[i]);
    }
  }

  Pose pose = camera_T_model_;
  // In double: the closed-form fit sums many products (and GCC 12 misreads Eigen's float
  // version, -Warray-bounds).
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(template_model.size()));
  Eigen::Matrix3Xd to(3, static_cast<Eigen::Index>(template_model.size()));
  for (int iteration = 0; iteration < params_.max_iterations; ++iteration) {
    Eigen::Index n_pairs = 0;
    for (const Eigen::Vector3f& p_model : template_model) {
      const Eigen::Vector3f p = pose * p_model;
      const std::vector<Neighbor> nearest = scene.Nearest(p, 1);
      if (nearest.empty() || nearest.front().distance_sq_m2 > params_.max_pair_distance_m * params_.max_pair_distance_m) continue;
      from.col(n_pairs) = p.cast<double>();
      to.col(n_pairs) = scene.points()[nearest.front().index].cast<double>();
      ++n_pairs;
    }
    result.icp_iterations = iteration + 1;
    if (n_pairs < 3) return result;
    Pose step = Pose::Identity();
    step.matrix() = Eigen::umeyama(from.leftCols(n_pairs), to.leftCols(n_pairs), false).cast<float>();
    pose = step * pose;
    if (step.translation().norm() < params_.stop_translation_m) break;
  }

  int n_inliers = 0;
  double sum_sq = 0.0;
  for (const Eigen::Vector3f& p_model : template_model) {
    const std::vector<Neighbor> nearest = scene.Nearest(pose * p_model, 1);
    if (nearest.empty()) continue;
    const float d2 = nearest.front().distance_sq_m2;
    if (d2 <= params_.inlier_distance_m * params_.inlier_distance_m) {
      ++n_inliers;
      sum_sq += d2;
    }
  }
  result.valid = true;
  result.camera_T_model = pose;
  result.n_correspondences = n_inliers;
  result.quality = template_model.empty() ? 0.0F : static_cast<float>(n_inliers) / static_cast<float>(template_model.size());
  result.rms_m = n_inliers > 0 ? static_cast<float>(std::sqrt(sum_sq / n_inliers)) : 0.0F;
  return result;
}

TrackResult ThesisTracker::Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) {
  const auto start = std::chrono::steady_clock::now();
  TrackResult result;
  if (state_ != TrackState::kTracking) {
    const DetectResult found = detector_.Detect(frame, ground_camera);
    if (found.valid) {
      camera_T_model_ = found.instances.front().camera_T_model;
      state_ = TrackState::kTracking;
      result.detected = true;
      result.detect_score = found.instances.front().score;
    }
  }
  if (state_ == TrackState::kTracking) {
    const bool detected = result.detected;
    const float score = result.detect_score;
    result = Follow(frame);
    result.detected = detected;
    result.detect_score = score;
    if (result.valid) {
      camera_T_model_ = result.camera_T_model;
    } else {
      state_ = TrackState::kDetecting;  // the thesis asked its user to start again
    }
  }
  result.state = state_;
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace touchtrack
