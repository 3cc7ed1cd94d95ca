// Point-to-plane ICP of a model template against an organised depth image
// (../shared/design/ALGORITHMS.md §3), coarse to fine: first nearest-neighbour association
// (a KD-tree over the measured points near the object: a wide basin, for large motion),
// then projective association (each template point meets the measured point at the pixel
// it projects to: fast and exact near the solution). Robust (Huber) weights, Gauss–Newton
// on SE(3) with 6×6 normal equations. Measured points in front of the model surface are
// occluders (a hand), not correspondences.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/image.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/pose.h"

namespace touchtrack {

struct IcpParams {
  static constexpr std::string_view kStage = "track.icp";

  int max_iterations = 12;             // projective iterations at most
  int nearest_iterations = 0;          // nearest-neighbour iterations first (0: none; a tracker's fallback for large motion)
  float nearest_max_distance_m = 0.05F;  // a nearest-neighbour pair farther apart is none
  float max_distance_m = 0.02F;        // a projective pair farther apart (along the ray) is no correspondence
  float occluder_margin_m = 0.01F;     // a measured point this much nearer the camera than the model is an occluder
  float huber_m = 0.003F;              // residuals beyond this get weight huber / |r|
  float inlier_distance_m = 0.003F;    // a pair is an inlier when its depths differ by at most this
  float inlier_distance_quad_per_m = 0.003F;  //   + this × z² (the Kinect's noise and steps grow as z²)
  float min_normal_dot = 0.17F;        // template points whose normal faces away from the ray (cos) are skipped
  int min_correspondences = 30;        // fewer: the result is not converged (no update)
  float stop_translation_m = 1e-5F;    // an update smaller than this and …
  float stop_rotation_rad = 1e-5F;     // … this ends the iterations
  float max_step_rotation_rad = 0.3F;  // a Gauss-Newton step turns the object about its centre by at most this
  int search_radius_px = 0;            // 0: the projected pixel only; r: the nearest depth within ±r px
  int edge_reach_px = 3;               // a measured pixel this close to a jump to farther depth is no pair (0: any is)
  float edge_min_jump_m = 0.03F;       //   a jump by at least this
  float edge_max_normal_dot = 0.7F;    //   for a template point seen more obliquely than this (cos; 1: every one)

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("max_iterations", max_iterations, ParamRange{1, 200}, "projective Gauss-Newton iterations at most");
    v("nearest_iterations", nearest_iterations, ParamRange{0, 200},
      "nearest-neighbour iterations before them: a wider basin for large motion, slower");
    v("nearest_max_distance_m", nearest_max_distance_m, ParamRange{0.001, 0.5}, "farthest nearest-neighbour pair");
    v("max_distance_m", max_distance_m, ParamRange{0.001, 0.5}, "model and measured point farther apart are no pair");
    v("occluder_margin_m", occluder_margin_m, ParamRange{0.001, 0.5},
      "a measured point this much nearer than the model is an occluder, not a pair");
    v("inlier_distance_m", inlier_distance_m, ParamRange{0.0001, 0.1},
      "constant part of the depth gap within which a pair is an inlier (the tracking quality)");
    v("inlier_distance_quad_per_m", inlier_distance_quad_per_m, ParamRange{0.0, 0.1},
      "part of that gap growing with depth squared");
    v("huber_m", huber_m, ParamRange{0.0001, 0.1}, "Huber threshold of the point-to-plane residual");
    v("min_normal_dot", min_normal_dot, ParamRange{0.0, 1.0}, "skip template points seen at a grazing angle (cos)");
    v("min_correspondences", min_correspondences, ParamRange{6, 100000}, "fewer pairs: no update");
    v("stop_translation_m", stop_translation_m, ParamRange{0.0, 0.01}, "convergence: translation update");
    v("stop_rotation_rad", stop_rotation_rad, ParamRange{0.0, 0.1}, "convergence: rotation update");
    v("max_step_rotation_rad", max_step_rotation_rad, ParamRange{0.001, 3.2},
      "a Gauss-Newton step turns the object about its centre by at most this (its centre moves as the step moves "
      "it): along a nearly unobservable turn (a mug's axis, the handle hidden) one step turned by 100 degrees and "
      "more, a screw about the camera that carried the model centimetres away");
    v("edge_reach_px", edge_reach_px, ParamRange{0, 10},
      "a measured pixel within this many pixels (along a row or column) of a jump to depth farther by "
      "edge_min_jump_m is no pair: a depth camera spreads the foreground's depth outward at its edges (a Kinect v1 "
      "by a pixel or two, blurred further by its lateral noise), and that spread pulled a surface seen edge-on, a "
      "mug's rim, up by 2 mm (0: every pixel pairs)");
    v("edge_min_jump_m", edge_min_jump_m, ParamRange{0.0, 1.0}, "the depth jump of that edge");
    v("edge_max_normal_dot", edge_max_normal_dot, ParamRange{0.0, 1.0},
      "that rule holds for template points whose normal's cosine to the ray is below this (seen obliquely, as a rim "
      "edge-on); points facing the camera pair at an edge as well: a mug's handle, a few pixels wide, is all edge, and "
      "without its pairs a finger beside it turned the mug by 50 degrees (1: the rule for every point)");
    v("search_radius_px", search_radius_px, ParamRange{0, 5}, "look for the nearest depth within ± this many pixels");
  }
};

