#include "touchtrack/track/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "touchtrack/scene/unproject.h"

namespace touchtrack {
namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string_view TrackStateName(TrackState state) {
  switch (state) {
    case TrackState::kDetecting: return "detecting";
    case TrackState::kTracking: return "tracking";
    case TrackState::kLost: return "lost";
  }
  return "unknown";
}

ObjectTracker::ObjectTracker(const PreparedModel& model, const TrackerParams& params, const IcpParams& icp,
                             const DetectParams& detect)
    : model_(&model), params_(params), icp_(icp), detector_(model, detect) {}

void ObjectTracker::Start(const Pose& camera_T_model, double timestamp_s) {
  state_ = TrackState::kTracking;
  last_camera_T_model_ = camera_T_model;
  last_timestamp_s_ = timestamp_s;
  has_velocity_ = false;
  frames_lost_ = 0;
  seen_ = true;
}

Pose ObjectTracker::Predicted(double timestamp_s) const {
  if (!params_.predict || !has_velocity_) return last_camera_T_model_;
  const auto dt_s = static_cast<float>(timestamp_s - last_timestamp_s_);
  if (!(dt_s > 0.0F) || dt_s > 0.5F) return last_camera_T_model_;
  // The centre moves on at its velocity, the object turns about its centre at its rate.
  Pose predicted = last_camera_T_model_;
  const Eigen::Vector3f centre = last_camera_T_model_ * model_->center_model;
  const Eigen::Matrix3f turn = ExpSO3(angular_velocity_ * dt_s);
  predicted.linear() = turn * last_camera_T_model_.linear();
  predicted.translation() = centre + velocity_m_per_s_ * dt_s - predicted.linear() * model_->center_model;
  return predicted;
}

// One tracking step from the predicted pose. A pose farther from the last than the object
// can have moved is no track: ICP slid along a surface it fits (it once slid 180 mm in one
// frame, at quality 0.51, onto a hand).
// Nor farther from the predicted pose than a hand accelerates an object: ICP that jumped
// into the support or the table behind (most of the template then reads as occluded) lands
// centimetres from a prediction the object's steady motion made good to a millimetre.
TrackResult ObjectTracker::Follow(const RgbdFrame& frame) {
  const Pose predicted = Predicted(frame.timestamp_s);
  TrackResult result = FollowFrom(frame, predicted);
  const auto dt_s = static_cast<float>(std::max(0.0, frame.timestamp_s - last_timestamp_s_));
  const Eigen::Vector3f centre = result.camera_T_model * model_->center_model;
  const float moved_m = (centre - last_camera_T_model_ * model_->center_model).norm();
  if (moved_m > params_.max_speed_m_per_s * dt_s + params_.slide_margin_m) result.valid = false;
  if (has_velocity_ && params_.predict) {
    const float off_prediction_m = (centre - predicted * model_->center_model).norm();
    if (off_prediction_m > 0.5F * params_.max_acceleration_m_per_s2 * dt_s * dt_s + params_.prediction_margin_m) {
      result.valid = false;
    }
  }
  return result;
}

TrackResult ObjectTracker::FollowFrom(const RgbdFrame& frame, const Pose& predicted) {
  // The template: what the view nearest the camera's direction sees of the model.
  const Eigen::Vector3f camera_model = predicted.inverse().translation();
  const std::size_t view = model_->NearestView(camera_model - model_->center_model);
  template_subset_.assign(model_->view_points.begin() + model_->view_start[view],
                          model_->view_points.begin() + model_->view_start[view + 1]);
  const IcpTemplate model{&model_->points_model, &model_->normals_model, &template_subset_};
  const IcpScene scene{&frame.depth, frame.depth_unit_m, frame.intrinsics};
  const IcpResult icp = RunIcp(model, scene, predicted, icp_, IcpCentrePrior{predicted, params_.centre_prior_weight});

  TrackResult result;
  const int n_in_view = icp.n_candidates - icp.n_occluded;
  result.quality = n_in_view > 0 ? static_cast<float>(icp.n_inliers) / static_cast<float>(n_in_view) : 0.0F;
  result.rms_m = icp.rms_residual_m;
  result.n_correspondences = icp.n_correspondences;
  result.n_occluded = icp.n_occluded;
  result.icp_iterations = icp.n_iterations;
  result.camera_T_model = icp.camera_T_model;
  result.translation_information = icp.hessian.topLeftCorner<3, 3>();
  // From where depth cannot see the turn about the model's z axis (a mug's handle hidden),
  // ICP's turn about it is noise. (Holding that turn to the prediction made the track
  // study's errors larger, not smaller: see the issue 7 note.)
  result.ambiguous = !TurnVisible(view);
  result.valid = icp.n_correspondences >= icp_.min_correspondences && result.quality >= params_.min_quality &&
                 result.rms_m <= params_.max_rms_m;
  return result;
}

// Depth cannot see a turn about an axis of symmetry (a mug's, with its handle hidden): ICP
// keeps whatever turn it had. Now and then, and after a detection, the pose is tried turned
// about the model's z axis in steps; the best replaces it when clearly better: by
// recheck_min_gain_detected right after a detection, by recheck_min_gain while tracking (a
// turn followed for frames has been confirmed by them, and with the hand beside the mug a
// turn a centimetre off can have a quality a few hundredths higher).
void ObjectTracker::RecheckTurn(const RgbdFrame& frame, TrackResult& result) {
  const int n_turns = static_cast<int>(std::lround(360.0F / params_.recheck_step_deg));
  TrackResult best = result;  // of all turns, the current one (k = 0) included
  for (int k = 1; k < n_turns; ++k) {
    Pose turned = result.camera_T_model;
    turned.linear() = turned.linear() *
                      Eigen::AngleAxisf(static_cast<float>(k) * params_.recheck_step_deg * kDegToRad,
                                        Eigen::Vector3f::UnitZ())
                          .toRotationMatrix();
    const TrackResult candidate = FollowFrom(frame, turned);
    // A turn about the z axis keeps the axis: a candidate whose ICP tipped it has found
    // another object, or the same upside down.
    const float axis_cos = candidate.camera_T_model.linear().col(2).dot(result.camera_T_model.linear().col(2));
    if (!candidate.valid || axis_cos < std::cos(params_.recheck_max_tip_deg * kDegToRad)) continue;
    if (candidate.quality > best.quality) best = candidate;
  }
  const float min_gain = result.detected ? params_.recheck_min_gain_detected : params_.recheck_min_gain;
  if (best.quality >= result.quality + min_gain) {
    const bool detected = result.detected;
    const float score = result.detect_score;
    result = best;
    result.detected = detected;
    result.detect_score = score;
    result.turned = true;
  }
}

// Depth sees a turn about the model's z axis from a view when the view's samples, turned by
// a recheck step either way, leave the surface (a mug's handle in view); a surface of
// revolution maps onto itself. Worked out once per view, when first needed.
bool ObjectTracker::TurnVisible(std::size_t view) {
  if (turn_visible_.empty()) turn_visible_.assign(model_->n_views(), -1);
  if (turn_visible_[view] < 0) {
    const float step_rad = params_.recheck_step_deg * kDegToRad;
    // (The distance field holds the distance from each cell's centre: a point on the surface
    // reads up to half a cell's diagonal.)
    const float off_surface_m = params_.turn_off_surface_ratio * model_->diameter_m + 0.87F * model_->surface_distance_cell_m;
    const std::uint32_t begin = model_->view_start[view];
    const std::uint32_t end = model_->view_start[view + 1];
    int n_off = 0;
    for (const float turn_rad : {step_rad, -step_rad}) {
      const Eigen::Matrix3f turn = Eigen::AngleAxisf(turn_rad, Eigen::Vector3f::UnitZ()).toRotationMatrix();
      for (std::uint32_t i = begin; i < end; ++i) {
        n_off += model_->SurfaceDistanceM(turn * model_->points_model[model_->view_points[i]]) > off_surface_m ? 1 : 0;
      }
    }
    const auto n_turned = static_cast<float>(2 * (end - begin));
    turn_visible_[view] = n_turned > 0.0F && static_cast<float>(n_off) >= params_.turn_visible_share * n_turned ? 1 : 0;
  }
  return turn_visible_[view] == 1;
}

// The turns the object can have made since its last pose: a hand turns it at
// max_angular_speed_rad_s at most.
DetectPrior ObjectTracker::TurnPrior(double timestamp_s) const {
  DetectPrior prior;
  prior.camera_T_model = last_camera_T_model_;
  prior.max_turn_rad = params_.max_angular_speed_rad_s * static_cast<float>(std::max(0.0, timestamp_s - last_timestamp_s_)) +
                       params_.near_turn_margin_deg * kDegToRad;
  return prior;
}

std::optional<DetectInstance> ObjectTracker::Find(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) {
  DetectResult found;
  const bool near_last = state_ == TrackState::kLost && frames_lost_ <= params_.lost_frames_before_global;
  if (near_last) {
    // Only the measurements near where the object was: a smaller search, and its own.
    UnprojectParams unproject;
    unproject.min_depth_m = detector_.params().min_depth_m;
    unproject.max_depth_m = detector_.params().max_depth_m;
    const PointCloud cloud = Unproject(frame, unproject).cloud_camera;
    const Eigen::Vector3f centre = last_camera_T_model_ * model_->center_model;
    const float radius_m = params_.near_radius_ratio * model_->diameter_m;
    PointCloud near;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      if ((cloud.points[i] - centre).squaredNorm() > radius_m * radius_m) continue;
      near.points.push_back(cloud.points[i]);
      if (cloud.HasNormals()) near.normals.push_back(cloud.normals[i]);
      if (cloud.HasPixelIndex()) near.pixel_index.push_back(cloud.pixel_index[i]);
    }
    // Nor has it turned faster than a hand turns it: a mug hidden for a moment has not
    // turned over, though depth may fit it so, seen from its side, half hidden.
    const DetectPrior prior = TurnPrior(frame.timestamp_s);
    found = detector_.Detect(near, frame.intrinsics, ground_camera, prior);
    // The prior ranks the instances within it first. When there is none, an instance whose
    // z axis has tipped by more than the prior's turn (the mug found upside down, half
    // hidden under the hand) is not it; a search everywhere follows after
    // lost_frames_before_global frames. (Its turn about the z axis may differ: the last
    // pose's turn is the least certain part of it.)
    if (found.valid) {
      const float tip_cos = found.instances.front().camera_T_model.linear().col(2).dot(prior.camera_T_model.linear().col(2));
      if (tip_cos < std::cos(prior.max_turn_rad)) return std::nullopt;
    }
  } else {
    // Everywhere, and still ranking first the turns the object can have made since it was
    // last seen: lost for a fifth of a second, a mug seen from its side at a low angle fits
    // upside down as well (and is then followed so).
    found = detector_.Detect(frame, ground_camera,
                             seen_ ? std::optional<DetectPrior>(TurnPrior(frame.timestamp_s)) : std::nullopt);
  }
  if (!found.valid) return std::nullopt;
  return found.instances.front();
}

