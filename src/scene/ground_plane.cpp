// Ground plane from three clicked pixels (thesis §3.2.2: normal = AB × AC) or by RANSAC,
// and removal of everything on or below it.
#include "touchtrack/scene/ground_plane.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "touchtrack/core/error.h"
#include "touchtrack/core/split_mix.h"

namespace touchtrack {
namespace {

std::string PixelText(const Eigen::Vector2i& pixel) {
  std::string text = "(";
  text += std::to_string(pixel.x());
  text += ", ";
  text += std::to_string(pixel.y());
  text += ")";
  return text;
}

// Depth at the pixel, or the median of the measured depths within radius_px; 0 when none.
float DepthNear(const RgbdFrame& frame, const Eigen::Vector2i& pixel, int radius_px) {
  const float at = frame.DepthAtM(pixel.x(), pixel.y());
  if (at > 0.0F) return at;
  std::vector<float> found;
  for (int y = pixel.y() - radius_px; y <= pixel.y() + radius_px; ++y) {
    for (int x = pixel.x() - radius_px; x <= pixel.x() + radius_px; ++x) {
      if (x < 0 || y < 0 || x >= frame.depth.width || y >= frame.depth.height) continue;
      const float z = frame.DepthAtM(x, y);
      if (z > 0.0F) found.push_back(z);
    }
  }
  if (found.empty()) return 0.0F;
  const auto middle = found.begin() + static_cast<std::ptrdiff_t>(found.size() / 2);
  std::nth_element(found.begin(), middle, found.end());
  return *middle;
}

// The plane n · p = d through `point` with normal `n`, flipped to face the camera at the origin.
Plane OrientedPlane(Eigen::Vector3f n, const Eigen::Vector3f& point) {
  float d = n.dot(point);
  if (d > 0.0F) {  // the origin's signed distance is −d; make it positive
    n = -n;
    d = -d;
  }
  return {n, d};
}

// Count, centroid and covariance of the points within inlier_distance_m of `plane`.
struct InlierMoments {
  std::size_t n = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
InlierMoments MomentsOfInliers(const std::vector<Eigen::Vector3f>& points, const Plane& plane, float inlier_distance_m) {
  InlierMoments m;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : points) {
    if (std::abs(plane.SignedDistanceM(p)) > inlier_distance_m) continue;
    const Eigen::Vector3d q = p.cast<double>();
    sum += q;
    sum_outer.noalias() += q * q.transpose();
    ++m.n;
  }
  if (m.n == 0) return m;
  m.mean = sum / static_cast<double>(m.n);
  m.covariance = sum_outer / static_cast<double>(m.n) - m.mean * m.mean.transpose();
  return m;
}

// Least-squares plane (centroid and smallest principal axis) of the points within
// inlier_distance_m of `plane`; false when fewer than 3.
bool RefitOnInliers(const std::vector<Eigen::Vector3f>& points, float inlier_distance_m, Plane& plane) {
  const InlierMoments m = MomentsOfInliers(points, plane, inlier_distance_m);
  if (m.n < 3) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(m.covariance);
  const Eigen::Vector3f normal = solver.eigenvectors().col(0).cast<float>().normalized();
  if (!normal.allFinite()) return false;
  plane = OrientedPlane(normal, m.mean.cast<float>());
  return true;
}

// How far the points within inlier_distance_m of the plane span across it: the 5th–95th
// percentile range along the narrower principal direction of the plane (0 with < 3 of them).
float InlierExtentM(const std::vector<Eigen::Vector3f>& points, const Plane& plane, float inlier_distance_m) {
  const InlierMoments m = MomentsOfInliers(points, plane, inlier_distance_m);
  if (m.n < 3) return 0.0F;
  // The eigenvectors, ascending: the first is about the normal, the second the narrower
  // direction within the plane.
  const Eigen::Vector3f across =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.covariance).eigenvectors().col(1).cast<float>();
  const Eigen::Vector3f mean = m.mean.cast<float>();
  std::vector<float> offsets;
  offsets.reserve(m.n);
  for (const Eigen::Vector3f& p : points) {
    if (std::abs(plane.SignedDistanceM(p)) <= inlier_distance_m) offsets.push_back((p - mean).dot(across));
  }
  const auto at = [&](std::size_t percent) {
    const auto k = static_cast<std::ptrdiff_t>(percent * (offsets.size() - 1) / 100);
    std::nth_element(offsets.begin(), offsets.begin() + k, offsets.end());
    return offsets[static_cast<std::size_t>(k)];
  };
  const float low = at(5);
  return at(95) - low;
}

}  // namespace

