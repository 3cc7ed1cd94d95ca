// Online recognition (../shared/design/ALGORITHMS.md §2 "Online, per scene"; Papazov &
// Burschka 2011; thesis §2.5.2, §3.3.3): the RANSAC over oriented point pairs that finds a
// prepared model in one depth frame.
//
//  1. unproject; remove the ground plane (given, or fitted); a voxel grid over the rest;
//  2. iterations N = ln(1 − P_s) / ln(1 − p) from the wanted success probability P_s and
//     the chance p that one draw yields a correct hypothesis (from the model's expected
//     share of the scene);
//  3. draw p_u from the occupied cells, p_v from the cells at distance ≈ d; PCA normals at
//     the two; the descriptor; the model pairs of matching descriptor;
//  4. one hypothesis per model pair, verified on the organised depth image: a model point
//     seen from the camera is supported when the measured depth (and normal) at its pixel
//     agrees, and a violation when the measurement lies behind it (the camera would have
//     seen the model instead) or inside the model's volume; silhouette probes test that no
//     surface continues past the model's outline. First a quick test on a few points; a
//     promising hypothesis is polished (projective point-to-plane) and tested again, then
//     verified on the model's visible subsample;
//  5. conflict resolution (hypotheses that explain the same pixels: keep the best), ICP
//     (point-to-plane, KD-tree) on the best distinct ones, turns about the model's axes (a
//     mug's handle) and half turns that turn it over (a mug's top for its bottom, ranked with
//     upright_bonus), and a final verification, two-sided (scene cells near the model that it
//     does not explain count against it), that ranks them. A refined hypothesis scoring
//     early_stop_score ends the search early.
// Deterministic in DetectParams::seed. Scores are shares of the model's visible points, so
// comparable across objects and distances; acceptance_score was set on simulated scenes
// (see bench/detect_bench.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/params.h"
#include "touchtrack/core/point_cloud.h"
#include "touchtrack/core/pose.h"
#include "touchtrack/core/rgbd_frame.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/scene/ground_plane.h"

namespace touchtrack {

struct DetectParams {
  static constexpr std::string_view kStage = "detect";

  std::uint64_t seed = 1;  // every draw of the search

  // Scene.
  float min_depth_m = 0.2F;             // nearer measurements are ignored (RealSense D400: from ~0.2 m; Kinect v1 ~0.5 m)
  float max_depth_m = 4.0F;             // farther ones too
  bool fit_ground_plane = true;         // when no plane is given, fit one (GroundPlaneParams defaults, this seed)
  float ground_tolerance_m = 0.008F;    // points less than this (+ the depth noise) above the plane are ground
  float voxel_size_m = 0.005F;          // scene cells drawn from: smaller samples finer, costs iterations
  float normal_radius_m = 0.012F;       // PCA neighbourhood of a scene point's normal: at least this,
  float normal_radius_per_m = 0.014F;   //   and this × depth (far data is noisier and quantised coarser)
  int min_scene_cells = 20;             // fewer occupied cells above the ground: nothing to find

  // Iterations.
  float success_probability = 0.995F;   // wanted chance of drawing at least one correct pair
  float max_occlusion = 0.5F;           // the largest hidden share of the object planned for
  float pair_success_probability = 0.4F;   // chance a draw with p_u on the object gives a correct hypothesis
  int min_iterations = 100;
  int max_iterations = 4000;

  // Matching.
  float angle_tolerance_deg = 10.0F;    // descriptor angles of scene and model pair may differ by this
  float width_tolerance_m = 0.004F;     // and their widths by this
  int max_hypotheses_per_draw = 150;    // more matching model pairs are thinned evenly