// The template: oriented points of the model surface that may be visible (model frame).
struct IcpTemplate {
  const std::vector<Eigen::Vector3f>* points_model = nullptr;
  const std::vector<Eigen::Vector3f>* normals_model = nullptr;  // unit, outward
  const std::vector<std::uint32_t>* subset = nullptr;           // indices to use; null: all
};

// The measured scene: depth (raw units × depth_unit_m = metres), its intrinsics.
struct IcpScene {
  const DepthImage* depth = nullptr;
  float depth_unit_m = 0.001F;
  CameraIntrinsics intrinsics;
};

// A prior on where the model's centre (its points' mean) is, that of a pose (a tracker's
// prediction): the cost gains weight × |centre − the pose's centre|² (metres; a
// point-to-plane pair adds r², so the weight counts as that many pairs along every
// direction). Directions the depth constrains hardly feel it; one it does not (a mug seen
// from its side at a low angle slides along its axis at no cost) is held there instead of
// drifting.
struct IcpCentrePrior {
  Pose camera_T_model = Pose::Identity();
  float weight = 0.0F;
};

struct IcpResult {
  Pose camera_T_model = Pose::Identity();
  bool converged = false;             // stopped by the update threshold, with enough pairs
  int n_iterations = 0;
  int n_candidates = 0;               // template points facing the camera and in the image (last iteration)
  int n_correspondences = 0;          // of them with a measured point within max_distance_m
  int n_occluded = 0;                 // of them behind an occluder
  int n_inliers = 0;                  // of the correspondences, those whose depths agree within the inlier distance
  float rms_residual_m = 0.0F;        // point-to-plane, over the correspondences
  Eigen::Matrix<float, 6, 6> hessian = Eigen::Matrix<float, 6, 6>::Zero();  // JᵀWJ of the last iteration (twist: translation, rotation)
};

// d r / d δ at δ = 0 of the point-to-plane residual r = (R_δ n) · (Exp(δ) p − q), the model
// point p and its normal n moved together by the left perturbation Exp(δ) (δ: translation,
// rotation): [n; q × n]. (The normal's rotation adds n × (p − q) to p × n, giving q × n.)
[[nodiscard]] Vector6f PointToPlaneJacobian(const Eigen::Vector3f& n_camera, const Eigen::Vector3f& q_camera);

// Refines camera_T_model_initial. Throws Error when the template or scene is missing or
// their sizes disagree.
[[nodiscard]] IcpResult RunIcp(const IcpTemplate& model, const IcpScene& scene, const Pose& camera_T_model_initial,
                               const IcpParams& params, const std::optional<IcpCentrePrior>& prior = std::nullopt);

}  // namespace touchtrack
