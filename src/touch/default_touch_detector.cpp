#include "touchtrack/touch/default_touch_detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Eigenvalues>

#include "touchtrack/core/error.h"

namespace touchtrack {

namespace {

// Per crop pixel.
enum PixelKind : std::uint8_t {
  kNothing = 0,   // no depth, the table, the background or the object's own surface
  kOccluder = 1,  // in front of the rendered surface
  kBeside = 2,    // outside the model's silhouette, in the object's depth range
  kColorOnly = 3, // on the surface by depth, the finger by colour: joins regions, not the fingertip fit
};

}  // namespace

DefaultTouchDetector::DefaultTouchDetector(const TouchParams& params) : params_(params) {
  CheckParamRanges(params_);
  if (params_.enter_max_gap_m < params_.enter_gap_m) {
    std::ostringstream message;
    message << "touch.enter_max_gap_m: " << params_.enter_max_gap_m << " is below enter_gap_m " << params_.enter_gap_m
            << "; expected max >= enter";
    throw Error(message.str());
  }
  if (params_.leave_gap_m < params_.enter_gap_m) {
    std::ostringstream message;
    message << "touch.leave_gap_m: " << params_.leave_gap_m << " is below enter_gap_m " << params_.enter_gap_m
            << "; expected leave >= enter (hysteresis)";
    throw Error(message.str());
  }
}

void DefaultTouchDetector::Reset() {
  touching_ = false;
  up_count_ = 0;
  missing_count_ = 0;
  smoothed_contact_model_m_.reset();
  down_contacts_model_m_.clear();
  down_gaps_m_.clear();
  radius_history_.clear();
  touch_implied_radii_m_.clear();
  calibrated_radii_m_.clear();
  held_fingertip_model_m_.reset();
}

void DefaultTouchDetector::RenderModel(const TouchInput& input, const CropRect& rect) {
  if (input.mesh != nullptr && input.mesh->HasFaces()) {
    RenderCropDepth(*input.mesh, input.camera_T_model, intrinsics_, rect, params_.near_m, model_depth_, vertices_camera_);
  } else {
    SplatCropDepth(input.model->points_model, input.camera_T_model, intrinsics_, rect, 1.5F * input.model->sample_spacing_m,
                   params_.near_m, model_depth_);
  }
  const CropRect& r = model_depth_.rect;
  surface_camera_.assign(model_depth_.depth_m.size(), Eigen::Vector3f::Zero());
  model_z_min_m_ = std::numeric_limits<float>::infinity();
  model_z_max_m_ = 0.0F;
  for (int y = r.y0; y < r.y0 + r.height; ++y) {
    for (int x = r.x0; x < r.x0 + r.width; ++x) {
      const std::size_t i = model_depth_.Index(x, y);
      const float z = model_depth_.depth_m[i];
      if (z <= 0.0F) continue;
      surface_camera_[i] = intrinsics_.Unproject(static_cast<float>(x), static_cast<float>(y), z);
      model_z_min_m_ = std::min(model_z_min_m_, z);
      model_z_max_m_ = std::max(model_z_max_m_, z);
    }
  }
}

// Whether the colour is saturated enough to carry a hue; whether that hue is one of the
// model's (within tolerance of one of its hues); and whether its saturation is that colour's
// too (skin is a paler red: of a red object's hue, not of its colour).
struct ColorMatch {
  bool has_hue = false;
  bool model_hue = false;
  bool model_color = false;
};
static ColorMatch MatchModelColor(const Rgb8& color, const std::vector<Hsv>& model_hues, const TouchParams& params) {
  const Hsv hsv = ToHsv(color);
  ColorMatch match;
  if (hsv.s < params.color_min_saturation) return match;
  match.has_hue = true;
  for (const Hsv& m : model_hues) {
    if (HueDistance(m.h, hsv.h) > params.color_hue_tolerance) continue;
    match.model_hue = true;
    match.model_color = match.model_color || std::abs(m.s - hsv.s) <= params.object_saturation_tolerance;
  }
  return match;
}

// Whether a point outside the silhouette has the depth of the model's surface a few pixels
// away: the sensor's edge bleeding and lateral noise, not an occluder.
bool DefaultTouchDetector::ExplainedBySilhouette(int x, int y, float z) const {
  constexpr int kRadius = 3;
  const CropRect& r = model_depth_.rect;
  for (int yy = std::max(r.y0, y - kRadius); yy <= std::min(r.y0 + r.height - 1, y + kRadius); ++yy) {
    for (int xx = std::max(r.x0, x - kRadius); xx <= std::min(r.x0 + r.width - 1, x + kRadius); ++xx) {
      const float model_z = model_depth_.At(xx, yy);
      if (model_z > 0.0F && std::abs(model_z - z) <= params_.surface_tolerance_m) return true;
    }
  }
  return false;
}

void DefaultTouchDetector::Classify(const TouchInput& input) {
  const RgbdFrame& frame = *input.frame;
  const CropRect& r = model_depth_.rect;
  const std::size_t n = model_depth_.depth_m.size();
  kind_.assign(n, kNothing);
  object_color_.assign(n, 0);
  measured_camera_.assign(n, Eigen::Vector3f::Zero());
  const bool color_cue = params_.use_color && frame.HasColor() && !model_hues_.empty() &&
                         frame.color.width == frame.depth.width && frame.color.height == frame.depth.height;
  const float far_limit_m = model_z_max_m_ + params_.behind_margin_m;
  for (int y = r.y0; y < r.y0 + r.height; ++y) {
    for (int x = r.x0; x < r.x0 + r.width; ++x) {
      const std::size_t i = model_depth_.Index(x, y);
      const float z = frame.DepthAtM(x, y);
      if (z <= 0.0F || z > far_limit_m) continue;
      const Eigen::Vector3f p = intrinsics_.Unproject(static_cast<float>(x), static_cast<float>(y), z);
      if (input.ground_camera && input.ground_camera->SignedDistanceM(p) < params_.ground_margin_m) continue;
      measured_camera_[i] = p;
      const float model_z = model_depth_.depth_m[i];
      if (model_z <= 0.0F) {
        if (!ExplainedBySilhouette(x, y, z)) kind_[i] = kBeside;
      } else if (z < model_z - params_.surface_tolerance_m) {
        kind_[i] = kOccluder;
      } else if (color_cue && z <= model_z + params_.surface_tolerance_m) {
        // On the surface by depth, but of no model hue: the finger on it.
        const ColorMatch match = MatchModelColor(frame.color.at(x, y), model_hues_, params_);
        if (match.has_hue && !match.model_hue) kind_[i] = kColorOnly;
      }
      if (color_cue && (kind_[i] == kBeside || kind_[i] == kOccluder)) {
        object_color_[i] = static_cast<std::uint8_t>(MatchModelColor(frame.color.at(x, y), model_hues_, params_).model_color);
      }
    }
  }
}

bool DefaultTouchDetector::SelectFinger() {
  const CropRect& r = model_depth_.rect;
  const std::size_t n = kind_.size();
  component_.assign(n, -1);
  members_.clear();
  candidates_.clear();
  // The held touch's last fingertip, this frame's camera frame (none: no touch held or pending).
  std::optional<Eigen::Vector3f> held_camera;
  if (held_fingertip_model_m_ && params_.finger_continuity_m > 0.0F) {
    held_camera = model_T_camera_.inverse(Eigen::Isometry) * *held_fingertip_model_m_;
  }
  int n_components = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (kind_[seed] == kNothing || component_[seed] >= 0) continue;
    const int id = n_components++;
    Candidate candidate;
    candidate.begin = members_.size();
    members_.push_back(static_cast<int>(seed));
    component_[seed] = id;
    bool near_silhouette = false;
    for (std::size_t head = candidate.begin; head < members_.size(); ++head) {
      const int i = members_[head];
      const int x = i % r.width;
      const int y = i / r.width;
      if (kind_[static_cast<std::size_t>(i)] == kOccluder) ++candidate.n_over;
      // Pixels in front of the surface or beside it count; colour-only ones join, do not count.
      if (kind_[static_cast<std::size_t>(i)] != kColorOnly) ++candidate.size;
      candidate.n_object_color += object_color_[static_cast<std::size_t>(i)];
      const float z = measured_camera_[static_cast<std::size_t>(i)].z();
      const int nx[4] = {x - 1, x + 1, x, x};
      const int ny[4] = {y, y, y - 1, y + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= r.width || ny[k] >= r.height) continue;
        const int j = ny[k] * r.width + nx[k];
        const auto ju = static_cast<std::size_t>(j);
        if (model_depth_.depth_m[ju] > 0.0F) near_silhouette = true;
        if (kind_[ju] == kNothing || component_[ju] >= 0) continue;
        if (std::abs(measured_camera_[ju].z() - z) > params_.max_neighbour_jump_m) continue;
        component_[ju] = id;
        members_.push_back(j);
      }
    }
    candidate.end = members_.size();
    // (During a touch the fingertip under the hand can show as few pixels: near the held
    // fingertip fewer count.)
    candidate.held_distance_m = HeldFingertipDistanceM(candidate, held_camera);
    const int min_px =
        candidate.held_distance_m < params_.finger_continuity_m ? params_.min_held_finger_px : params_.min_finger_px;
    if (candidate.size < min_px || (candidate.n_over == 0 && !near_silhouette)) continue;
    if (static_cast<float>(candidate.n_object_color) > params_.max_object_color_share * static_cast<float>(candidate.size)) {
      continue;  // the object's own edge outside the rendered one
    }
    candidates_.push_back(candidate);
  }
  // The finger is the region with the most pixels in front of the surface (then the largest)
  // among those that reach the object: a hand held in front of the object, between it and the
  // camera, occludes more of it than the finger touching it beside the hand.
  if (candidates_.size() > 1) {
    for (Candidate& candidate : candidates_) candidate.reaches = Reaches(candidate);
  }
  const bool any_reaches = std::any_of(candidates_.begin(), candidates_.end(), [](const Candidate& c) { return c.reaches; });
  const Candidate* best = nullptr;
  for (const Candidate& candidate : candidates_) {
    if (any_reaches && !candidate.reaches) continue;
    if (best == nullptr || candidate.n_over > best->n_over ||
        (candidate.n_over == best->n_over && candidate.size > best->size)) {
      best = &candidate;
    }
  }
  // During a touch, the finger that made it: of the reaching regions, the one nearest the last
  // contact's fingertip, when within finger_continuity_m of it.
  float nearest_m = params_.finger_continuity_m;
  for (const Candidate& candidate : candidates_) {
    if (any_reaches && !candidate.reaches) continue;
    if (candidate.held_distance_m < nearest_m) {
      nearest_m = candidate.held_distance_m;
      best = &candidate;
    }
  }
  finger_.clear();
  if (best == nullptr) return false;
  for (std::size_t k = best->begin; k < best->end; ++k) {
    const auto i = static_cast<std::size_t>(members_[k]);
    if (kind_[i] == kColorOnly) continue;
    FingerPoint point;
    point.x = static_cast<int>(i) % r.width + r.x0;
    point.y = static_cast<int>(i) / r.width + r.y0;
    point.p_camera = measured_camera_[i];
    finger_.push_back(point);
  }
  return true;
}