  // Verification.
  float depth_tolerance_m = 0.003F;        // a model point is supported when |z_measured − z_model| is within
  float depth_tolerance_quad_per_m = 0.0025F;  //   depth_tolerance_m + this × z² (the Kinect's noise grows as z²)
  float noise_sigma_m = 0.0009F;           // the sensor's depth noise σ = this + noise_sigma_quad_per_m × z²
  float noise_sigma_quad_per_m = 0.0014F;  //   (Kinect v1: ~1.4 mm at 0.6 m, ~2 mm at 1 m, ~4 mm at 1.5 m)
  float pose_sigma_m = 0.001F;             // the refined pose's uncertainty, added to σ
  float hypothesis_slack_m = 0.006F;       // added before ICP: a raw hypothesis is a few mm off
  float normal_full_angle_deg = 12.0F;     // support counts fully when the scene's normal is this close,
  float max_normal_angle_deg = 30.0F;      //   fading to nothing here
  float full_weight_incidence_deg = 50.0F; // model points seen at up to this incidence count fully,
  float zero_weight_incidence_deg = 80.0F; //   fading to nothing here (grazing: edge bleeding, dropout)
  float unknown_normal_weight = 0.5F;      // support weight where the scene has no reliable normal (edges)
  float free_space_factor = 2.0F;          // a violation is a measurement this × tolerance behind the model point
  float penalty_weight = 1.0F;             // score = support − penalty_weight × violations (fractions)
  float occluder_min_gap_m = 0.02F;        // a surface this far in front of a model point occludes it (left
                                           //   out); nearer, it envelops the model: unexplained
  float max_occluded_share = 0.5F;         // at most this share of the visible points is left out as occluded
  float unexplained_weight = 1.0F;         // refined scores −= this × share of the scene's cells in the model's
                                           //   bounding box (grown by the next) it does not explain
  float unexplained_margin_ratio = 0.1F;   //   × diameter
  float contour_weight = 1.0F;             // score −= this × share of silhouette probes on a continuing surface
  float min_visible_share = 0.8F;          // shares are of at least this × the typical view's visible points
  int n_quick_points = 24;                 // first test of a hypothesis on this many points (depth only)
  float polish_min_score = 0.25F;          // scoring this, it is polished (a few projective point-to-plane
  int polish_iterations = 3;               //   steps on n_polish_points, correspondences within
  int n_polish_points = 60;                //   polish_distance_m) and tested again,
  float polish_distance_m = 0.02F;
  float quick_min_score = 0.45F;           //   needing this to be verified fully
  float candidate_min_score = 0.15F;       // a raw hypothesis scoring this is kept for refinement
  float acceptance_score = 0.22F;          // final score (after ICP) an instance needs
  float refine_trigger_score = 0.35F;      // a raw hypothesis scoring this is refined at once ...
  float early_stop_score = 0.35F;          // ... and ends the search when it then scores this
  int max_early_refines = 10;              // at most this many such refinements per frame
  int max_candidates = 48;                 // best fully verified hypotheses kept for conflict resolution
  int max_refinements = 8;                 // best distinct hypotheses refined by ICP at the end
  float turn_step_deg = 30.0F;             // refined instances are also tried turned about the model's axes
                                           //   in these steps (a mug's handle), and turned over
                                           //   (half turns about its x and y axes); 360 = neither
  float upright_bonus = 0.1F;              // instances rank by score + this × (the model's z axis · up): of poses
                                           //   depth cannot tell apart (a mug's top and bottom), the standing one
  int max_instances = 4;                   // instances returned
  float conflict_overlap = 0.3F;           // hypotheses sharing this share of supported pixels conflict

