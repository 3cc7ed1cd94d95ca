// The online recogniser; the steps are those of detector.h. Everything the search touches
// per hypothesis is flat: the depth image in metres, a per-pixel class (none, ground,
// candidate), the model's per-view point lists. Buffers live in the Detector and are reused
// from frame to frame.
#include "touchtrack/detect/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "detect/pair_feature.h"
#include "touchtrack/core/error.h"
#include "touchtrack/core/number_text.h"
#include "touchtrack/scene/kd_tree.h"
#include "touchtrack/scene/unproject.h"
#include "touchtrack/scene/voxel_grid.h"

namespace touchtrack {

using detect_detail::PairFeature;
using detect_detail::PairFrame;
using detect_detail::PairQuantiser;
using detect_detail::SplitMix64;

namespace {

constexpr float kDegToRad = std::numbers::pi_v<float> / 180.0F;
constexpr std::uint8_t kNoPixel = 0;
constexpr std::uint8_t kGroundPixel = 1;
constexpr std::uint8_t kCandidatePixel = 2;
constexpr std::uint32_t kMaxIcpPoints = 600;  // model points per ICP iteration (an even subset of the view's)

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point from, Clock::time_point to) { return std::chrono::duration<double>(to - from).count(); }

// Counts of one verification.
struct Evaluation {
  float visible = 0.0F;         // model points facing the camera, weighted by incidence
  float support_weight = 0.0F;  // of them confirmed, weighted also by the depth and normal fit
  float penalty_weight = 0.0F;  // of them contradicted (free space, interpenetration)
  int n_visible = 0;            // the same as plain counts
  int n_support = 0;
  int n_penalty = 0;
  int n_probes = 0;             // silhouette probes
  int n_probe_violations = 0;   // of them on a surface continuing the object
  float score = -1.0F;
  [[nodiscard]] float contour() const {
    return n_probes > 0 ? static_cast<float>(n_probe_violations) / static_cast<float>(n_probes) : 0.0F;
  }
  [[nodiscard]] float support() const { return visible > 0.0F ? support_weight / visible : 0.0F; }
  [[nodiscard]] float penalty() const { return visible > 0.0F ? penalty_weight / visible : 0.0F; }
};

struct Candidate {
  Pose pose = Pose::Identity();
  Evaluation evaluation;
  std::uint64_t order = 0;                 // discovery order: ties go to the earlier
  std::vector<std::int32_t> support_pixels;  // sorted
};

// Shared share of two sorted pixel lists, relative to the smaller.
float Overlap(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
  if (a.empty() || b.empty()) return 0.0F;
  std::size_t i = 0;
  std::size_t j = 0;
  std::size_t shared = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++shared;
      ++i;
      ++j;
    }
  }
  return static_cast<float>(shared) / static_cast<float>(std::min(a.size(), b.size()));
}

// Parameters that are each in range but contradict one another, and an unprepared model,
// are errors (never silently rewritten).
void CheckParams(const PreparedModel& model, const DetectParams& p) {
  const auto fail = [](const std::string& what) { throw Error("detect: " + what); };
  if (model.points_model.empty() || model.n_views() == 0 || model.bucket_start.empty()) {
    fail("the model is not prepared; expected a model from Prepare or LoadPreparedModel");
  }
  if (!(p.min_depth_m < p.max_depth_m)) {
    fail("min_depth_m " + NumberText(p.min_depth_m) + " is not below max_depth_m " + NumberText(p.max_depth_m));
  }
  if (p.min_iterations > p.max_iterations) {
    fail("min_iterations " + std::to_string(p.min_iterations) + " exceeds max_iterations " +
         std::to_string(p.max_iterations));
  }
  if (!(p.normal_full_angle_deg < p.max_normal_angle_deg)) {
    fail("normal_full_angle_deg " + std::to_string(p.normal_full_angle_deg) + " is not below max_normal_angle_deg " +
         std::to_string(p.max_normal_angle_deg));
  }
  if (!(p.full_weight_incidence_deg < p.zero_weight_incidence_deg)) {
    fail("full_weight_incidence_deg " + std::to_string(p.full_weight_incidence_deg) +
         " is not below zero_weight_incidence_deg " + std::to_string(p.zero_weight_incidence_deg));
  }
}

}  // namespace

struct Detector::Impl {
  const PreparedModel* model;
  DetectParams params;
  PairQuantiser quantiser;
  float min_normal_cosine = 0.0F;   // cos(max_normal_angle_deg)
  float full_normal_cosine = 1.0F;  // cos(normal_full_angle_deg)
  float full_weight_cosine = 1.0F;  // cos(full_weight_incidence_deg)
  float zero_weight_cosine = 0.0F;  // cos(zero_weight_incidence_deg)
  float min_visible_points = 0.0F;  // min_visible_share × the median view's verification points
  Eigen::Matrix3f principal_axes_model = Eigen::Matrix3f::Identity();  // columns, of the dense samples

  // Per frame.
  CameraIntrinsics intrinsics;
  UnprojectResult unprojected;
  std::vector<float> z_image;               // metres of the nearest point per pixel, 0 = none
  std::vector<std::uint8_t> pixel_class;    // kNoPixel, kGroundPixel, kCandidatePixel
  std::vector<std::int32_t> touched_pixels; // pixels set this frame (to clear them cheaply)
  Eigen::Vector3f up_camera = Eigen::Vector3f(0.0F, -1.0F, 0.0F);  // the ground's normal, else the camera's up
  std::optional<DetectPrior> prior;         // the expected orientation, when searching near a last pose
  std::vector<std::uint8_t> is_candidate;   // per cloud point
  VoxelGrid voxel_grid;
  std::vector<std::uint32_t> cell_representatives;
  std::vector<Eigen::Vector3f> cell_points;
  std::vector<std::int32_t> cell_pixels;
  mutable std::vector<Eigen::Vector3f> pixel_normals;      // PixelNormal's cache
  mutable std::vector<std::uint8_t> pixel_normal_state;    // 0 not yet computed, 1 good, 2 unusable
  std::vector<Neighbor> shell;
  const KdTree* cell_tree = nullptr;            // the cells' neighbour index, during Run
  std::vector<std::uint32_t> matches;            // indices into model->pairs
  std::vector<Candidate> candidates;
  std::vector<std::int32_t> scratch_pixels;