// The distance from held_camera (the held touch's last fingertip) to the region's nearest
// point; +inf without one.
float DefaultTouchDetector::HeldFingertipDistanceM(const Candidate& candidate,
                                                   const std::optional<Eigen::Vector3f>& held_camera) const {
  if (!held_camera) return std::numeric_limits<float>::infinity();
  float nearest_sq = std::numeric_limits<float>::infinity();
  for (std::size_t k = candidate.begin; k < candidate.end; ++k) {
    const auto i = static_cast<std::size_t>(members_[k]);
    if (kind_[i] != kColorOnly) nearest_sq = std::min(nearest_sq, (measured_camera_[i] - *held_camera).squaredNorm());
  }
  return std::sqrt(nearest_sq);
}

// Whether p_camera lies in the model's box grown by the search radius: points outside it are
// farther than the search radius from the surface, and not searched.
bool DefaultTouchDetector::InSearchBox(const Eigen::Vector3f& p_camera) const {
  const Eigen::Vector3f p_model = model_T_camera_ * p_camera;
  return (p_model.array() >= box_min_model_.array() - params_.search_radius_m).all() &&
         (p_model.array() <= box_max_model_.array() + params_.search_radius_m).all();
}

// Whether some of the region's points lie within the search radius of the rendered surface
// (at most 64 of its points inside the search box are searched, spread over it).
bool DefaultTouchDetector::Reaches(const Candidate& candidate) const {
  const auto in_box = [&](std::size_t k) { return InSearchBox(measured_camera_[static_cast<std::size_t>(members_[k])]); };
  std::size_t n_in_box = 0;
  for (std::size_t k = candidate.begin; k < candidate.end; ++k) n_in_box += in_box(k) ? 1 : 0;
  if (n_in_box == 0) return false;
  const std::size_t stride = std::max<std::size_t>(1, n_in_box / 64);
  std::size_t n_seen = 0;
  Eigen::Vector3f nearest;
  for (std::size_t k = candidate.begin; k < candidate.end; ++k) {
    if (!in_box(k) || n_seen++ % stride != 0) continue;
    const auto i = static_cast<std::size_t>(members_[k]);
    if (NearestSurface(measured_camera_[i], 2, nearest) < params_.search_radius_m) return true;
  }
  return false;
}

