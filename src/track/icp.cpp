#include "touchtrack/track/icp.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Cholesky>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/kd_tree.h"

namespace touchtrack {

Vector6f PointToPlaneJacobian(const Eigen::Vector3f& n_camera, const Eigen::Vector3f& q_camera) {
  Vector6f jacobian;
  jacobian.head<3>() = n_camera;
  jacobian.tail<3>() = q_camera.cross(n_camera);
  return jacobian;
}

namespace {

struct Normals6 {
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  double sum_sq = 0.0;
  int n_candidates = 0;
  int n_pairs = 0;
  int n_occluded = 0;
  int n_inliers = 0;  // pairs whose depths agree within the inlier distance (projective association)

  // One pair: model point p (normal n) and measured point q, camera frame, Huber-weighted.
  void Add(const Eigen::Vector3f& p, const Eigen::Vector3f& n, const Eigen::Vector3f& q, float huber_m) {
    const float residual = n.dot(p - q);
    const float abs_r = std::abs(residual);
    const double weight = abs_r <= huber_m ? 1.0 : static_cast<double>(huber_m / abs_r);
    const Eigen::Matrix<double, 6, 1> jacobian = PointToPlaneJacobian(n, q).cast<double>();
    h.noalias() += weight * jacobian * jacobian.transpose();
    g.noalias() += weight * static_cast<double>(residual) * jacobian;
    sum_sq += static_cast<double>(residual) * static_cast<double>(residual);
    ++n_pairs;
  }
};

// The measured depth (metres) nearest to `expected_z_m` within ±radius px of (u, v), or 0.
float MeasuredDepth(const IcpScene& scene, int u, int v, int radius, float expected_z_m) {
  const DepthImage& depth = *scene.depth;
  float best = 0.0F;
  float best_gap = 1e30F;
  for (int dv = -radius; dv <= radius; ++dv) {
    const int y = v + dv;
    if (y < 0 || y >= depth.height) continue;
    for (int du = -radius; du <= radius; ++du) {
      const int x = u + du;
      if (x < 0 || x >= depth.width) continue;
      const std::uint16_t raw = depth.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(depth.width) +
                                             static_cast<std::size_t>(x)];
      if (raw == 0) continue;
      const float z = static_cast<float>(raw) * scene.depth_unit_m;
      const float gap = std::abs(z - expected_z_m);
      if (gap < best_gap) {
        best_gap = gap;
        best = z;
      }
    }
  }
  return best;
}

// Whether a depth jump to something farther by more than min_jump_m lies within `reach_px`
// of (u, v) along the image's rows or columns: the pixel is at a foreground edge, where a
// depth camera spreads the foreground's depth outward (a Kinect v1 by a pixel or two).
bool NearForegroundEdge(const DepthImage& depth, float unit_m, int u, int v, float z_m, int reach_px, float min_jump_m) {
  const std::uint16_t far_raw = static_cast<std::uint16_t>(std::min(65535.0F, (z_m + min_jump_m) / unit_m));
  for (int d = 1; d <= reach_px; ++d) {
    const int xs[4] = {u - d, u + d, u, u};
    const int ys[4] = {v, v, v - d, v + d};
    for (int k = 0; k < 4; ++k) {
      if (xs[k] < 0 || ys[k] < 0 || xs[k] >= depth.width || ys[k] >= depth.height) continue;
      const std::uint16_t raw = depth.pixels[static_cast<std::size_t>(ys[k]) * static_cast<std::size_t>(depth.width) +
                                             static_cast<std::size_t>(xs[k])];
      if (raw > far_raw) return true;
    }
  }
  return false;
}

// One linearisation at camera_T_model: the point-to-plane normal equations.
Normals6 Linearise(const IcpTemplate& model, const IcpScene& scene, const Pose& camera_T_model, const IcpParams& params) {
  Normals6 out;
  const CameraIntrinsics& k = scene.intrinsics;
  const Eigen::Matrix3f rotation = camera_T_model.linear();
  const Eigen::Vector3f translation = camera_T_model.translation();
  const std::size_t n = model.subset != nullptr ? model.subset->size() : model.points_model->size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = model.subset != nullptr ? (*model.subset)[j] : j;
    const Eigen::Vector3f p = rotation * (*model.points_model)[i] + translation;
    if (p.z() <= 0.0F) continue;
    const Eigen::Vector3f normal = rotation * (*model.normals_model)[i];
    // Facing the camera: the normal against the ray from the camera to the point.
    const float facing = -normal.dot(p);
    if (facing < params.min_normal_dot * p.norm()) continue;
    const float u = k.fx_px * p.x() / p.z() + k.cx_px;
    const float v = k.fy_px * p.y() / p.z() + k.cy_px;
    const int ui = static_cast<int>(std::lround(u));
    const int vi = static_cast<int>(std::lround(v));
    if (ui < 0 || vi < 0 || ui >= scene.depth->width || vi >= scene.depth->height) continue;
    ++out.n_candidates;
    const float z = MeasuredDepth(scene, ui, vi, params.search_radius_px, p.z());
    if (z == 0.0F) continue;
    if (z < p.z() - params.occluder_margin_m) {
      ++out.n_occluded;
      continue;
    }
    // (Its spread depth would pull a surface seen edge-on, a mug's rim, out to it.)
    if (params.edge_reach_px > 0 && facing < params.edge_max_normal_dot * p.norm() &&
        NearForegroundEdge(*scene.depth, scene.depth_unit_m, ui, vi, z, params.edge_reach_px, params.edge_min_jump_m)) {
      --out.n_candidates;
      continue;
    }
    const Eigen::Vector3f q = k.Unproject(static_cast<float>(ui), static_cast<float>(vi), z);
    const float gap_m = std::abs(z - p.z());
    if (gap_m > params.max_distance_m) continue;
    out.n_inliers += gap_m <= params.inlier_distance_m + params.inlier_distance_quad_per_m * z * z ? 1 : 0;
    out.Add(p, normal, q, params.huber_m);
  }
  return out;
}