  Impl(const PreparedModel& m, const DetectParams& p) : model(&m), params(p) {
    CheckParams(m, p);
    // The typical view's visible weight: per view, its verification points weighted by
    // their incidence seen along the view direction; the median over the views.
    full_weight_cosine = std::cos(p.full_weight_incidence_deg * kDegToRad);
    zero_weight_cosine = std::cos(p.zero_weight_incidence_deg * kDegToRad);
    std::vector<float> counts;
    for (std::size_t v = 0; v < m.n_views(); ++v) {
      float sum = 0.0F;
      for (std::uint32_t k = m.verify_start[v]; k < m.verify_start[v + 1]; ++k) {
        const float facing = m.normals_model[m.verify_points[k]].dot(m.view_directions_model[v]);
        sum += std::clamp((facing - zero_weight_cosine) / (full_weight_cosine - zero_weight_cosine), 0.0F, 1.0F);
      }
      counts.push_back(sum);
    }
    std::nth_element(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(counts.size() / 2), counts.end());
    min_normal_cosine = std::cos(p.max_normal_angle_deg * kDegToRad);
    full_normal_cosine = std::cos(p.normal_full_angle_deg * kDegToRad);
    min_visible_points = counts.empty() ? 0.0F : p.min_visible_share * counts[counts.size() / 2];
    // Principal axes of the surface: a near-symmetric object (a mug whose handle is small)
    // is matched well at a wrong turn about one of them.
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3f& q : m.points_model) {
      const Eigen::Vector3d d = (q - m.center_model).cast<double>();
      covariance.noalias() += d * d.transpose();
    }
    principal_axes_model = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors().cast<float>();
    quantiser.min_width_m = m.pair_width_m - m.pair_tolerance_m;
    quantiser.width_range_m = 2.0F * m.pair_tolerance_m;
    quantiser.n_distance_bins = m.params.n_distance_bins;
    quantiser.n_angle_bins = m.n_angle_bins;
    quantiser.angle_step_rad = m.params.angle_step_deg * kDegToRad;
  }

  // Variance of a measured depth about the true surface (the sensor's noise and
  // quantisation, σ = noise_sigma_m + noise_sigma_quad_per_m × z²) plus the pose's.
  [[nodiscard]] float NoiseSigmaSq(float z_m, float pose_sigma_sq) const {
    const float sigma = params.noise_sigma_m + params.noise_sigma_quad_per_m * z_m * z_m;
    return sigma * sigma + pose_sigma_sq;
  }

  [[nodiscard]] float Tolerance(float z_m) const {
    return params.depth_tolerance_m + params.depth_tolerance_quad_per_m * z_m * z_m;
  }

  // ---- Scene ---------------------------------------------------------------------------

  void PrepareImage(const CameraIntrinsics& k) {
    if (const auto problem = k.Problem()) throw Error("detect: intrinsics: " + *problem);
    const std::size_t n_pixels = static_cast<std::size_t>(k.width_px) * static_cast<std::size_t>(k.height_px);
    if (z_image.size() != n_pixels) {
      z_image.assign(n_pixels, 0.0F);
      pixel_class.assign(n_pixels, kNoPixel);
      pixel_normals.assign(n_pixels, Eigen::Vector3f::Zero());
      pixel_normal_state.assign(n_pixels, 0);
      touched_pixels.clear();
    }
    for (std::int32_t pixel : touched_pixels) {
      z_image[static_cast<std::size_t>(pixel)] = 0.0F;
      pixel_class[static_cast<std::size_t>(pixel)] = kNoPixel;
      pixel_normal_state[static_cast<std::size_t>(pixel)] = 0;
    }
    touched_pixels.clear();
    intrinsics = k;
  }

  // The pixel of a point: its pixel_index, or its projection; -1 outside the image.
  [[nodiscard]] std::int32_t PixelOf(const PointCloud& cloud, std::size_t i) const {
    if (cloud.HasPixelIndex()) {
      const std::int32_t pixel = cloud.pixel_index[i];
      return pixel >= 0 && static_cast<std::size_t>(pixel) < z_image.size() ? pixel : -1;
    }
    const Eigen::Vector3f& p = cloud.points[i];
    if (!(p.z() > 0.0F)) return -1;
    const Eigen::Vector2f uv = intrinsics.Project(p);
    const int x = static_cast<int>(std::floor(uv.x() + 0.5F));
    const int y = static_cast<int>(std::floor(uv.y() + 0.5F));
    if (!intrinsics.Contains(x, y)) return -1;
    return y * intrinsics.width_px + x;
  }

  [[nodiscard]] Eigen::Vector3f PointAt(std::int32_t pixel) const {
    const int x = pixel % intrinsics.width_px;
    const int y = pixel / intrinsics.width_px;
    return intrinsics.Unproject(static_cast<float>(x), static_cast<float>(y), z_image[static_cast<std::size_t>(pixel)]);
  }

  // PCA normal of the candidate pixels around `pixel` within the normal radius (grown with
  // depth), oriented towards the camera; cached per pixel for the frame. False where the
  // neighbourhood is no surface patch (an edge, a corner, a thin rod) or too sparse.
  bool PixelNormal(std::int32_t pixel, Eigen::Vector3f& normal) const {
    const auto index = static_cast<std::size_t>(pixel);
    if (pixel_normal_state[index] == 1) {
      normal = pixel_normals[index];
      return true;
    }
    if (pixel_normal_state[index] == 2) return false;
    pixel_normal_state[index] = 2;
    const Eigen::Vector3f centre = PointAt(pixel);
    const float radius = std::max(params.normal_radius_m, params.normal_radius_per_m * centre.z());
    const int r_px = std::max(1, static_cast<int>(std::ceil(radius * intrinsics.fx_px / centre.z())));
    const int step = std::max(1, r_px / 4);
    const int cx = pixel % intrinsics.width_px;
    const int cy = pixel / intrinsics.width_px;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    Eigen::Matrix3f sum_outer = Eigen::Matrix3f::Zero();
    int n = 0;
    for (int y = std::max(0, cy - r_px); y <= std::min(intrinsics.height_px - 1, cy + r_px); y += step) {
      for (int x = std::max(0, cx - r_px); x <= std::min(intrinsics.width_px - 1, cx + r_px); x += step) {
        const std::int32_t q_pixel = y * intrinsics.width_px + x;
        if (pixel_class[static_cast<std::size_t>(q_pixel)] != kCandidatePixel) continue;
        const Eigen::Vector3f d = PointAt(q_pixel) - centre;
        if (d.squaredNorm() > radius * radius) continue;
        sum += d;
        sum_outer.noalias() += d * d.transpose();
        ++n;
      }
    }
    if (n < 6) return false;
    const Eigen::Vector3f mean = sum / static_cast<float>(n);
    const Eigen::Matrix3f covariance = sum_outer / static_cast<float>(n) - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> solver;
    solver.computeDirect(covariance);
    const Eigen::Vector3f eigenvalues = solver.eigenvalues();
    const float total = eigenvalues.sum();
    if (!(total > 0.0F) || eigenvalues[0] > 0.1F * total || eigenvalues[1] < 0.05F * total) return false;
    normal = solver.eigenvectors().col(0).normalized();
    if (!normal.allFinite()) return false;
    if (normal.dot(centre) > 0.0F) normal = -normal;  // towards the camera
    pixel_normals[index] = normal;
    pixel_normal_state[index] = 1;
    return true;
  }

  bool CellNormal(std::size_t c, Eigen::Vector3f& normal) const { return PixelNormal(cell_pixels[c], normal); }

  // ---- Verification --------------------------------------------------------------------

  // How well the scene's normal at the pixel agrees with the model's there: 1 up to
  // normal_full_angle_deg, fading to 0 at max_normal_angle_deg (a curved model laid over a
  // flat face agrees in depth only); unknown_normal_weight where the scene has no reliable
  // normal.
  float NormalWeight(int pixel, const Eigen::Vector3f& n_camera) const {
    Eigen::Vector3f n_scene;
    if (!PixelNormal(pixel, n_scene)) return params.unknown_normal_weight;
    const float cosine = n_scene.dot(n_camera);
    return std::clamp((cosine - min_normal_cosine) / (full_normal_cosine - min_normal_cosine), 0.0F, 1.0F);
  }

  // The model's normal at dense point i at the scale the scene's PCA uses at depth z.
  [[nodiscard]] const Eigen::Vector3f& SmoothNormal(std::uint32_t i, float z_m) const {
    const float radius = std::max(params.normal_radius_m, params.normal_radius_per_m * z_m);
    const float ratio = radius / model->params.smooth_normal_radius_m;
    const int level = std::clamp(static_cast<int>(std::lround(std::log(std::max(ratio, 1e-6F)) / std::log(1.3F))), 0,
                                 model->params.n_smooth_levels - 1);
    return model->smooth_normals[static_cast<std::size_t>(level) * model->points_model.size() + i];
  }

  [[nodiscard]] std::size_t ViewOf(const Pose& camera_T_model) const {
    const Eigen::Vector3f camera_model = -(camera_T_model.linear().transpose() * camera_T_model.translation());
    return model->NearestView(camera_model - model->center_model);
  }

  // Verification of the model points `indices` (n of them). Each point counts with the
  // weight of its incidence (grazing points are where the sensor is least reliable: edge
  // bleeding, lateral noise, dropout). The shares are of at least min_denominator.
  Evaluation Evaluate(const Pose& camera_T_model, const std::uint32_t* indices, std::size_t n, float slack_m,
                      float min_denominator, std::vector<std::int32_t>* support_pixels, bool use_normals = true) const {
    Evaluation e;
    const float pose_sigma = std::max(params.pose_sigma_m, 0.5F * slack_m);
    const float pose_sigma_sq = pose_sigma * pose_sigma;
    float occluded = 0.0F;
    float excluded = 0.0F;  // ground band and self-occlusion: neither here nor there
    const Eigen::Matrix3f rotation = camera_T_model.linear();
    const Eigen::Vector3f translation = camera_T_model.translation();
    const float fx = intrinsics.fx_px;
    const float fy = intrinsics.fy_px;
    const float cx = intrinsics.cx_px + 0.5F;  // + 0.5 so that a floor rounds
    const float cy = intrinsics.cy_px + 0.5F;
    const int width = intrinsics.width_px;
    const int height = intrinsics.height_px;
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3f p = rotation * model->points_model[indices[k]] + translation;
      const Eigen::Vector3f n_camera = rotation * model->normals_model[indices[k]];
      const float distance = p.norm();
      const float facing = -n_camera.dot(p) / distance;  // cos of the incidence angle
      const float weight = std::clamp((facing - zero_weight_cosine) / (full_weight_cosine - zero_weight_cosine), 0.0F, 1.0F);
      if (weight <= 0.0F) continue;  // edge-on or facing away at this pose
      // Points the camera cannot see (behind it, outside the image) confirm nothing but
      // count: a hypothesis mostly outside the image is not a good one.
      e.visible += weight;
      ++e.n_visible;
      if (!(p.z() > 0.05F)) continue;
      const float inverse_z = 1.0F / p.z();
      const float u = fx * p.x() * inverse_z + cx;
      const float v = fy * p.y() * inverse_z + cy;
      if (!(u >= 0.0F && v >= 0.0F && u < static_cast<float>(width) && v < static_cast<float>(height))) continue;
      const int pixel = static_cast<int>(v) * width + static_cast<int>(u);
      const float z_measured = z_image[static_cast<std::size_t>(pixel)];
      if (z_measured == 0.0F) continue;  // no measurement: neither confirms nor contradicts
      const float tolerance = Tolerance(p.z()) + slack_m;
      const float behind = z_measured - p.z();
      if (std::abs(behind) <= tolerance) {
        // Support, weighted by how closely depth and normal agree (a soft count: a shape
        // that merely stays within the tolerances, like a cylinder over a box's corner,
        // earns much less than one that fits). The ground is neutral.
        if (pixel_class[static_cast<std::size_t>(pixel)] != kCandidatePixel) {
          excluded += weight;  // on the ground plane's band: cannot tell
          --e.n_visible;
          continue;
        }
        // The depth fit is the Gaussian likelihood ratio of the residual under the sensor's
        // noise (and the pose's uncertainty): a fit that is only within the tolerance (a
        // cylinder over a box's corner) earns much less than one within the noise.
        const float sigma_sq = NoiseSigmaSq(p.z(), pose_sigma_sq);
        const float depth_fit = std::exp(-0.5F * behind * behind / sigma_sq);
        // Compared at the scene's PCA scale, both oriented towards the camera (PCA normals
        // have no sign: the one of a rim thinner than the radius may point either way).
        Eigen::Vector3f n_smooth = rotation * SmoothNormal(indices[k], p.z());
        if (n_smooth.dot(p) > 0.0F) n_smooth = -n_smooth;
        const float nwt = use_normals ? NormalWeight(pixel, n_smooth) : 1.0F;
        const float fit = depth_fit * nwt;
        if (fit <= 0.0F) continue;
        e.support_weight += weight * fit;
        ++e.n_support;
        if (support_pixels != nullptr) support_pixels->push_back(pixel);
      } else if (behind > params.free_space_factor * tolerance) {
        e.penalty_weight += weight;  // the camera saw through where the model would be
        ++e.n_penalty;
      } else if (behind < -tolerance) {
        // Something in front of the model point: the model's own surface (the view's
        // visibility is approximate; the point is not visible after all), an occluder, or,
        // inside the model's box far from its surface, something occupying the model's
        // space: solids do not interpenetrate (a box where the mug's opening would be, the
        // table cutting through a sunken hypothesis).
        const Eigen::Vector3f q_camera = p * (z_measured * inverse_z);  // on the same ray
        const Eigen::Vector3f q_model = rotation.transpose() * (q_camera - translation);
        const float surface_distance = model->SurfaceDistanceM(q_model);
        if (surface_distance <= tolerance) {
          excluded += weight;
          --e.n_visible;
        } else if (std::isfinite(surface_distance)) {
          e.penalty_weight += weight;
          ++e.n_penalty;
        } else if (-behind >= params.occluder_min_gap_m) {
          occluded += weight;  // hidden by something well in front: left out (up to a share)
        }  // else a surface just in front, enveloping the model: unexplained, not excused
      }
    }
    // A view that shows little of the model (a mug's flat bottom) is weak evidence: the
    // shares are of at least min_visible_share of the model's typical visible points. Of
    // that, occluded points are left out, at most max_occluded_share (a hypothesis cannot
    // hide wholly behind something).
    e.visible = std::max(e.visible, min_denominator) - excluded;
    e.visible -= std::min(occluded, params.max_occluded_share * e.visible);
    e.score = e.visible > 0.0F ? e.support() - params.penalty_weight * e.penalty() : -1.0F;
    return e;
  }

  // The silhouette test: a probe just outside the model's outline violates when the scene
  // there is an object surface at about the outline's depth (neither background behind
  // it nor an occluder well in front): the model would be part of a larger surface.
  void AddContour(const Pose& camera_T_model, std::size_t view, float slack_m, Evaluation& e) const {
    const float fx = intrinsics.fx_px;
    const float fy = intrinsics.fy_px;
    const float cx = intrinsics.cx_px + 0.5F;
    const float cy = intrinsics.cy_px + 0.5F;
    for (std::uint32_t k = model->contour_start[view]; k < model->contour_start[view + 1]; ++k) {
      const Eigen::Vector3f p = camera_T_model * model->contour_points[k];
      ++e.n_probes;
      if (!(p.z() > 0.05F)) continue;
      const float u = fx * p.x() / p.z() + cx;
      const float v = fy * p.y() / p.z() + cy;
      if (!(u >= 0.0F && v >= 0.0F && u < static_cast<float>(intrinsics.width_px) &&
            v < static_cast<float>(intrinsics.height_px))) {
        continue;
      }
      const auto pixel = static_cast<std::size_t>(static_cast<int>(v) * intrinsics.width_px + static_cast<int>(u));
      const float z_measured = z_image[pixel];
      if (z_measured == 0.0F || pixel_class[pixel] != kCandidatePixel) continue;
      const float tolerance = Tolerance(p.z()) + slack_m;
      if (z_measured <= p.z() + tolerance && z_measured >= p.z() - model->radius_m) ++e.n_probe_violations;
    }
    e.score -= params.contour_weight * e.contour();
  }

  // Full verification on the visible verification subsample of the pose's view.
  Evaluation EvaluateFull(const Pose& camera_T_model, float slack_m, std::vector<std::int32_t>* support_pixels) const {
    const std::size_t view = ViewOf(camera_T_model);
    const std::uint32_t begin = model->verify_start[view];
    const std::uint32_t end = model->verify_start[view + 1];
    Evaluation e = Evaluate(camera_T_model, model->verify_points.data() + begin, end - begin, slack_m,
                            min_visible_points, support_pixels);
    AddContour(camera_T_model, view, slack_m, e);
    return e;
  }

  void Keep(const Pose& pose, const Evaluation& e, std::uint64_t order) {
    const auto max = static_cast<std::size_t>(params.max_candidates);
    std::size_t slot = candidates.size();
    if (candidates.size() >= max) {
      slot = 0;  // the worst (lowest score, latest on ties)
      for (std::size_t i = 1; i < candidates.size(); ++i) {
        const Candidate& c = candidates[i];
        const Candidate& w = candidates[slot];
        if (c.evaluation.score < w.evaluation.score || (c.evaluation.score == w.evaluation.score && c.order > w.order)) {
          slot = i;
        }
      }
      if (!(e.score > candidates[slot].evaluation.score)) return;
    } else {
      candidates.emplace_back();
    }
    Candidate& c = candidates[slot];
    c.pose = pose;
    c.evaluation = e;
    c.order = order;
    c.support_pixels = scratch_pixels;
    std::sort(c.support_pixels.begin(), c.support_pixels.end());
  }

  // ---- Polishing and ICP --------------------------------------------------------------

  // A few Gauss–Newton steps of point-to-plane alignment with projective association (the
  // measured point at each model point's pixel, KinectFusion-style): no neighbour search, so
  // cheap enough for raw hypotheses, which are a few millimetres and degrees off.
  Pose Polish(const Pose& start, const std::uint32_t* indices, std::size_t n, float max_distance_m) const {
    Pose pose = start;
    const float fx = intrinsics.fx_px;
    const float fy = intrinsics.fy_px;
    const float cx = intrinsics.cx_px + 0.5F;
    const float cy = intrinsics.cy_px + 0.5F;
    for (int iteration = 0; iteration < params.polish_iterations; ++iteration) {
      Eigen::Matrix<float, 6, 6> hessian = Eigen::Matrix<float, 6, 6>::Zero();
      Eigen::Matrix<float, 6, 1> gradient = Eigen::Matrix<float, 6, 1>::Zero();
      int n_used = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Vector3f p = pose * model->points_model[indices[k]];
        if (!(p.z() > 0.05F)) continue;
        const float u = fx * p.x() / p.z() + cx;
        const float v = fy * p.y() / p.z() + cy;
        if (!(u >= 0.0F && v >= 0.0F && u < static_cast<float>(intrinsics.width_px) &&
              v < static_cast<float>(intrinsics.height_px))) {
          continue;
        }
        const auto pixel = static_cast<std::int32_t>(static_cast<int>(v) * intrinsics.width_px + static_cast<int>(u));
        if (pixel_class[static_cast<std::size_t>(pixel)] != kCandidatePixel) continue;
        const float z_measured = z_image[static_cast<std::size_t>(pixel)];
        if (std::abs(z_measured - p.z()) > max_distance_m) continue;
        const Eigen::Vector3f q = p * (z_measured / p.z());  // the measured point on the same ray
        const Eigen::Vector3f normal = pose.linear() * model->normals_model[indices[k]];
        const float residual = normal.dot(p - q);
        Eigen::Matrix<float, 6, 1> jacobian;
        jacobian.head<3>() = normal;
        jacobian.tail<3>() = q.cross(normal);
        hessian.noalias() += jacobian * jacobian.transpose();
        gradient.noalias() += jacobian * residual;
        ++n_used;
      }
      if (n_used < 12) break;
      hessian.diagonal().array() += 1e-7F * static_cast<float>(n_used);  // damping for flat-ish patches
      const Eigen::Matrix<float, 6, 1> step = -hessian.ldlt().solve(gradient);
      if (!step.allFinite() || step.tail<3>().norm() > 0.3F) break;
      pose = ExpSE3(step) * pose;
    }
    return pose;
  }

  // ---- ICP -------------------------------------------------------------------------------

  Pose Refine(const Pose& start, const PointCloud& cloud, DetectInstance& instance) const {
    Pose pose = start;
    const int n_iterations = params.icp_iterations;
    if (n_iterations <= 0) return pose;
    // The candidate points near the hypothesis.
    const Eigen::Vector3f centre = pose * model->center_model;
    const float reach = model->radius_m + params.icp_start_distance_m;
    std::vector<Eigen::Vector3f> crop;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (is_candidate[i] != 0 && (cloud.points[i] - centre).squaredNorm() <= reach * reach) crop.push_back(cloud.points[i]);
    }
    constexpr std::size_t kMaxCrop = 8000;
    if (crop.size() > kMaxCrop) {
      std::vector<Eigen::Vector3f> thinned;
      thinned.reserve(kMaxCrop);
      for (std::size_t i = 0; i < kMaxCrop; ++i) thinned.push_back(crop[i * crop.size() / kMaxCrop]);
      crop = std::move(thinned);
    }
    if (crop.size() < 10) return pose;
    const KdTree tree(std::move(crop));
    for (int iteration = 0; iteration < n_iterations; ++iteration) {
      const float t = n_iterations > 1 ? static_cast<float>(iteration) / static_cast<float>(n_iterations - 1) : 1.0F;
      const float max_distance = params.icp_start_distance_m + t * (params.icp_end_distance_m - params.icp_start_distance_m);
      const std::size_t view = ViewOf(pose);
      Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
      double sum_sq = 0.0;
      int n_inliers = 0;
      const std::uint32_t begin = model->view_start[view];
      const std::uint32_t count = model->view_start[view + 1] - begin;
      const std::uint32_t stride = std::max<std::uint32_t>(1, count / kMaxIcpPoints);
      for (std::uint32_t k = begin; k < begin + count; k += stride) {
        const std::uint32_t i = model->view_points[k];
        const Eigen::Vector3f p = pose * model->points_model[i];
        const Eigen::Vector3f n = pose.linear() * model->normals_model[i];
        const std::vector<Neighbor> nearest = tree.Nearest(p, 1);
        if (nearest.empty() || nearest.front().distance_sq_m2 > max_distance * max_distance) continue;
        const Eigen::Vector3f& q = tree.points()[nearest.front().index];
        const float residual = n.dot(p - q);
        Eigen::Matrix<double, 6, 1> jacobian;
        jacobian.head<3>() = n.cast<double>();
        jacobian.tail<3>() = q.cross(n).cast<double>();
        hessian.noalias() += jacobian * jacobian.transpose();
        gradient.noalias() += jacobian * static_cast<double>(residual);
        sum_sq += static_cast<double>(residual) * static_cast<double>(residual);
        ++n_inliers;
      }
      if (n_inliers < 12) break;
      hessian.diagonal().array() += 1e-6 * static_cast<double>(n_inliers);  // damping for flat-ish patches
      const Eigen::Matrix<double, 6, 1> step = -hessian.ldlt().solve(gradient);
      if (!step.allFinite()) break;
      pose = ExpSE3(step.cast<float>()) * pose;
      instance.icp_iterations = iteration + 1;
      instance.icp_rms_m = static_cast<float>(std::sqrt(sum_sq / n_inliers));
      if (step.head<3>().norm() < 1e-5 && step.tail<3>().norm() < 1e-5) break;
    }
    return pose;
  }

  // The other side of verification: of the scene's cells within the model's bounding box
  // at this pose (grown by unexplained_margin_ratio × diameter), the share the model does
  // not explain (farther from its surface than the depth tolerance): the real handle where
  // the hypothesis has none, the rest of a box a mug was laid into. The box, not the
  // bounding sphere: an elongated object's sphere holds its neighbours.
  [[nodiscard]] float Unexplained(const Pose& camera_T_model) const {
    if (cell_tree == nullptr) return 0.0F;
    const float margin_m = params.unexplained_margin_ratio * model->diameter_m;
    const std::vector<Neighbor> near =
        cell_tree->WithinRadius(camera_T_model * model->center_model, model->radius_m + margin_m);
    const Pose model_T_camera = camera_T_model.inverse();
    const Eigen::Vector3f box_min = model->box_min_model.array() - margin_m;
    const Eigen::Vector3f box_max = model->box_max_model.array() + margin_m;
    int n_near = 0;
    int n_unexplained = 0;
    for (const Neighbor& nb : near) {
      const Eigen::Vector3f& q = cell_points[nb.index];
      const Eigen::Vector3f q_model = model_T_camera * q;
      if ((q_model.array() < box_min.array()).any() || (q_model.array() > box_max.array()).any()) continue;
      ++n_near;
      float distance = model->SurfaceDistanceM(q_model);
      if (!std::isfinite(distance)) {  // outside the box: at least as far as the box
        distance = (q_model - q_model.cwiseMax(model->box_min_model).cwiseMin(model->box_max_model)).norm();
      }
      n_unexplained += static_cast<int>(distance > Tolerance(q.z()));
    }
    return n_near == 0 ? 0.0F : static_cast<float>(n_unexplained) / static_cast<float>(n_near);
  }

  // A candidate refined by ICP and verified without slack (the raw pose is kept when ICP
  // made it worse).
  struct Refined {
    DetectInstance instance;
    std::vector<std::int32_t> support_pixels;  // sorted
    std::uint64_t order = 0;                   // of the candidate it came from
  };

  Refined RefineCandidate(const Pose& raw_pose, float raw_score, std::uint64_t order, const PointCloud& cloud) const {
    Refined r;
    r.order = order;
    DetectInstance& instance = r.instance;
    instance.score_before_icp = raw_score;
    const Pose icp_pose = Refine(raw_pose, cloud, instance);
    std::vector<std::int32_t> pixels_icp;
    std::vector<std::int32_t> pixels_raw;
    const Evaluation after = EvaluateFull(icp_pose, 0.0F, &pixels_icp);
    const Evaluation before = EvaluateFull(raw_pose, 0.0F, &pixels_raw);
    const float unexplained_after = Unexplained(icp_pose);
    const float unexplained_before = Unexplained(raw_pose);
    const float score_after = after.score - params.unexplained_weight * unexplained_after;
    const float score_before = before.score - params.unexplained_weight * unexplained_before;
    const bool use_icp = score_after >= score_before;
    const Evaluation& e = use_icp ? after : before;
    instance.camera_T_model = use_icp ? icp_pose : raw_pose;
    instance.score = use_icp ? score_after : score_before;
    instance.unexplained = use_icp ? unexplained_after : unexplained_before;
    instance.support = e.support();
    instance.penalty = e.penalty();
    instance.n_visible = static_cast<std::size_t>(std::max(e.n_visible, 0));
    instance.n_support = static_cast<std::size_t>(e.n_support);
    instance.n_penalty = static_cast<std::size_t>(e.n_penalty);
    instance.contour_penalty = e.contour();
    r.support_pixels = use_icp ? std::move(pixels_icp) : std::move(pixels_raw);
    std::sort(r.support_pixels.begin(), r.support_pixels.end());
    return r;
  }

  // Centroid, in the camera frame, of the model points visible in this pose's view.
  [[nodiscard]] Eigen::Vector3f VisibleCentroid(const Pose& camera_T_model) const {
    const std::size_t view = ViewOf(camera_T_model);
    const std::uint32_t begin = model->verify_start[view];
    const std::uint32_t end = model->verify_start[view + 1];
    if (end == begin) return camera_T_model * model->center_model;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();
    for (std::uint32_t k = begin; k < end; ++k) sum += model->points_model[model->verify_points[k]];
    return camera_T_model * Eigen::Vector3f(sum / static_cast<float>(end - begin));
  }

  // The pose turned by angle_rad about an axis of the model through its centre.
  [[nodiscard]] Pose Turned(const Pose& camera_T_model, const Eigen::Vector3f& axis_model, float angle_rad) const {
    Pose turn = Pose::Identity();
    turn.linear() = Eigen::AngleAxisf(angle_rad, axis_model).toRotationMatrix();
    turn.translation() = model->center_model - turn.linear() * model->center_model;
    return camera_T_model * turn;
  }

  // How an instance ranks: its score, and upright_bonus × how far the model's z axis points
  // up (along the ground plane's normal, or the camera's up, -y, without one). Depth cannot
  // tell a mug's top from its bottom when seen from its side; the bonus decides for the
  // standing one.
  // With a prior, poses turned from it by more than its max_turn_rad rank below all others.
  [[nodiscard]] float Rank(const Pose& camera_T_model, float score) const {
    constexpr float kOutsidePrior = 4.0F;  // more than any two scores differ
    return score + params.upright_bonus * camera_T_model.linear().col(2).dot(up_camera) -
           (OutsidePrior(camera_T_model) ? kOutsidePrior : 0.0F);
  }
  [[nodiscard]] bool OutsidePrior(const Pose& camera_T_model) const {
    return prior && RotationAngleBetweenRad(camera_T_model, prior->camera_T_model) > prior->max_turn_rad;
  }
  [[nodiscard]] float Rank(const Refined& r) const { return Rank(r.instance.camera_T_model, r.instance.score); }

  // The refined pose turned about each principal axis of the model (through its centre) in
  // steps of turn_step_deg, each polished: where the model is nearly symmetric (a mug with
  // its handle in view), ICP keeps a wrong turn. And the pose turned over, half turns about
  // the model's x and y axes, each refined by ICP after its visible points are moved onto the
  // pose's: seen from its side, a mug's top fits the view of its bottom, and a polish does not
  // bring a half turn back where the model's centre is off its body's axis (the handle). With a
  // prior, also the prior's turn, placed so. The best ranked of them replaces the pose when it
  // ranks higher, and scores at least acceptance_score (or the pose's own score, if lower): a
  // turn must not trade an accepted instance for one that is not (outside a prior, any).
  // A replaced pose gets another round, up to kMaxRounds: in a low side view the search's
  // standing pose can be refined a few millimetres off, the mug turned over then fits better
  // (0.39 -> 0.64), and only that one's turn back finds the standing mug well (0.61).
  void TryTurns(Refined& r, const PointCloud& cloud) const {
    if (params.turn_step_deg >= 360.0F) return;
    constexpr int kMaxRounds = 4;  // each replacement ranks higher, so rounds end early
    for (int round = 0; round < kMaxRounds; ++round) {
      if (!TryTurnsOnce(r, cloud)) break;
    }
  }

  // One round of TryTurns; whether a tried pose replaced r.
  bool TryTurnsOnce(Refined& r, const PointCloud& cloud) const {
    const Pose pose = r.instance.camera_T_model;
    const float rank = Rank(r);
    const auto n_steps = static_cast<int>(std::floor(360.0F / params.turn_step_deg + 1e-3F));
    float best_rank = rank;
    Pose best_pose = pose;
    for (int axis = 0; axis < 3; ++axis) {
      for (int k = 1; k < n_steps; ++k) {
        Pose turned = Turned(pose, principal_axes_model.col(axis),
                             static_cast<float>(k) * params.turn_step_deg * kDegToRad);
        const std::size_t view = ViewOf(turned);
        const std::uint32_t begin = model->verify_start[view];
        const std::uint32_t count = model->verify_start[view + 1] - begin;
        turned = Polish(turned, model->verify_points.data() + begin,
                        std::min<std::size_t>(count, static_cast<std::size_t>(params.n_polish_points)),
                        params.polish_distance_m);
        const float score = EvaluateFull(turned, params.hypothesis_slack_m, nullptr).score -
                            params.unexplained_weight * Unexplained(turned);
        if (Rank(turned, score) > best_rank) {
          best_rank = Rank(turned, score);
          best_pose = turned;
        }
      }
    }
    // Each tried pose keeps the instance's raw score (score_before_icp) as its own.
    const float raw_score = r.instance.score_before_icp;
    std::vector<Refined> tried;
    if (!(best_pose.matrix() == pose.matrix())) tried.push_back(RefineCandidate(best_pose, raw_score, r.order, cloud));
    const Eigen::Vector3f visible_centroid = VisibleCentroid(pose);
    for (const Eigen::Vector3f& axis_model : {Eigen::Vector3f::UnitX().eval(), Eigen::Vector3f::UnitY().eval()}) {
      Pose turned_over = Turned(pose, axis_model, std::numbers::pi_v<float>);
      turned_over.translation() += visible_centroid - VisibleCentroid(turned_over);
      tried.push_back(RefineCandidate(turned_over, raw_score, r.order, cloud));
    }
    // With a prior, its own turn here too: the instance within it may be none of the above.
    const bool outside_prior = OutsidePrior(pose);
    if (outside_prior) {
      Pose as_prior = pose;
      as_prior.linear() = prior->camera_T_model.linear();
      as_prior.translation() += visible_centroid - VisibleCentroid(as_prior);
      tried.push_back(RefineCandidate(as_prior, raw_score, r.order, cloud));
    }
    const float min_score =
        outside_prior ? -std::numeric_limits<float>::infinity() : std::min(r.instance.score, params.acceptance_score);
    bool replaced = false;
    for (Refined& t : tried) {
      if (Rank(t) > Rank(r) && t.instance.score >= min_score) {
        r = std::move(t);
        replaced = true;
      }
    }
    return replaced;
  }

  // Two poses of the model so alike that refining both is wasted.
  [[nodiscard]] bool NearDuplicates(const Pose& a, const Pose& b) const {
    return (a * model->center_model - b * model->center_model).norm() < 0.1F * model->diameter_m &&
           RotationAngleBetweenRad(a, b) < 15.0F * kDegToRad;
  }

  // ---- The search ------------------------------------------------------------------------

  DetectResult Run(const PointCloud& cloud, const std::optional<Plane>& ground_camera, DetectResult result,
                   Clock::time_point start_time) {
    const DetectParams& p = params;
    cell_tree = nullptr;
    result.n_scene_points = cloud.size();
    // The depth image (nearest point per pixel) and the per-pixel class.
    is_candidate.assign(cloud.size(), 0);
    std::size_t n_in_range = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f& point = cloud.points[i];
      if (!point.allFinite() || !(point.z() >= p.min_depth_m) || !(point.z() <= p.max_depth_m)) continue;
      const std::int32_t pixel = PixelOf(cloud, i);
      if (pixel < 0) continue;
      float& z = z_image[static_cast<std::size_t>(pixel)];
      if (z == 0.0F) touched_pixels.push_back(pixel);
      if (z == 0.0F || point.z() < z) z = point.z();
      is_candidate[i] = 1;  // in range; the ground test follows
      ++n_in_range;
    }
    result.n_scene_points = n_in_range;
    if (n_in_range == 0) {
      result.reason = "no depth in range [" + NumberText(p.min_depth_m) + ", " + NumberText(p.max_depth_m) + "] m";
      return Finish(std::move(result), start_time);
    }

    // Ground plane.
    const auto ground_start = Clock::now();
    std::optional<Plane> ground = ground_camera;
    if (!ground && p.fit_ground_plane) {
      GroundPlaneParams ground_params;
      ground_params.seed = p.seed;
      const GroundPlaneResult fitted = FitGroundPlane(cloud, ground_params);
      if (fitted.valid) ground = fitted.plane;
    }
    result.has_ground_plane = ground.has_value();
    if (ground) result.ground_plane = *ground;
    up_camera = ground ? ground->n_camera : Eigen::Vector3f(0.0F, -1.0F, 0.0F);
    std::size_t n_candidates = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (is_candidate[i] == 0) continue;
      const Eigen::Vector3f& point = cloud.points[i];
      const bool above =
          !ground || ground->SignedDistanceM(point) > p.ground_tolerance_m + p.depth_tolerance_quad_per_m * point.z() * point.z();
      const std::int32_t pixel = PixelOf(cloud, i);
      // The class of a pixel is that of its nearest point.
      if (z_image[static_cast<std::size_t>(pixel)] == point.z()) {
        pixel_class[static_cast<std::size_t>(pixel)] = above ? kCandidatePixel : kGroundPixel;
      }
      is_candidate[i] = static_cast<std::uint8_t>(above);
      n_candidates += static_cast<std::size_t>(above);
    }
    result.n_candidate_points = n_candidates;
    result.timings.ground_plane_s = Seconds(ground_start, Clock::now());

    // Cells.
    const auto downsample_start = Clock::now();
    voxel_grid.Downsample(cloud.points, is_candidate, p.voxel_size_m, cell_representatives);
    const std::size_t n_cells = cell_representatives.size();
    result.n_cells = n_cells;
    if (n_cells < static_cast<std::size_t>(p.min_scene_cells)) {
      result.reason = std::to_string(n_cells) + " occupied cells above the ground plane; expected at least " +
                      std::to_string(p.min_scene_cells) + " (min_scene_cells)";
      result.timings.downsample_s = Seconds(downsample_start, Clock::now());
      return Finish(std::move(result), start_time);
    }
    cell_points.resize(n_cells);
    cell_pixels.resize(n_cells);
    for (std::size_t c = 0; c < n_cells; ++c) {
      cell_points[c] = cloud.points[cell_representatives[c]];
      cell_pixels[c] = PixelOf(cloud, cell_representatives[c]);
    }
    const KdTree cell_tree_local(cell_points);
    cell_tree = &cell_tree_local;
    result.timings.downsample_s = Seconds(downsample_start, Clock::now());

    // Iterations from the wanted success probability.
    const auto search_start = Clock::now();
    const double expected_cells = static_cast<double>(model->median_visible_area_m2) * (1.0 - p.max_occlusion) /
                                  (static_cast<double>(p.voxel_size_m) * static_cast<double>(p.voxel_size_m));
    const double p_on_object = std::min(1.0, expected_cells / static_cast<double>(n_cells));
    const double p_draw = std::clamp(p_on_object * static_cast<double>(p.pair_success_probability), 1e-12, 1.0 - 1e-12);
    const double wanted = std::log(1.0 - static_cast<double>(p.success_probability)) / std::log(1.0 - p_draw);
    const int n_planned = static_cast<int>(std::clamp(std::ceil(wanted), static_cast<double>(p.min_iterations),
                                                      static_cast<double>(p.max_iterations)));
    result.n_iterations_planned = n_planned;

    const float min_width = model->pair_width_m - model->pair_tolerance_m;
    const float max_width = model->pair_width_m + model->pair_tolerance_m;
    const float angle_tolerance = p.angle_tolerance_deg * kDegToRad;
    const auto angle_code_tolerance = static_cast<int>(std::ceil(p.angle_tolerance_deg / 180.0F * 255.0F));
    const auto width_code_tolerance = static_cast<int>(std::ceil(p.width_tolerance_m / quantiser.width_range_m * 255.0F));
    const auto n_quick = static_cast<std::size_t>(p.n_quick_points);
    SplitMix64 rng(p.seed);
    candidates.clear();
    std::uint64_t order = 0;
    float best_score = -std::numeric_limits<float>::infinity();
    int n_early_refines = 0;
    std::vector<Refined> refined;  // early refinements, then the rest

    for (int iteration = 0; iteration < n_planned; ++iteration) {
      result.n_iterations = iteration + 1;
      const std::size_t u = rng.Below(n_cells);
      Eigen::Vector3f n_u;
      if (!CellNormal(u, n_u)) continue;
      const Eigen::Vector3f& p_u = cell_points[u];
      shell.clear();
      for (const Neighbor& nb : cell_tree_local.WithinRadius(p_u, max_width)) {
        if (nb.distance_sq_m2 >= min_width * min_width) shell.push_back(nb);
      }
      if (shell.empty()) continue;
      const std::size_t v = shell[rng.Below(shell.size())].index;
      Eigen::Vector3f n_v;
      if (!CellNormal(v, n_v)) continue;
      const Eigen::Vector3f& p_v = cell_points[v];
      PairFeature feature;
      if (!detect_detail::ComputePairFeature(p_u, n_u, p_v, n_v, feature)) continue;
      const PairFrame scene_frame = detect_detail::MakePairFrame(p_u, n_u, p_v, n_v);
      if (!scene_frame.ok) continue;
      const std::uint32_t code = quantiser.Descriptor(feature);

      // Model pairs whose descriptor is within the tolerances: the bins the ranges touch,
      // then the 8-bit codes.
      matches.clear();
      const int d_lo = quantiser.DistanceBin(quantiser.WidthUnit(feature.width_m - p.width_tolerance_m));
      const int d_hi = quantiser.DistanceBin(quantiser.WidthUnit(feature.width_m + p.width_tolerance_m));
      const int a_lo = quantiser.AngleBin(feature.angle_normals_rad - angle_tolerance);
      const int a_hi = quantiser.AngleBin(feature.angle_normals_rad + angle_tolerance);
      const int b_lo = quantiser.AngleBin(feature.angle_u_rad - angle_tolerance);
      const int b_hi = quantiser.AngleBin(feature.angle_u_rad + angle_tolerance);
      const int c_lo = quantiser.AngleBin(feature.angle_v_rad - angle_tolerance);
      const int c_hi = quantiser.AngleBin(feature.angle_v_rad + angle_tolerance);
      const auto byte = [](std::uint32_t word, unsigned i) { return static_cast<int>((word >> (8U * i)) & 0xFFU); };
      for (int d = d_lo; d <= d_hi; ++d) {
        for (int a = a_lo; a <= a_hi; ++a) {
          for (int b = b_lo; b <= b_hi; ++b) {
            for (int c = c_lo; c <= c_hi; ++c) {
              const auto key = static_cast<std::size_t>(quantiser.Key(d, a, b, c));
              for (std::uint32_t k = model->bucket_start[key]; k < model->bucket_start[key + 1]; ++k) {
                const std::uint32_t stored = model->pairs[k].descriptor;
                if (std::abs(byte(stored, 0) - byte(code, 0)) > width_code_tolerance ||
                    std::abs(byte(stored, 1) - byte(code, 1)) > angle_code_tolerance ||
                    std::abs(byte(stored, 2) - byte(code, 2)) > angle_code_tolerance ||
                    std::abs(byte(stored, 3) - byte(code, 3)) > angle_code_tolerance) {
                  continue;
                }
                matches.push_back(k);
              }
            }
          }
        }
      }
      const std::size_t n_matches = matches.size();
      const std::size_t n_used = std::min(n_matches, static_cast<std::size_t>(p.max_hypotheses_per_draw));
      bool stop = false;
      for (std::size_t m = 0; m < n_used && !stop; ++m) {
        const ModelPair& pair = model->pairs[matches[m * n_matches / n_used]];
        const PairFrame model_frame =
            detect_detail::MakePairFrame(model->points_model[pair.u], model->normals_model[pair.u],
                                         model->points_model[pair.v], model->normals_model[pair.v]);
        if (!model_frame.ok) continue;
        Pose pose = detect_detail::PoseFromFrames(model_frame, scene_frame);
        ++result.n_hypotheses;
        std::size_t view = ViewOf(pose);
        std::uint32_t begin = model->verify_start[view];
        std::uint32_t count = model->verify_start[view + 1] - begin;
        std::size_t n_quick_used = std::min<std::size_t>(count, n_quick);
        const float quick_floor =
            count > 0 ? min_visible_points * static_cast<float>(n_quick_used) / static_cast<float>(count) : 0.0F;
        // Quick test: depth only (normals cost a PCA per new pixel); a promising
        // hypothesis is polished and tested again.
        const Evaluation rough = Evaluate(pose, model->verify_points.data() + begin, n_quick_used,
                                          p.hypothesis_slack_m, quick_floor, nullptr, false);
        if (rough.score < p.polish_min_score) continue;
        ++result.n_polished;
        pose = Polish(pose, model->verify_points.data() + begin, std::min<std::size_t>(count, p.n_polish_points),
                      p.polish_distance_m);
        view = ViewOf(pose);
        begin = model->verify_start[view];
        count = model->verify_start[view + 1] - begin;
        n_quick_used = std::min<std::size_t>(count, n_quick);
        const Evaluation quick = Evaluate(pose, model->verify_points.data() + begin, n_quick_used,
                                          p.hypothesis_slack_m, quick_floor, nullptr, false);
        if (quick.score < p.quick_min_score) continue;
        ++result.n_verified;
        scratch_pixels.clear();
        Evaluation full = Evaluate(pose, model->verify_points.data() + begin, count, p.hypothesis_slack_m,
                                   min_visible_points, &scratch_pixels);
        if (full.score < p.candidate_min_score) continue;
        AddContour(pose, view, p.hypothesis_slack_m, full);
        if (full.score < p.candidate_min_score) continue;
        Keep(pose, full, order++);
        best_score = std::max(best_score, full.score);
        // A clearly right hypothesis ends the search: refined, it scores early_stop_score.
        if (full.score >= p.refine_trigger_score && n_early_refines < p.max_early_refines) {
          ++n_early_refines;
          refined.push_back(RefineCandidate(pose, full.score, order - 1, cloud));
          if (refined.back().instance.score >= p.early_stop_score) stop = true;
        }
      }
      if (stop) {
        result.stopped_early = true;
        break;
      }
    }
    result.timings.search_s = Seconds(search_start, Clock::now());

    // Conflict resolution, ICP, final verification, ranking.
    const auto refine_start = Clock::now();
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return a.evaluation.score != b.evaluation.score ? a.evaluation.score > b.evaluation.score : a.order < b.order;
    });
    // The best distinct candidates are refined (those refined early already are).
    std::vector<const Candidate*> to_refine;
    for (const Candidate& c : candidates) {
      if (to_refine.size() >= static_cast<std::size_t>(p.max_refinements)) break;
      const bool duplicate = std::any_of(to_refine.begin(), to_refine.end(),
                                         [&](const Candidate* other) { return NearDuplicates(c.pose, other->pose); });
      if (!duplicate) to_refine.push_back(&c);
    }
    for (const Candidate* c : to_refine) {
      const bool done = std::any_of(refined.begin(), refined.end(), [&](const Refined& r) { return r.order == c->order; });
      if (!done) refined.push_back(RefineCandidate(c->pose, c->evaluation.score, c->order, cloud));
    }
    const auto by_rank = [&](const Refined& a, const Refined& b) {
      return Rank(a) != Rank(b) ? Rank(a) > Rank(b) : a.order < b.order;
    };
    std::sort(refined.begin(), refined.end(), by_rank);
    for (std::size_t i = 0; i < refined.size() && i < static_cast<std::size_t>(p.max_instances); ++i) {
      if (refined[i].instance.score >= p.candidate_min_score) TryTurns(refined[i], cloud);
    }
    std::sort(refined.begin(), refined.end(), by_rank);
    // Conflict resolution: instances explaining the same pixels, or too close to be two
    // objects, are one; the best ranked stays.
    std::vector<std::size_t> accepted;
    for (std::size_t i = 0; i < refined.size(); ++i) {
      if (refined[i].instance.score < p.acceptance_score) continue;
      if (accepted.size() >= static_cast<std::size_t>(p.max_instances)) break;
      const Eigen::Vector3f centre = refined[i].instance.camera_T_model * model->center_model;
      const bool conflict = std::any_of(accepted.begin(), accepted.end(), [&](std::size_t j) {
        return (centre - refined[j].instance.camera_T_model * model->center_model).norm() < 0.3F * model->diameter_m ||
               Overlap(refined[i].support_pixels, refined[j].support_pixels) >= p.conflict_overlap;
      });
      if (conflict) continue;
      accepted.push_back(i);
      result.instances.push_back(refined[i].instance);
    }
    result.timings.refine_s = Seconds(refine_start, Clock::now());
    result.valid = !result.instances.empty();
    if (!result.valid) {
      result.reason = candidates.empty()
                          ? "no hypothesis reached acceptance_score " + NumberText(p.acceptance_score) + " in " +
                                std::to_string(result.n_iterations) + " draws"
                          : "no hypothesis kept acceptance_score " + NumberText(p.acceptance_score) +
                                " after refinement (best before: " + NumberText(best_score) + ")";
    }
    return Finish(std::move(result), start_time);
  }

  static DetectResult Finish(DetectResult result, Clock::time_point start_time) {
    result.timings.total_s = Seconds(start_time, Clock::now());
    return result;
  }
};