float DefaultTouchDetector::NearestSurface(const Eigen::Vector3f& p_camera, int stride, Eigen::Vector3f& nearest) const {
  const CropRect& r = model_depth_.rect;
  const float z = std::max(p_camera.z(), 0.05F);
  const Eigen::Vector2f uv = intrinsics_.Project(Eigen::Vector3f(p_camera.x(), p_camera.y(), z));
  const int radius_px = std::min(24, static_cast<int>(std::ceil(params_.search_radius_m * intrinsics_.fx_px / z)));
  const int cx = static_cast<int>(std::lround(uv.x()));
  const int cy = static_cast<int>(std::lround(uv.y()));
  const int x_begin = std::max(r.x0, cx - radius_px);
  const int x_end = std::min(r.x0 + r.width - 1, cx + radius_px);
  const int y_begin = std::max(r.y0, cy - radius_px);
  const int y_end = std::min(r.y0 + r.height - 1, cy + radius_px);
  float best_sq = params_.search_radius_m * params_.search_radius_m;
  bool found = false;
  for (int y = y_begin; y <= y_end; y += stride) {
    for (int x = x_begin; x <= x_end; x += stride) {
      const std::size_t i = model_depth_.Index(x, y);
      if (model_depth_.depth_m[i] <= 0.0F) continue;
      const float d_sq = (surface_camera_[i] - p_camera).squaredNorm();
      if (d_sq < best_sq) {
        best_sq = d_sq;
        nearest = surface_camera_[i];
        found = true;
      }
    }
  }
  return found ? std::sqrt(best_sq) : params_.search_radius_m;
}