// The measured points within `radius_m` of `centre_camera` (the object's neighbourhood).
std::vector<Eigen::Vector3f> MeasuredPointsNear(const IcpScene& scene, const Eigen::Vector3f& centre_camera, float radius_m) {
  std::vector<Eigen::Vector3f> points;
  const DepthImage& depth = *scene.depth;
  const CameraIntrinsics& k = scene.intrinsics;
  // Only the pixels of the sphere's image.
  int u_min = 0, u_max = depth.width - 1, v_min = 0, v_max = depth.height - 1;
  if (centre_camera.z() > radius_m) {
    const float near_z = centre_camera.z() - radius_m;
    const float reach_u = k.fx_px * radius_m / near_z, reach_v = k.fy_px * radius_m / near_z;
    const Eigen::Vector2f c = k.Project(centre_camera);
    u_min = std::max(u_min, static_cast<int>(c.x() - reach_u));
    u_max = std::min(u_max, static_cast<int>(c.x() + reach_u) + 1);
    v_min = std::max(v_min, static_cast<int>(c.y() - reach_v));
    v_max = std::min(v_max, static_cast<int>(c.y() + reach_v) + 1);
  }
  const float radius_sq = radius_m * radius_m;
  for (int v = v_min; v <= v_max; ++v) {
    for (int u = u_min; u <= u_max; ++u) {
      const std::uint16_t raw = depth.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width) +
                                             static_cast<std::size_t>(u)];
      if (raw == 0) continue;
      const Eigen::Vector3f q = k.Unproject(static_cast<float>(u), static_cast<float>(v), static_cast<float>(raw) * scene.depth_unit_m);
      if ((q - centre_camera).squaredNorm() <= radius_sq) points.push_back(q);
    }
  }
  return points;
}

// One linearisation with nearest-neighbour pairs (camera-facing template points only).
Normals6 LineariseNearest(const IcpTemplate& model, const KdTree& measured, const Pose& camera_T_model,
                          const IcpParams& params) {
  Normals6 out;
  const Eigen::Matrix3f rotation = camera_T_model.linear();
  const Eigen::Vector3f translation = camera_T_model.translation();
  const std::size_t n = model.subset != nullptr ? model.subset->size() : model.points_model->size();
  const float max_sq = params.nearest_max_distance_m * params.nearest_max_distance_m;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = model.subset != nullptr ? (*model.subset)[j] : j;
    const Eigen::Vector3f p = rotation * (*model.points_model)[i] + translation;
    const Eigen::Vector3f normal = rotation * (*model.normals_model)[i];
    if (p.z() <= 0.0F || -normal.dot(p) < params.min_normal_dot * p.norm()) continue;
    ++out.n_candidates;
    const std::vector<Neighbor> nearest = measured.Nearest(p, 1);
    if (nearest.empty() || nearest.front().distance_sq_m2 > max_sq) continue;
    out.Add(p, normal, measured.points()[nearest.front().index], params.huber_m);
  }
  return out;
}

// The Gauss-Newton step of `normals` (a twist in the camera frame), damped a little so that
// an unobservable direction (rotation about a symmetry axis) does not drift; nullopt when it
// is not finite. Along a nearly unobservable turn the damped solve can still turn by more
// than 100 degrees in one step: the turn about the object's centre (centre_camera) is then
// cut to max_step_rotation_rad, and the centre still moves as the step moves it. (Scaling
// the whole twist instead stalled the translation whenever the turn was large, and a twist
// turns about the camera's origin: a large one is a screw that carries the object away.)
std::optional<Vector6f> Step(const Normals6& normals, const IcpParams& params, const Eigen::Vector3f& centre_camera) {
  Eigen::Matrix<double, 6, 6> h = normals.h;
  h.diagonal().array() += 1e-6 * h.trace() / 6.0;
  Eigen::Matrix<double, 6, 1> delta = -h.ldlt().solve(normals.g);
  if (!delta.allFinite()) return std::nullopt;
  const double rotation_rad = delta.tail<3>().norm();
  if (rotation_rad > params.max_step_rotation_rad) {
    // p -> p + w x p + t moves the centre c by t + w x c; keep that, with w shortened.
    const Eigen::Vector3d c = centre_camera.cast<double>();
    const Eigen::Vector3d centre_step = delta.head<3>() + delta.tail<3>().cross(c);
    delta.tail<3>() *= params.max_step_rotation_rad / rotation_rad;
    delta.head<3>() = centre_step - delta.tail<3>().cross(c);
  }
  return delta.cast<float>();
}