  // ICP refinement.
  int icp_iterations = 12;
  float icp_start_distance_m = 0.02F;  // correspondences farther than this are ignored (first iteration)
  float icp_end_distance_m = 0.006F;   // ... shrinking linearly to this (last iteration)

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("seed", seed, ParamRange{}, "seed of every draw of the search");
    v("min_depth_m", min_depth_m, ParamRange{0.0, 20.0}, "nearer measurements are ignored");
    v("max_depth_m", max_depth_m, ParamRange{0.01, 20.0}, "farther measurements are ignored");
    v("fit_ground_plane", fit_ground_plane, ParamRange{}, "fit the ground plane when none is given");
    v("ground_tolerance_m", ground_tolerance_m, ParamRange{0.0, 0.2},
      "points this near the ground plane (plus depth noise) are ground: larger loses low object parts");
    v("voxel_size_m", voxel_size_m, ParamRange{0.001, 0.1},
      "scene cell size for drawing points: smaller samples finer, needs more iterations");
    v("normal_radius_m", normal_radius_m, ParamRange{0.002, 0.1},
      "smallest neighbourhood of a scene point's PCA normal: larger is steadier, rounds small parts");
    v("normal_radius_per_m", normal_radius_per_m, ParamRange{0.0, 0.1},
      "the PCA neighbourhood grows to this × depth: steadier far normals, rounder small parts");
    v("min_scene_cells", min_scene_cells, ParamRange{3, 1000000}, "fewer occupied cells above the ground: no search");
    v("success_probability", success_probability, ParamRange{0.5, 0.999999},
      "wanted chance of at least one correct draw: higher costs iterations (N = ln(1-P)/ln(1-p))");
    v("max_occlusion", max_occlusion, ParamRange{0.0, 0.95},
      "largest hidden share of the object planned for: higher costs iterations");
    v("pair_success_probability", pair_success_probability, ParamRange{0.001, 1.0},
      "chance that a draw with p_u on the object gives a correct hypothesis: lower costs iterations");
    v("min_iterations", min_iterations, ParamRange{1, 10000000}, "fewest draws");
    v("max_iterations", max_iterations, ParamRange{1, 10000000}, "most draws (caps N in very cluttered scenes)");
    v("angle_tolerance_deg", angle_tolerance_deg, ParamRange{0.5, 60.0},
      "descriptor angles may differ by this: larger tolerates noisy normals, yields more hypotheses");
    v("width_tolerance_m", width_tolerance_m, ParamRange{0.0001, 0.1}, "pair widths may differ by this");
    v("max_hypotheses_per_draw", max_hypotheses_per_draw, ParamRange{1, 1000000},
      "more matching model pairs per draw are thinned evenly: bounds the time of one draw");
    v("depth_tolerance_m", depth_tolerance_m, ParamRange{0.0001, 0.1},
      "constant part of the depth agreement that counts as support");
    v("depth_tolerance_quad_per_m", depth_tolerance_quad_per_m, ParamRange{0.0, 0.1},
      "part growing with depth squared (sensor noise and quantisation)");
    v("noise_sigma_m", noise_sigma_m, ParamRange{0.00001, 0.1},
      "constant part of the sensor's depth noise σ: support is the Gaussian likelihood of the residual");
    v("noise_sigma_quad_per_m", noise_sigma_quad_per_m, ParamRange{0.0, 0.1}, "part of σ growing with depth squared");
    v("pose_sigma_m", pose_sigma_m, ParamRange{0.0, 0.1},
      "uncertainty of a refined pose added to σ (raw hypotheses use half their slack)");
    v("hypothesis_slack_m", hypothesis_slack_m, ParamRange{0.0, 0.1},
      "extra tolerance for raw hypotheses before ICP: larger keeps rough ones, admits wrong ones");
    v("normal_full_angle_deg", normal_full_angle_deg, ParamRange{0.0, 179.0},
      "support counts fully when the scene normal is within this of the model's");
    v("max_normal_angle_deg", max_normal_angle_deg, ParamRange{1.0, 180.0},
      "and not at all beyond this: smaller rejects curved-on-flat fits, needs steadier normals");
    v("full_weight_incidence_deg", full_weight_incidence_deg, ParamRange{0.0, 89.0},
      "model points seen at up to this incidence count fully in verification");
    v("zero_weight_incidence_deg", zero_weight_incidence_deg, ParamRange{1.0, 90.0},
      "their weight fades to 0 here: grazing points are the sensor's least reliable");
    v("unknown_normal_weight", unknown_normal_weight, ParamRange{0.0, 1.0},
      "support weight of a point whose scene normal is unreliable (edges, thin parts)");
    v("free_space_factor", free_space_factor, ParamRange{1.0, 20.0},
      "a measurement this many tolerances behind a model point is a free-space violation");
    v("penalty_weight", penalty_weight, ParamRange{0.0, 20.0}, "weight of the violations in the score");
    v("occluder_min_gap_m", occluder_min_gap_m, ParamRange{0.0, 1.0},
      "a surface this far in front of a model point occludes it; nearer it counts against the model");
    v("max_occluded_share", max_occluded_share, ParamRange{0.0, 1.0},
      "most of the visible model left out as occluded: higher finds more occluded objects, admits hiding fakes");
    v("unexplained_weight", unexplained_weight, ParamRange{0.0, 20.0},
      "weight of the scene's cells near the model that it does not explain (refined scores only)");
    v("unexplained_margin_ratio", unexplained_margin_ratio, ParamRange{0.0, 2.0},
      "the unexplained cells are those in the model's bounding box grown by this × diameter");
    v("contour_weight", contour_weight, ParamRange{0.0, 20.0},
      "weight of silhouette violations (a surface continuing past the model's outline) in the score");
    v("min_visible_share", min_visible_share, ParamRange{0.0, 2.0},
      "shares are of at least this × the model's typical visible points: views showing little (a mug's bottom) score low");
    v("n_quick_points", n_quick_points, ParamRange{4, 10000}, "points of the quick first test of a hypothesis");
    v("polish_min_score", polish_min_score, ParamRange{-1.0, 1.0},
      "quick score for which a raw hypothesis is polished: lower polishes more, costs time");
    v("polish_iterations", polish_iterations, ParamRange{0, 20}, "projective point-to-plane steps of a polish");
    v("n_polish_points", n_polish_points, ParamRange{6, 10000}, "model points a polish uses");
    v("polish_distance_m", polish_distance_m, ParamRange{0.001, 0.2}, "largest depth gap a polish correspondence may have");
    v("quick_min_score", quick_min_score, ParamRange{-1.0, 1.0},
      "quick score (after polishing) needed for full verification: lower verifies more hypotheses, costs time");
    v("acceptance_score", acceptance_score, ParamRange{-1.0, 1.0},
      "final score (support − violations, shares of the visible model) an instance needs: higher rejects more look-alikes");
    v("candidate_min_score", candidate_min_score, ParamRange{-1.0, 1.0},
      "raw (unrefined) score a hypothesis needs to be kept for refinement: lower keeps rougher ones");
    v("refine_trigger_score", refine_trigger_score, ParamRange{-1.0, 2.0},
      "a raw hypothesis scoring this is refined at once to test for an early stop");
    v("early_stop_score", early_stop_score, ParamRange{-1.0, 2.0},
      "a refined hypothesis scoring this ends the search: lower is faster, risks stopping on a look-alike");
    v("max_early_refines", max_early_refines, ParamRange{0, 1000}, "most early-stop refinements per frame");
    v("max_candidates", max_candidates, ParamRange{1, 10000}, "best verified hypotheses kept for conflict resolution");
    v("max_refinements", max_refinements, ParamRange{1, 1000},
      "best distinct hypotheses refined by ICP: more finds objects outscored before refinement, costs ~3 ms each");
    v("turn_step_deg", turn_step_deg, ParamRange{1.0, 360.0},
      "refined instances are tried turned about the model's principal axes in these steps (near-symmetric objects), "
      "and turned over about its x and y axes; 360 = neither");
    v("upright_bonus", upright_bonus, ParamRange{0.0, 1.0},
      "instances rank by score + this × (the model's z axis · up: the ground plane's normal, else the camera's -y): "
      "of poses depth cannot tell apart (a mug's top and bottom, seen from its side) the upright one wins; 0: score alone");
    v("max_instances", max_instances, ParamRange{1, 1000}, "most instances returned");
    v("conflict_overlap", conflict_overlap, ParamRange{0.0, 1.0},
      "hypotheses sharing this share of their supported pixels explain the same object");
    v("icp_iterations", icp_iterations, ParamRange{0, 200}, "ICP iterations per accepted instance");
    v("icp_start_distance_m", icp_start_distance_m, ParamRange{0.0005, 1.0},
      "ICP's correspondence distance at the first iteration");
    v("icp_end_distance_m", icp_end_distance_m, ParamRange{0.0005, 1.0},
      "ICP's correspondence distance at the last iteration");
  }
};