// The fingertip's end sphere (radius fixed) fitted to the tip points by Gauss-Newton, started
// behind their mean (the camera sees the sphere's front), with a weak pull to that start.
Eigen::Vector3f DefaultTouchDetector::FitSphere(const std::vector<Eigen::Vector3f>& tip, const Eigen::Vector3f& tip_mean,
                                                float radius) const {
  const Eigen::Vector3f start = tip_mean + (2.0F / 3.0F) * radius * tip_mean.normalized();
  Eigen::Vector3f centre = start;
  constexpr float kPrior = 1.0F;  // weight of the start, in points
  for (int iteration = 0; iteration < params_.sphere_iterations; ++iteration) {
    Eigen::Matrix3f h = kPrior * Eigen::Matrix3f::Identity();
    Eigen::Vector3f g = kPrior * (centre - start);
    for (const Eigen::Vector3f& p : tip) {
      const Eigen::Vector3f offset = centre - p;
      const float length = offset.norm();
      if (length < 1e-6F) continue;
      const Eigen::Vector3f jacobian = offset / length;
      h += jacobian * jacobian.transpose();
      g += jacobian * (length - radius);
    }
    centre -= h.ldlt().solve(g);
  }
  return centre;
}

// The fingertip's end sphere (radius fixed): the finger near the tip is a cylinder of that
// radius. Its axis direction from the principal axis of the finger points near the tip, its
// line by Gauss-Newton on the points' distances to it (trimmed: the sensor's lateral noise
// gives edge pixels a neighbour's depth), then the sphere's place along the line by the
// points of the end cap.
Eigen::Vector3f DefaultTouchDetector::FitFingertip(const Eigen::Vector3f& tip_mean, float radius) const {
  const float reach_sq = params_.fingertip_reach_m * params_.fingertip_reach_m;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  int n = 0;
  for (const FingerPoint& point : finger_) {
    if ((point.p_camera - tip_mean).squaredNorm() > reach_sq) continue;
    mean += point.p_camera;
    ++n;
  }
  const Eigen::Vector3f fallback = tip_mean + (2.0F / 3.0F) * radius * tip_mean.normalized();
  if (n < 6) return fallback;
  mean /= static_cast<float>(n);
  Eigen::Matrix3f scatter = Eigen::Matrix3f::Zero();
  for (const FingerPoint& point : finger_) {
    if ((point.p_camera - tip_mean).squaredNorm() > reach_sq) continue;
    const Eigen::Vector3f d = point.p_camera - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eigen(scatter);
  Eigen::Vector3f axis = eigen.eigenvectors().col(2);
  if (axis.dot(tip_mean - mean) < 0.0F) axis = -axis;
  // The axis line through `line`, perpendicular offsets only; started behind the points.
  const Eigen::Vector3f view = mean.normalized();
  Eigen::Vector3f behind = view - view.dot(axis) * axis;
  behind = behind.norm() > 1e-3F ? behind.normalized() : Eigen::Vector3f::Zero();
  Eigen::Vector3f line = mean + (2.0F / 3.0F) * radius * behind;
  for (int iteration = 0; iteration < 2 * params_.sphere_iterations; ++iteration) {
    const bool trim = iteration >= params_.sphere_iterations;
    Eigen::Matrix3f h = 1e-3F * Eigen::Matrix3f::Identity();
    Eigen::Vector3f g = Eigen::Vector3f::Zero();
    for (const FingerPoint& point : finger_) {
      if ((point.p_camera - tip_mean).squaredNorm() > reach_sq) continue;
      Eigen::Vector3f offset = line - point.p_camera;
      offset -= offset.dot(axis) * axis;
      const float length = offset.norm();
      if (length < 1e-6F) continue;
      if (trim && std::abs(length - radius) > params_.sphere_inlier_m) continue;
      const Eigen::Vector3f jacobian = offset / length;  // perpendicular to the axis
      h += jacobian * jacobian.transpose();
      g += jacobian * (length - radius);
    }
    Eigen::Vector3f step = h.ldlt().solve(g);
    step -= step.dot(axis) * axis;
    line -= step;
  }
  // Along the line: where the capsule ends. Every point is scored against the capsule whose
  // end sphere sits at t (the cylinder before t, the sphere beyond), so a sphere placed past
  // the end leaves the cap's points inside the cylinder, and one placed short leaves the
  // cylinder's points outside the sphere.
  float t_end = -std::numeric_limits<float>::infinity();
  for (const FingerPoint& point : finger_) {
    if ((point.p_camera - tip_mean).squaredNorm() > reach_sq) continue;
    t_end = std::max(t_end, (point.p_camera - line).dot(axis));
  }
  const float inlier_sq = params_.sphere_inlier_m * params_.sphere_inlier_m;
  float best_t = t_end - radius;
  float best_cost = std::numeric_limits<float>::infinity();
  for (float t = t_end - 1.5F * radius; t <= t_end + 0.25F * radius; t += 0.0005F) {
    const Eigen::Vector3f c = line + t * axis;
    float cost = 0.0F;
    for (const FingerPoint& point : finger_) {
      if ((point.p_camera - tip_mean).squaredNorm() > reach_sq) continue;
      const Eigen::Vector3f offset = point.p_camera - line;
      const float along = offset.dot(axis);
      const float distance = along > t ? (point.p_camera - c).norm() : (offset - along * axis).norm();
      cost += std::min((distance - radius) * (distance - radius), inlier_sq);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_t = t;
    }
  }
  return line + best_t * axis;
}

namespace {

float MedianOf(std::vector<float> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

// The radius the fit uses: once held touches have calibrated it, the median of the last
// calibrations; before, the median of this sequence's measured radii once there are enough
// of them; else finger_radius_m.
float DefaultTouchDetector::FingerRadius() const {
  if (!params_.estimate_radius) return params_.finger_radius_m;
  if (!calibrated_radii_m_.empty()) return MedianOf(calibrated_radii_m_);
  if (radius_history_.size() < 10) return params_.finger_radius_m;
  return MedianOf(radius_history_);
}

// Whether r is a finger's radius rather than a failed fit's.
bool DefaultTouchDetector::PlausibleRadius(float r) const {
  return r >= 0.5F * params_.finger_radius_m && r <= 1.5F * params_.finger_radius_m;
}

// A held touch that has ended: the median of its frames' implied radii, but for its first and
// last kCalibrationTrimFrames (pressing on and lifting off), calibrates the radius when that
// leaves calibration_frames of them.
void DefaultTouchDetector::CalibrateRadius() {
  constexpr std::size_t kCalibrationTrimFrames = 10;
  const std::size_t n = touch_implied_radii_m_.size();
  if (params_.calibration_frames > 0 && n >= 2 * kCalibrationTrimFrames + static_cast<std::size_t>(params_.calibration_frames)) {
    const auto trim = static_cast<std::ptrdiff_t>(kCalibrationTrimFrames);
    const float r = MedianOf(std::vector<float>(touch_implied_radii_m_.begin() + trim, touch_implied_radii_m_.end() - trim));
    if (PlausibleRadius(r)) {
      calibrated_radii_m_.push_back(r);
      if (calibrated_radii_m_.size() > 5) calibrated_radii_m_.erase(calibrated_radii_m_.begin());
    }
  }
  touch_implied_radii_m_.clear();
}

// One measurement of the finger's radius: the sphere fit with the radius free, from the
// fixed-radius fit; kept when plausible (the fit on a small cap is noisy: the median of many
// frames is what is used).
void DefaultTouchDetector::MeasureRadius(const std::vector<Eigen::Vector3f>& tip, const Eigen::Vector3f& centre,
                                         float radius) {
  if (tip.size() < 20) return;
  Eigen::Vector3f c = centre;
  float r = radius;
  for (int iteration = 0; iteration < params_.sphere_iterations; ++iteration) {
    Eigen::Matrix4f h = 1e-6F * Eigen::Matrix4f::Identity();
    Eigen::Vector4f g = Eigen::Vector4f::Zero();
    for (const Eigen::Vector3f& p : tip) {
      const Eigen::Vector3f offset = c - p;
      const float length = offset.norm();
      if (length < 1e-6F) continue;
      Eigen::Vector4f jacobian = Eigen::Vector4f::Zero();
      jacobian(0) = offset.x() / length;
      jacobian(1) = offset.y() / length;
      jacobian(2) = offset.z() / length;
      jacobian(3) = -1.0F;
      h += jacobian * jacobian.transpose();
      g += jacobian * (length - r);
    }
    const Eigen::Vector4f step = h.ldlt().solve(g);
    c -= Eigen::Vector3f(step(0), step(1), step(2));
    r -= step(3);
  }
  if (!PlausibleRadius(r)) return;
  radius_history_.push_back(r);
  if (radius_history_.size() > 90) radius_history_.erase(radius_history_.begin());
}

void DefaultTouchDetector::MeasureFinger(TouchResult& result) {
  // Coarse distances to the surface on every finger point, refined near the nearest.
  float coarse_min = std::numeric_limits<float>::infinity();
  for (FingerPoint& point : finger_) {
    if (!InSearchBox(point.p_camera)) {
      point.surface_distance_m = params_.search_radius_m;
      continue;
    }
    point.surface_distance_m = NearestSurface(point.p_camera, 2, point.surface_camera);
    coarse_min = std::min(coarse_min, point.surface_distance_m);
  }
  const float refine_limit = coarse_min + params_.near_band_m + params_.tip_length_m + 0.004F;
  float d_min = std::numeric_limits<float>::infinity();
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (FingerPoint& point : finger_) {
    centroid += point.p_camera;
    if (point.surface_distance_m <= refine_limit && point.surface_distance_m < params_.search_radius_m) {
      point.surface_distance_m = NearestSurface(point.p_camera, 1, point.surface_camera);
    }
    d_min = std::min(d_min, point.surface_distance_m);
  }
  centroid /= static_cast<float>(finger_.size());
  // The finger's direction: from its centroid to the points nearest the surface.
  Eigen::Vector3f near_mean = Eigen::Vector3f::Zero();
  Eigen::Vector3f near_surface = Eigen::Vector3f::Zero();
  int n_near = 0;
  for (const FingerPoint& point : finger_) {
    if (point.surface_distance_m > d_min + params_.near_band_m) continue;
    near_mean += point.p_camera;
    near_surface += point.surface_camera;
    ++n_near;
  }
  near_mean /= static_cast<float>(n_near);
  near_surface /= static_cast<float>(n_near);
  Eigen::Vector3f axis = near_mean - centroid;
  if (axis.norm() < 0.005F) axis = near_surface - near_mean;
  if (axis.norm() < 1e-6F) axis = Eigen::Vector3f::UnitZ();
  axis.normalize();
  // The tip: the points near the surface farthest along the finger.
  const float band = d_min + params_.near_band_m + params_.tip_length_m;
  float extreme = -std::numeric_limits<float>::infinity();
  for (const FingerPoint& point : finger_) {
    if (point.surface_distance_m <= band) extreme = std::max(extreme, (point.p_camera - centroid).dot(axis));
  }
  std::vector<Eigen::Vector3f>& tip = vertices_camera_;  // reused scratch (the mesh is rendered already)
  tip.clear();
  for (const FingerPoint& point : finger_) {
    if (point.surface_distance_m <= band && (point.p_camera - centroid).dot(axis) >= extreme - params_.tip_length_m) {
      tip.push_back(point.p_camera);
    }
  }
  Eigen::Vector3f tip_mean = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& p : tip) tip_mean += p;
  tip_mean /= static_cast<float>(tip.size());
  const float radius = FingerRadius();
  const Eigen::Vector3f centre = params_.fit_cylinder ? FitFingertip(tip_mean, radius) : FitSphere(tip, tip_mean, radius);
  if (params_.estimate_radius) MeasureRadius(tip, centre, radius);
  Eigen::Vector3f surface_point = near_surface;
  const float centre_distance = NearestSurface(centre, 1, surface_point);
  result.finger_found = true;
  result.n_finger_px = static_cast<int>(finger_.size());
  result.fingertip_camera_m = centre;
  result.fingertip_px = intrinsics_.Project(tip_mean);
  result.gap_m = centre_distance - radius;
  // The radius that would make this frame's gap zero, for the calibration on held touches. A
  // radius larger by d puts the fitted centre d farther along the line of sight (the camera
  // sees the finger's front): the gap shrinks by d for a finger beside the surface as seen,
  // by 2d for one in front of it. Half the gap never overshoots. (The slope measured by a
  // second fit 1 mm larger did no better on the touch study and costs a fit a frame.)
  frame_implied_radius_m_ = radius + 0.5F * result.gap_m;
  // The nearest surface point (camera frame here; mapped to the model frame by the caller),
  // when the surface is within the search radius.
  if (centre_distance < params_.search_radius_m) result.contact_model_m = surface_point;
}

// The pending touch's contact, once it has settled: the median (per coordinate) of the last
// min_down_frames contact points, when each lies within max_down_spread_m of it, or after
// 3 × min_down_frames contact frames in any case; else none.
std::optional<Eigen::Vector3f> DefaultTouchDetector::SettledContact() const {
  const auto n = static_cast<std::size_t>(params_.min_down_frames);
  if (down_contacts_model_m_.size() < n) return std::nullopt;
  Eigen::Vector3f median;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<float> values;
    for (std::size_t k = down_contacts_model_m_.size() - n; k < down_contacts_model_m_.size(); ++k) {
      values.push_back(down_contacts_model_m_[k](axis));
    }
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n / 2), values.end());
    median(axis) = values[n / 2];
  }
  const bool settled = std::all_of(down_contacts_model_m_.end() - static_cast<std::ptrdiff_t>(n), down_contacts_model_m_.end(),
                                   [&](const Eigen::Vector3f& p) { return (p - median).norm() <= params_.max_down_spread_m; });
  if (settled || down_gaps_m_.size() >= 3 * n) return median;
  return std::nullopt;
}