Plane PlaneFromPixels(const RgbdFrame& frame, const std::array<Eigen::Vector2i, 3>& pixels,
                      const PlaneFromPixelsParams& params) {
  const std::string where = "plane from pixels";
  if (frame.depth.empty()) throw Error(where + ": the frame has no depth image; expected a depth frame");
  std::array<Eigen::Vector3f, 3> p_camera;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector2i& pixel = pixels[i];
    if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= frame.depth.width || pixel.y() >= frame.depth.height) {
      std::string message = where;
      message += ": pixel ";
      message += std::to_string(i + 1);
      message += " ";
      message += PixelText(pixel);
      message += " is outside the ";
      message += std::to_string(frame.depth.width);
      message += "x";
      message += std::to_string(frame.depth.height);
      message += " image";
      throw Error(message);
    }
    const float z_m = DepthNear(frame, pixel, params.search_radius_px);
    if (!(z_m > 0.0F) || !std::isfinite(z_m)) {
      std::string message = where;
      message += ": pixel ";
      message += std::to_string(i + 1);
      message += " ";
      message += PixelText(pixel);
      message += " has no depth within ";
      message += std::to_string(params.search_radius_px);
      message += " px; expected pixels on a measured surface";
      throw Error(message);
    }
    p_camera[i] = frame.intrinsics.Unproject(static_cast<float>(pixel.x()), static_cast<float>(pixel.y()), z_m);
  }
  // The smallest angle of the triangle: 0 for collinear or coincident points.
  float smallest_deg = 180.0F;
  for (std::size_t i = 0; i < 3; ++i) {
    const Eigen::Vector3f a = p_camera[(i + 1) % 3] - p_camera[i];
    const Eigen::Vector3f b = p_camera[(i + 2) % 3] - p_camera[i];
    const float denominator = a.norm() * b.norm();
    const float angle_deg =
        denominator > 1e-12F ? std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0F / std::numbers::pi_v<float> : 0.0F;
    smallest_deg = std::min(smallest_deg, angle_deg);
  }
  const Eigen::Vector3f normal = (p_camera[1] - p_camera[0]).cross(p_camera[2] - p_camera[0]);
  if (!(smallest_deg >= params.min_angle_deg) || !(normal.norm() > 0.0F)) {
    std::string message = where;
    message += ": pixels ";
    message += PixelText(pixels[0]);
    message += ", ";
    message += PixelText(pixels[1]);
    message += ", ";
    message += PixelText(pixels[2]);
    message += " give collinear points (smallest angle ";
    message += std::to_string(smallest_deg);
    message += " deg, below min_angle_deg ";
    message += std::to_string(params.min_angle_deg);
    message += "); expected three points spanning a plane, not on one line";
    throw Error(message);
  }
  return OrientedPlane(normal.normalized(), p_camera[0]);
}