TrackResult ObjectTracker::Update(const RgbdFrame& frame, const std::optional<Plane>& ground_camera) {
  const auto start = std::chrono::steady_clock::now();
  TrackResult result;
  if (state_ == TrackState::kTracking) {
    result = Follow(frame);
    if (!result.valid) {
      state_ = TrackState::kLost;
      frames_lost_ = 0;
      has_velocity_ = false;
    }
  }
  if (state_ != TrackState::kTracking) {
    ++frames_lost_;
    if (state_ == TrackState::kLost && frames_lost_ > params_.lost_frames_before_global) state_ = TrackState::kDetecting;
    // A frame after the loss, first a tracking step from the last pose: far off, in noisy
    // depth, ICP can fall below the quality for a frame or two where the detector, in the
    // same noise, fits the mug upside down as well as upright.
    if (state_ == TrackState::kLost && frames_lost_ > 1 && params_.retrack_lost) {
      result = Follow(frame);
      if (result.valid) {
        state_ = TrackState::kTracking;
        frames_lost_ = 0;
      }
    }
  }
  if (state_ != TrackState::kTracking) {
    const bool due = frames_since_detect_ + 1 >= params_.detect_interval_frames;
    frames_since_detect_ = due ? 0 : frames_since_detect_ + 1;
    const std::optional<DetectInstance> found = due ? Find(frame, ground_camera) : std::nullopt;
    if (found) {
      // The detector's pose, confirmed by a tracking step on this frame. Unconfirmed, it is
      // not where the object was last seen: the next search near it stays where it was.
      const Pose last_seen = last_camera_T_model_;
      last_camera_T_model_ = found->camera_T_model;
      has_velocity_ = false;
      result = Follow(frame);
      result.detected = true;
      result.detect_score = found->score;
      if (result.valid) {
        state_ = TrackState::kTracking;
        frames_lost_ = 0;
      } else {
        last_camera_T_model_ = last_seen;
      }
    } else {
      result = TrackResult{};
    }
  }
  if (result.valid && params_.recheck_interval_frames > 0 &&
      (result.detected || ++frames_since_recheck_ >= params_.recheck_interval_frames)) {
    frames_since_recheck_ = 0;
    RecheckTurn(frame, result);
  }
  if (result.valid) {
    if (!result.detected && !result.turned) {
      const auto dt_s = static_cast<float>(frame.timestamp_s - last_timestamp_s_);
      // Right after a detection or a turn test, or faster than an object is turned: ICP
      // corrected the last pose, it did not follow a motion.
      const float turn_rad = LogSO3(result.camera_T_model.linear() * last_camera_T_model_.linear().transpose()).norm();
      result.jumped = last_pose_jumped_ ||
                      turn_rad > params_.max_angular_speed_rad_s * std::max(dt_s, 0.0F) + params_.jump_margin_rad;
      // (Nor is the step from a corrected pose a motion: the velocity waits for the next.)
      if (dt_s > 0.0F && !last_pose_jumped_) {
        // Of the centre, and the turn about it, smoothed over frames: ICP's frame-to-frame
        // jitter (large about an axis the depth cannot see, a mug's with its handle hidden)
        // must not be extrapolated into a spin.
        const Eigen::Vector3f velocity = (result.camera_T_model * model_->center_model -
                                          last_camera_T_model_ * model_->center_model) / dt_s;
        const Eigen::Vector3f angular =
            LogSO3(result.camera_T_model.linear() * last_camera_T_model_.linear().transpose()) / dt_s;
        const float keep = has_velocity_ ? params_.velocity_smoothing : 0.0F;
        velocity_m_per_s_ = keep * velocity_m_per_s_ + (1.0F - keep) * velocity;
        // Along a direction the depth hardly saw (a mug's axis, seen from its side low down),
        // the pose went where the prior put it, the prediction: a velocity there would only
        // carry itself on (the mug once rose 18 mm in 14 frames so). The object stays put there.
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> information(result.translation_information);
        for (int k = 0; k < 3; ++k) {
          if (information.eigenvalues()(k) >= params_.min_velocity_information) continue;
          const Eigen::Vector3f direction = information.eigenvectors().col(k);
          velocity_m_per_s_ -= direction.dot(velocity_m_per_s_) * direction;
        }
        angular_velocity_ = keep * angular_velocity_ + (1.0F - keep) * angular;
        if (angular_velocity_.norm() > params_.max_angular_speed_rad_s) {
          angular_velocity_ *= params_.max_angular_speed_rad_s / angular_velocity_.norm();
        }
        has_velocity_ = velocity_m_per_s_.norm() <= params_.max_speed_m_per_s;
      }
    }
    last_camera_T_model_ = result.camera_T_model;
    last_timestamp_s_ = frame.timestamp_s;
    seen_ = true;
  }
  last_pose_jumped_ = result.valid && (result.detected || result.turned);
  result.state = state_;
  result.time_s = SecondsSince(start);
  return result;
}

}  // namespace touchtrack