// Whether the pending touch's last min_down_frames gaps (each within enter_max_gap_m) make
// a touch: each within enter_gap_m, or their mean within enter_mean_gap_m (one noisy frame
// over enter_gap_m among clear contacts then does not start the count again).
bool DefaultTouchDetector::DownConfirmed() const {
  const auto n = static_cast<std::size_t>(params_.min_down_frames);
  if (down_gaps_m_.size() < n) return false;  // not yet min_down_frames of them
  const auto first = down_gaps_m_.end() - static_cast<std::ptrdiff_t>(n);
  if (std::all_of(first, down_gaps_m_.end(), [&](float gap_m) { return gap_m <= params_.enter_gap_m; })) return true;
  float sum_m = 0.0F;
  for (auto it = first; it != down_gaps_m_.end(); ++it) sum_m += *it;
  return sum_m <= params_.enter_mean_gap_m * static_cast<float>(n);
}

void DefaultTouchDetector::ApplyHysteresis(const TouchInput& input, TouchResult& result) {
  const bool was_touching = touching_;
  const float limit = touching_ ? params_.leave_gap_m : params_.enter_gap_m;
  result.contact = result.finger_found && result.gap_m <= limit;
  // A frame of a touch about to start: near enough to count toward it.
  const bool pending = !touching_ && result.finger_found && result.gap_m <= params_.enter_max_gap_m;
  if ((result.contact || pending) && result.contact_model_m) {
    const Eigen::Vector3f contact = *result.contact_model_m;
    smoothed_contact_model_m_ = smoothed_contact_model_m_ && (touching_ || !down_gaps_m_.empty())
                                    ? params_.contact_smoothing * *smoothed_contact_model_m_ +
                                          (1.0F - params_.contact_smoothing) * contact
                                    : contact;
  }
  if (!touching_) {
    if (!pending) {
      down_gaps_m_.clear();
      down_contacts_model_m_.clear();
    } else {
      down_gaps_m_.push_back(result.gap_m);
      if (result.contact_model_m) down_contacts_model_m_.push_back(*result.contact_model_m);
    }
    if (DownConfirmed()) {
      const std::optional<Eigen::Vector3f> settled = SettledContact();
      if (settled || down_contacts_model_m_.empty()) {
        touching_ = true;
        up_count_ = 0;
        missing_count_ = 0;
        if (settled) smoothed_contact_model_m_ = settled;
        down_contacts_model_m_.clear();
        down_gaps_m_.clear();
      }
    }
  } else if (result.contact) {
    up_count_ = 0;
    missing_count_ = 0;
  } else if (!result.finger_found || !result.contact_model_m) {
    // No finger, or one whose tip reaches no surface within search_radius_m: the tip hidden
    // for a frame (another part of the hand was measured), not a lift, which passes through
    // the gaps between leave_gap_m and that radius first.
    if (++missing_count_ > params_.max_missing_frames) touching_ = false;
  } else if (++up_count_ >= params_.min_up_frames) {
    touching_ = false;
  }
  result.touching = touching_;
  if (was_touching && touching_ && result.contact && frame_implied_radius_m_) {
    touch_implied_radii_m_.push_back(*frame_implied_radius_m_);
  } else if (was_touching && !touching_) {
    CalibrateRadius();
  }
  // While a touch is under way (or about to be), the contact is the smoothed one.
  const bool down_pending = !touching_ && !down_gaps_m_.empty();
  if (!touching_ && !down_pending) {
    held_fingertip_model_m_.reset();
  } else if (result.contact || pending) {
    held_fingertip_model_m_ = model_T_camera_ * result.fingertip_camera_m;
  }
  if ((touching_ || down_pending) && smoothed_contact_model_m_) result.contact_model_m = smoothed_contact_model_m_;
  if (!touching_ && !down_pending && !result.contact) smoothed_contact_model_m_.reset();
  if (result.contact_model_m && input.zones != nullptr) result.zone_id = input.zones->ZoneIdAt(*result.contact_model_m);
}

