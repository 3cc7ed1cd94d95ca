#include "touchtrack/touch/thesis_touch_detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {

namespace {

struct Point2 {
  float x = 0.0F;
  float y = 0.0F;
};

float Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; counter-clockwise, no repeated points.
std::vector<Point2> ConvexHull(std::vector<Point2> points) {
  std::sort(points.begin(), points.end(), [](const Point2& a, const Point2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (points.size() < 3) return points;
  std::vector<Point2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point2& p : points) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p) <= 0.0F) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0F) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

float PolygonArea(const std::vector<Point2>& polygon) {
  float twice = 0.0F;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point2& a = polygon[i];
    const Point2& b = polygon[(i + 1) % polygon.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5F * std::abs(twice);
}

bool ColourMatches(const Hsv& pixel, const Hsv& object, const ThesisTouchParams& params) {
  if (HueDistance(pixel.h, object.h) > params.hue_tolerance) return false;
  if (std::abs(pixel.s - object.s) > params.saturation_tolerance) return false;
  return params.value_tolerance <= 0.0F || std::abs(pixel.v - object.v) <= params.value_tolerance;
}

}  // namespace

ThesisTouchDetector::ThesisTouchDetector(const ThesisTouchParams& params) : params_(params) {
  CheckParamRanges(params_);
}