struct DetectInstance {
  Pose camera_T_model = Pose::Identity();
  float score = 0.0F;         // support − penalties (weighted: penalty, contour_penalty, unexplained), after ICP
  float support = 0.0F;       // soft share of the visible model points the depth image confirms (depth and normal fit)
  float penalty = 0.0F;       // share of them in free space in front of the measured surface (or inside a surface)
  float contour_penalty = 0.0F;  // share of silhouette probes where a surface continues past the outline
  float unexplained = 0.0F;   // share of the scene's cells in the model's bounding sphere it does not explain
  std::size_t n_visible = 0;  // model points facing the camera at this pose (verification subsample)
  std::size_t n_support = 0;
  std::size_t n_penalty = 0;
  float score_before_icp = 0.0F;
  int icp_iterations = 0;
  float icp_rms_m = 0.0F;     // point-to-plane RMS of the last ICP iteration's inliers
};

struct DetectTimings {
  double unproject_s = 0.0;
  double ground_plane_s = 0.0;
  double downsample_s = 0.0;  // voxel grid and the neighbour index
  double search_s = 0.0;      // draws, hypotheses, verification
  double refine_s = 0.0;      // conflict resolution, ICP, final verification
  double total_s = 0.0;
};

struct DetectResult {
  bool valid = false;          // at least one instance passed acceptance_score
  std::string reason;          // why not, when !valid
  std::vector<DetectInstance> instances;  // best ranked first (score, upright preferred: upright_bonus)
  DetectTimings timings;