TouchResult DefaultTouchDetector::Update(const TouchInput& input) {
  const auto start = std::chrono::steady_clock::now();
  TouchResult result;
  frame_implied_radius_m_.reset();
  if (input.frame == nullptr || input.frame->depth.empty()) {
    result.problem = "touch: the frame has no depth image";
  } else if (input.model == nullptr) {
    result.problem = "touch: no prepared model";
  } else if (const auto problem = input.frame->intrinsics.Problem()) {
    result.problem = "touch: the frame's intrinsics: " + *problem;
  } else if (input.frame->depth.width != input.frame->intrinsics.width_px ||
             input.frame->depth.height != input.frame->intrinsics.height_px) {
    result.problem = "touch: the depth image's size differs from its intrinsics'";
  } else if (!input.tracked) {
    result.problem = kNotTrackedProblem;
  }
  if (!result.problem.empty()) {
    ApplyHysteresis(input, result);
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  result.valid = true;
  intrinsics_ = input.frame->intrinsics;
  if (input.mesh != hues_of_) {  // the model's hues, once per mesh
    hues_of_ = input.mesh;
    model_hues_.clear();
    if (input.mesh != nullptr) {
      for (const Rgb8& color : input.mesh->colors) {
        const Hsv hsv = ToHsv(color);
        if (hsv.s < params_.color_min_saturation) continue;
        const bool known = std::any_of(model_hues_.begin(), model_hues_.end(),
                                       [&](const Hsv& m) { return HueDistance(m.h, hsv.h) < 0.01F; });
        if (!known) model_hues_.push_back(hsv);
        if (model_hues_.size() > 64) break;
      }
    }
  }
  const PreparedModel& model = *input.model;
  model_T_camera_ = input.camera_T_model.inverse(Eigen::Isometry);
  box_min_model_ = model.box_min_model;
  box_max_model_ = model.box_max_model;
  const CropRect rect =
      ProjectBoxToCrop(model.box_min_model, model.box_max_model, params_.crop_margin_m, input.camera_T_model, intrinsics_);
  if (!rect.empty()) {
    RenderModel(input, rect);
    if (model_z_max_m_ > 0.0F) {
      Classify(input);
      if (SelectFinger()) {
        MeasureFinger(result);
        if (result.contact_model_m) result.contact_model_m = model_T_camera_ * *result.contact_model_m;
      }
    }
  }
  ApplyHysteresis(input, result);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace touchtrack