TouchResult ThesisTouchDetector::Update(const TouchInput& input) {
  const auto start = std::chrono::steady_clock::now();
  TouchResult result;
  const auto finish = [&]() {
    result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  if (!input.tracked) {
    result.problem = kNotTrackedProblem;  // (no hysteresis: a touch ends at once)
  } else if (input.frame == nullptr || input.frame->depth.empty()) {
    result.problem = "touch.thesis: the frame has no depth image";
  } else if (input.model == nullptr) {
    result.problem = "touch.thesis: no prepared model";
  } else if (!input.frame->HasColor() || input.frame->color.width != input.frame->depth.width ||
             input.frame->color.height != input.frame->depth.height) {
    result.problem = "touch.thesis: the frame has no registered colour; the thesis' mode segments the hand by colour";
  } else if (!input.object_color) {
    result.problem = "touch.thesis: no object colour; the thesis' mode needs the object's solid colour";
  } else if (const auto problem = input.frame->intrinsics.Problem()) {
    result.problem = "touch.thesis: the frame's intrinsics: " + *problem;
  }
  if (!result.problem.empty()) return finish();
  result.valid = true;
  const RgbdFrame& frame = *input.frame;
  const CameraIntrinsics& intrinsics = frame.intrinsics;
  const PreparedModel& model = *input.model;
  // 1. The crop: the model's box at the pose grown by the tolerance, in 3D.
  const CropRect rect = ProjectBoxToCrop(model.box_min_model, model.box_max_model, params_.crop_tolerance_m,
                                         input.camera_T_model, intrinsics);
  if (rect.empty()) return finish();
  const Pose model_T_camera = input.camera_T_model.inverse(Eigen::Isometry);
  const Eigen::Vector3f lo = model.box_min_model - Eigen::Vector3f::Constant(params_.crop_tolerance_m);
  const Eigen::Vector3f hi = model.box_max_model + Eigen::Vector3f::Constant(params_.crop_tolerance_m);
  const Hsv object = ToHsv(*input.object_color);
  // 2. Hand points by colour; 3. the finger: within finger_width_m of the nearest.
  finger_depth_.assign(static_cast<std::size_t>(rect.width) * static_cast<std::size_t>(rect.height), 0.0F);
  float nearest_m = std::numeric_limits<float>::infinity();
  for (int y = rect.y0; y < rect.y0 + rect.height; ++y) {
    for (int x = rect.x0; x < rect.x0 + rect.width; ++x) {
      const float z = frame.DepthAtM(x, y);
      if (z <= 0.0F) continue;
      const Eigen::Vector3f p = intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), z);
      const Eigen::Vector3f p_model = model_T_camera * p;
      if ((p_model.array() < lo.array()).any() || (p_model.array() > hi.array()).any()) continue;
      if (input.ground_camera && input.ground_camera->SignedDistanceM(p) < params_.ground_margin_m) continue;
      if (ColourMatches(ToHsv(frame.color.at(x, y)), object, params_)) continue;
      finger_depth_[static_cast<std::size_t>((y - rect.y0) * rect.width + (x - rect.x0))] = z;
      nearest_m = std::min(nearest_m, z);
    }
  }
  for (float& z : finger_depth_) {
    if (z > nearest_m + params_.finger_width_m) z = 0.0F;
  }
  // 4. The binary projection's regions (8-connected) and their convex hulls; the crop is
  // scaled by `scale` into the projection image, so areas scale by scale².
  const float scale = std::min(static_cast<float>(params_.projection_width_px) / static_cast<float>(rect.width),
                               static_cast<float>(params_.projection_height_px) / static_cast<float>(rect.height));
  component_.assign(finger_depth_.size(), -1);
  std::vector<Point2> best_hull;
  std::vector<int> best_pixels;
  float best_area = 0.0F;
  int n_components = 0;
  std::vector<Point2> corners;
  for (std::size_t seed = 0; seed < finger_depth_.size(); ++seed) {
    if (finger_depth_[seed] <= 0.0F || component_[seed] >= 0) continue;
    const int id = n_components++;
    queue_.assign(1, static_cast<int>(seed));
    component_[seed] = id;
    corners.clear();
    for (std::size_t head = 0; head < queue_.size(); ++head) {
      const int i = queue_[head];
      const int x = i % rect.width;
      const int y = i / rect.width;
      for (int dy = 0; dy <= 1; ++dy) {
        for (int dx = 0; dx <= 1; ++dx) corners.push_back({static_cast<float>(x + dx), static_cast<float>(y + dy)});
      }
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx;
          const int ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= rect.width || ny >= rect.height) continue;
          const auto j = static_cast<std::size_t>(ny * rect.width + nx);
          if (finger_depth_[j] <= 0.0F || component_[j] >= 0) continue;
          component_[j] = id;
          queue_.push_back(static_cast<int>(j));
        }
      }
    }
    std::vector<Point2> hull = ConvexHull(corners);
    const float area = PolygonArea(hull) * scale * scale;
    if (area > best_area) {
      best_area = area;
      best_hull = std::move(hull);
      best_pixels = queue_;
    }
  }
  if (best_area < static_cast<float>(params_.min_hull_px)) return finish();
  // 5. The hull's centre and the fingertip: far from the centre and from the crop's edges.
  Point2 centre;
  for (const int i : best_pixels) {
    centre.x += static_cast<float>(i % rect.width) + 0.5F;
    centre.y += static_cast<float>(i / rect.width) + 0.5F;
  }
  centre.x /= static_cast<float>(best_pixels.size());
  centre.y /= static_cast<float>(best_pixels.size());
  Point2 tip;
  float best_score = -1.0F;
  for (const Point2& v : best_hull) {
    const float to_centre = std::hypot(v.x - centre.x, v.y - centre.y);
    const float to_edge = std::min({v.x, v.y, static_cast<float>(rect.width) - v.x, static_cast<float>(rect.height) - v.y});
    if (to_centre + to_edge > best_score) {
      best_score = to_centre + to_edge;
      tip = v;
    }
  }
  int tip_pixel = best_pixels.front();
  float tip_best = std::numeric_limits<float>::infinity();
  for (const int i : best_pixels) {
    const float d = std::hypot(static_cast<float>(i % rect.width) + 0.5F - tip.x, static_cast<float>(i / rect.width) + 0.5F - tip.y);
    if (d < tip_best) {
      tip_best = d;
      tip_pixel = i;
    }
  }
  const int tip_x = tip_pixel % rect.width + rect.x0;
  const int tip_y = tip_pixel / rect.width + rect.y0;
  const float tip_z = finger_depth_[static_cast<std::size_t>(tip_pixel)];
  result.finger_found = true;
  result.n_finger_px = static_cast<int>(best_pixels.size());
  result.fingertip_px = Eigen::Vector2f(static_cast<float>(tip_x), static_cast<float>(tip_y));
  result.fingertip_camera_m = intrinsics.Unproject(static_cast<float>(tip_x), static_cast<float>(tip_y), tip_z);
  // 6. The model's depth at the fingertip's pixel.
  if (input.mesh != nullptr && input.mesh->HasFaces()) {
    RenderCropDepth(*input.mesh, input.camera_T_model, intrinsics, rect, 0.05F, model_depth_, vertices_camera_);
  } else {
    SplatCropDepth(model.points_model, input.camera_T_model, intrinsics, rect, 1.5F * model.sample_spacing_m, 0.05F,
                   model_depth_);
  }
  const float model_z = model_depth_.At(tip_x, tip_y);
  if (model_z <= 0.0F) {
    result.gap_m = std::numeric_limits<float>::infinity();
    return finish();
  }
  result.gap_m = model_z - tip_z;
  result.contact = std::abs(result.gap_m) < params_.touch_threshold_m;
  result.touching = result.contact;
  const Eigen::Vector3f surface = intrinsics.Unproject(static_cast<float>(tip_x), static_cast<float>(tip_y), model_z);
  result.contact_model_m = model_T_camera * surface;
  if (input.zones != nullptr) result.zone_id = input.zones->ZoneIdAt(*result.contact_model_m);
  return finish();
}

}  // namespace touchtrack