Detector::Detector(const PreparedModel& model, const DetectParams& params)
    : impl_(std::make_unique<Impl>(model, params)) {}
Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

const DetectParams& Detector::params() const { return impl_->params; }

namespace {

// Holds a prior in the detector for one search.
struct PriorScope {
  PriorScope(std::optional<DetectPrior>& slot, const std::optional<DetectPrior>& prior) : slot_(slot) { slot_ = prior; }
  ~PriorScope() { slot_.reset(); }
  PriorScope(const PriorScope&) = delete;
  PriorScope& operator=(const PriorScope&) = delete;

 private:
  std::optional<DetectPrior>& slot_;
};

}  // namespace

DetectResult Detector::Detect(const RgbdFrame& frame, const std::optional<Plane>& ground_camera,
                              const std::optional<DetectPrior>& prior) {
  const auto start_time = Clock::now();
  const PriorScope prior_scope(impl_->prior, prior);
  DetectResult result;
  if (frame.depth.empty()) {
    result.reason = "the frame has no depth image";
    return Impl::Finish(std::move(result), start_time);
  }
  if (frame.depth.width != frame.intrinsics.width_px || frame.depth.height != frame.intrinsics.height_px) {
    throw Error("detect: the depth image is " + std::to_string(frame.depth.width) + "x" +
                std::to_string(frame.depth.height) + " but the intrinsics are for " +
                std::to_string(frame.intrinsics.width_px) + "x" + std::to_string(frame.intrinsics.height_px) +
                "; expected the intrinsics of the depth image");
  }
  impl_->PrepareImage(frame.intrinsics);
  UnprojectParams unproject;
  unproject.min_depth_m = impl_->params.min_depth_m;
  unproject.max_depth_m = impl_->params.max_depth_m;
  unproject.compute_normals = false;  // the search estimates normals where it draws
  UnprojectInto(frame, unproject, impl_->unprojected);
  result.timings.unproject_s = Seconds(start_time, Clock::now());
  return impl_->Run(impl_->unprojected.cloud_camera, ground_camera, std::move(result), start_time);
}

DetectResult Detector::Detect(const PointCloud& cloud_camera, const CameraIntrinsics& intrinsics,
                              const std::optional<Plane>& ground_camera, const std::optional<DetectPrior>& prior) {
  const auto start_time = Clock::now();
  impl_->PrepareImage(intrinsics);
  const PriorScope prior_scope(impl_->prior, prior);
  return impl_->Run(cloud_camera, ground_camera, DetectResult{}, start_time);
}

DetectResult Detect(const PreparedModel& model, const RgbdFrame& frame, const std::optional<Plane>& ground_camera,
                    const DetectParams& params) {
  Detector detector(model, params);
  return detector.Detect(frame, ground_camera);
}

DetectResult Detect(const PreparedModel& model, const PointCloud& cloud_camera, const CameraIntrinsics& intrinsics,
                    const std::optional<Plane>& ground_camera, const DetectParams& params) {
  Detector detector(model, params);
  return detector.Detect(cloud_camera, intrinsics, ground_camera);
}

}  // namespace touchtrack