  bool has_ground_plane = false;
  Plane ground_plane;          // the plane used (given or fitted), when has_ground_plane
  std::size_t n_scene_points = 0;      // in depth range
  std::size_t n_candidate_points = 0;  // above the ground
  std::size_t n_cells = 0;             // occupied voxel cells drawn from
  int n_iterations_planned = 0;
  int n_iterations = 0;                // draws made (fewer when stopped early)
  bool stopped_early = false;
  std::size_t n_hypotheses = 0;        // quick-tested
  std::size_t n_polished = 0;          // polished after a promising quick test
  std::size_t n_verified = 0;          // fully verified
};

// An expected orientation of the object: see Detector::Detect.
struct DetectPrior {
  Pose camera_T_model = Pose::Identity();
  float max_turn_rad = 0.0F;
};

// Finds `model` in frames, reusing its buffers from frame to frame (keep one per model).
class Detector {
 public:
  // `model` is referenced and must outlive the detector.
  Detector(const PreparedModel& model, const DetectParams& params);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;

  // The model in `frame`. `ground_camera`: the supporting plane (PlaneFromPixels,
  // FitGroundPlane); without one it is fitted when fit_ground_plane. Throws Error only for
  // unusable intrinsics; a frame without depth is valid == false with the reason. `prior`:
  // as below.
  [[nodiscard]] DetectResult Detect(const RgbdFrame& frame, const std::optional<Plane>& ground_camera = std::nullopt,
                                    const std::optional<DetectPrior>& prior = std::nullopt);

  // The same for a cloud in the camera frame; `intrinsics` give the image the points are
  // projected into for verification (their pixel_index when they have one). `prior`: where
  // the object is expected turned (a tracker searching near its last pose): instances turned
  // from it by more than its max_turn_rad rank below every instance within it.
  [[nodiscard]] DetectResult Detect(const PointCloud& cloud_camera, const CameraIntrinsics& intrinsics,
                                    const std::optional<Plane>& ground_camera = std::nullopt,
                                    const std::optional<DetectPrior>& prior = std::nullopt);

  [[nodiscard]] const DetectParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off forms (a fresh detector each call).
[[nodiscard]] DetectResult Detect(const PreparedModel& model, const RgbdFrame& frame,
                                  const std::optional<Plane>& ground_camera, const DetectParams& params = {});
[[nodiscard]] DetectResult Detect(const PreparedModel& model, const PointCloud& cloud_camera,
                                  const CameraIntrinsics& intrinsics, const std::optional<Plane>& ground_camera,
                                  const DetectParams& params = {});

}  // namespace touchtrack