// `normals` with the prior's term added: the centre c moves by t + w × c under the twist
// (t, w), so its Jacobian is [I, −[c]×].
Normals6 WithPrior(Normals6 normals, const std::optional<IcpCentrePrior>& prior, const Eigen::Vector3f& centre_model,
                   const Eigen::Vector3f& centre_camera) {
  if (!prior || !(prior->weight > 0.0F)) return normals;
  Eigen::Matrix<double, 3, 6> jacobian;
  jacobian.leftCols<3>().setIdentity();
  jacobian.rightCols<3>() = -Hat(centre_camera).cast<double>();
  const Eigen::Vector3d residual = (centre_camera - prior->camera_T_model * centre_model).cast<double>();
  const double weight = prior->weight;
  normals.h.noalias() += weight * jacobian.transpose() * jacobian;
  normals.g.noalias() += weight * jacobian.transpose() * residual;
  return normals;
}

// The result's statistics from one linearisation.
void SetStatistics(const Normals6& normals, IcpResult& result) {
  result.n_candidates = normals.n_candidates;
  result.n_correspondences = normals.n_pairs;
  result.n_occluded = normals.n_occluded;
  result.n_inliers = normals.n_inliers;
  result.hessian = normals.h.cast<float>();
  result.rms_residual_m = normals.n_pairs > 0 ? static_cast<float>(std::sqrt(normals.sum_sq / normals.n_pairs)) : 0.0F;
}

}  // namespace

IcpResult RunIcp(const IcpTemplate& model, const IcpScene& scene, const Pose& camera_T_model_initial,
                 const IcpParams& params, const std::optional<IcpCentrePrior>& prior) {
  if (model.points_model == nullptr || model.normals_model == nullptr ||
      model.points_model->size() != model.normals_model->size()) {
    throw Error("ICP: the template needs points and as many normals");
  }
  if (scene.depth == nullptr || scene.depth->width != scene.intrinsics.width_px ||
      scene.depth->height != scene.intrinsics.height_px) {
    throw Error("ICP: the scene needs a depth image of the intrinsics' size");
  }
  if (model.subset != nullptr) {
    for (const std::uint32_t i : *model.subset) {
      if (i >= model.points_model->size()) {
        throw Error("ICP: template subset index " + std::to_string(i) + " is beyond its " +
                    std::to_string(model.points_model->size()) + " points");
      }
    }
  }
  IcpResult result;
  result.camera_T_model = camera_T_model_initial;
  Eigen::Vector3f centre_model = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& p : *model.points_model) centre_model += p;
  centre_model /= static_cast<float>(std::max<std::size_t>(1, model.points_model->size()));
  if (params.nearest_iterations > 0) {
    // The template's bounding sphere at the current pose bounds where its pairs can be.
    float radius_m = 0.0F;
    for (const Eigen::Vector3f& p : *model.points_model) radius_m = std::max(radius_m, (p - centre_model).norm());
    const KdTree measured(MeasuredPointsNear(scene, result.camera_T_model * centre_model,
                                             radius_m + params.nearest_max_distance_m));
    for (int iteration = 0; iteration < params.nearest_iterations && measured.size() > 0; ++iteration) {
      const Normals6 normals = LineariseNearest(model, measured, result.camera_T_model, params);
      if (normals.n_pairs < params.min_correspondences) break;
      const Eigen::Vector3f centre_camera = result.camera_T_model * centre_model;
      const std::optional<Vector6f> delta = Step(WithPrior(normals, prior, centre_model, centre_camera), params, centre_camera);
      if (!delta) break;
      result.camera_T_model = ExpSE3(*delta) * result.camera_T_model;
      if (delta->head<3>().norm() < params.stop_translation_m && delta->tail<3>().norm() < params.stop_rotation_rad) break;
    }
  }
  for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
    const Normals6 normals = Linearise(model, scene, result.camera_T_model, params);
    result.n_iterations = iteration + 1;
    SetStatistics(normals, result);
    if (normals.n_pairs < params.min_correspondences) {
      result.converged = false;
      return result;
    }
    const Eigen::Vector3f centre_camera = result.camera_T_model * centre_model;
    const std::optional<Vector6f> delta = Step(WithPrior(normals, prior, centre_model, centre_camera), params, centre_camera);
    if (!delta) return result;
    result.camera_T_model = ExpSE3(*delta) * result.camera_T_model;
    if (delta->head<3>().norm() < params.stop_translation_m && delta->tail<3>().norm() < params.stop_rotation_rad) {
      result.converged = true;
      // The statistics describe the final pose: one more linearisation is cheap.
      SetStatistics(Linearise(model, scene, result.camera_T_model, params), result);
      return result;
    }
  }
  return result;
}

}  // namespace touchtrack