GroundPlaneResult FitGroundPlane(const PointCloud& cloud_camera, const GroundPlaneParams& params) {
  GroundPlaneResult result;
  const std::vector<Eigen::Vector3f>& points = cloud_camera.points;
  result.n_points = points.size();
  if (points.size() < 3) {
    result.reason = "fewer than 3 points; no plane to fit";
    return result;
  }
  // Hypotheses are scored on an evenly spread subsample (every k-th point of the cloud).
  const std::size_t n_sample = std::min(points.size(), static_cast<std::size_t>(std::max(params.n_sample_points, 3)));
  std::vector<Eigen::Vector3f> sample(n_sample);
  for (std::size_t i = 0; i < n_sample; ++i) sample[i] = points[i * points.size() / n_sample];

  SplitMix64 rng(params.seed);
  Plane best;
  double best_score = -1.0;
  for (int iteration = 0; iteration < params.n_iterations; ++iteration) {
    const Eigen::Vector3f& a = sample[rng.Below(n_sample)];
    const Eigen::Vector3f& b = sample[rng.Below(n_sample)];
    const Eigen::Vector3f& c = sample[rng.Below(n_sample)];
    const Eigen::Vector3f cross = (b - a).cross(c - a);
    const float cross_norm = cross.norm();
    // Degenerate (coincident or collinear) draws give no plane.
    if (!(cross_norm > 1e-9F) || !(cross_norm > 1e-3F * (b - a).norm() * (c - a).norm())) continue;
    const Plane plane = OrientedPlane(cross / cross_norm, a);
    std::size_t n_inliers = 0;
    for (const Eigen::Vector3f& p : sample) {
      n_inliers += static_cast<std::size_t>(std::abs(plane.SignedDistanceM(p)) <= params.inlier_distance_m);
    }
    const double score = static_cast<double>(n_inliers) *
                         (1.0 + static_cast<double>(params.up_weight) * std::max(0.0F, -plane.n_camera.y()));
    if (score > best_score) {
      best_score = score;
      best = plane;
    }
  }
  if (best_score < 0.0) {
    result.reason = "every RANSAC draw was degenerate (the points are collinear); no plane";
    return result;
  }
  for (int i = 0; i < params.n_refine_iterations; ++i) {
    if (!RefitOnInliers(points, params.inlier_distance_m, best)) break;
  }
  double sum_sq = 0.0;
  std::size_t n_inliers = 0;
  for (const Eigen::Vector3f& p : points) {
    const float distance = best.SignedDistanceM(p);
    if (std::abs(distance) > params.inlier_distance_m) continue;
    sum_sq += static_cast<double>(distance) * static_cast<double>(distance);
    ++n_inliers;
  }
  result.plane = best;
  result.n_inliers = n_inliers;
  result.rms_m = n_inliers > 0 ? static_cast<float>(std::sqrt(sum_sq / static_cast<double>(n_inliers))) : 0.0F;
  const double fraction = static_cast<double>(n_inliers) / static_cast<double>(points.size());
  if (fraction < static_cast<double>(params.min_inlier_fraction)) {
    result.reason = "the best plane holds ";
    result.reason += std::to_string(n_inliers);
    result.reason += " of ";
    result.reason += std::to_string(points.size());
    result.reason += " points, below min_inlier_fraction ";
    result.reason += std::to_string(params.min_inlier_fraction);
    return result;
  }
  result.extent_m = InlierExtentM(sample, best, params.inlier_distance_m);
  if (result.extent_m < params.min_extent_m) {
    std::ostringstream reason;
    reason << "the best plane's points span " << result.extent_m << " m across, below min_extent_m "
           << params.min_extent_m << " (a strip, as a table seen edge-on: its tilt is undetermined); no plane";
    result.reason = reason.str();
    return result;
  }
  result.valid = true;
  return result;
}

RemovePlaneResult RemovePlane(const PointCloud& cloud_camera, const Plane& plane, float tolerance_m) {
  RemovePlaneResult result;
  PointCloud& out = result.cloud_camera;
  const std::size_t n = cloud_camera.size();
  const bool has_normals = cloud_camera.HasNormals();
  const bool has_colors = cloud_camera.HasColors();
  const bool has_pixels = cloud_camera.HasPixelIndex();
  for (std::size_t i = 0; i < n; ++i) {
    if (!(plane.SignedDistanceM(cloud_camera.points[i]) > tolerance_m)) continue;
    out.points.push_back(cloud_camera.points[i]);
    if (has_normals) out.normals.push_back(cloud_camera.normals[i]);
    if (has_colors) out.colors.push_back(cloud_camera.colors[i]);
    if (has_pixels) out.pixel_index.push_back(cloud_camera.pixel_index[i]);
  }
  result.n_removed = n - out.size();
  return result;
}

}  // namespace touchtrack
