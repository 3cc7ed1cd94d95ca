// Offline model preparation for detection (../shared/design/ALGORITHMS.md §2, Papazov &
// Burschka 2011, thesis §2.5.2): oriented surface samples, which of them each viewing
// direction sees, and the hash table of oriented point pairs of width ≈ d.
//
//   PreparedModel model = Prepare(MakeMug());            // ~0.2 s; or PrepareCached(mesh, {}, path)
//   DetectResult found = Detect(model, frame, std::nullopt, {});
//
// Model frame, metres throughout.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/mesh.h"
#include "touchtrack/core/params.h"

namespace touchtrack {

struct PrepareParams {
  static constexpr std::string_view kStage = "detect.prepare";

  std::uint64_t seed = 1;               // surface sampling and the verification subsample
  float sample_spacing_ratio = 0.025F;  // dense surface samples (for ICP) this far apart, × diameter
  float pair_spacing_ratio = 0.05F;     // the points that form the pair table this far apart, × diameter
  float pair_width_ratio = 0.45F;       // pair width d, × diameter
  float pair_width_tolerance_ratio = 0.1F;  // pairs of width d ± this × d are tabled
  float angle_step_deg = 12.0F;         // hash bin of the three angles of the descriptor
  int n_distance_bins = 2;              // hash bins over the width range d ± tolerance
  int n_verify_points = 500;            // verification subsample over the whole surface
  int view_subdivisions = 2;            // viewing directions: an icosphere subdivided this often (2 → 162)
  float max_view_angle_deg = 75.0F;     // a sample is seen only when its normal is this close to the view
  float keep_view_angle_deg = 60.0F;    // and kept only when some view this close to its normal sees it
  float smooth_normal_radius_m = 0.012F;  // verification normals: the model's PCA normals at this radius
  int n_smooth_levels = 3;              //   and at this many radii, each 1.3 × the last (the scene's normal
                                        //   radius grows with depth; the detector picks the nearest)
  float contour_margin_ratio = 0.08F;   // silhouette probes this far outside the outline, × diameter
  int n_contour_probes = 48;            // silhouette probes per view
  int min_points = 30;                  // fewer input points (a point-only scan) is an error
  float min_thickness_ratio = 0.005F;   // thinner than this × diameter along every direction is coplanar

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("seed", seed, ParamRange{}, "seed of surface sampling and the verification subsample");
    v("sample_spacing_ratio", sample_spacing_ratio, ParamRange{0.002, 0.2},
      "spacing of the dense samples (ICP), × diameter: smaller refines better, costs memory and time");
    v("pair_spacing_ratio", pair_spacing_ratio, ParamRange{0.005, 0.3},
      "spacing of the pair-table points, × diameter: smaller gives more exact hypotheses but more per key");
    v("pair_width_ratio", pair_width_ratio, ParamRange{0.05, 1.0},
      "pair width d, × diameter: smaller allows more occlusion but aligns less precisely");
    v("pair_width_tolerance_ratio", pair_width_tolerance_ratio, ParamRange{0.01, 0.5},
      "pairs of width d ± this × d are tabled: wider finds partners more often, costs table size");
    v("angle_step_deg", angle_step_deg, ParamRange{2.0, 60.0},
      "hash bin of the descriptor's angles: smaller discriminates more, needs more exact normals");
    v("n_distance_bins", n_distance_bins, ParamRange{1, 16}, "hash bins over the pair width range");
    v("n_verify_points", n_verify_points, ParamRange{20, 100000},
      "verification subsample of the surface: more scores finer, costs time per hypothesis");
    v("view_subdivisions", view_subdivisions, ParamRange{0, 4},
      "viewing directions from an icosphere subdivided this often (0: 12, 1: 42, 2: 162, 3: 642)");
    v("max_view_angle_deg", max_view_angle_deg, ParamRange{10.0, 90.0},
      "a sample counts as seen when its normal is within this of the view (the sensor drops grazing ones)");
    v("smooth_normal_radius_m", smooth_normal_radius_m, ParamRange{0.001, 0.2},
      "smallest radius of the model's PCA normals that verification compares with the scene's (same scale)");
    v("n_smooth_levels", n_smooth_levels, ParamRange{1, 8}, "radii of those normals, each 1.3 × the last");
    v("contour_margin_ratio", contour_margin_ratio, ParamRange{0.01, 0.5},
      "silhouette probes this far outside the outline, × diameter: beyond the sensor's edge bleeding");
    v("n_contour_probes", n_contour_probes, ParamRange{0, 10000},
      "silhouette probes per view (0 = no silhouette test): more is steadier, costs time per hypothesis");
    v("keep_view_angle_deg", keep_view_angle_deg, ParamRange{10.0, 90.0},
      "a sample is kept when a view this close to its normal sees it: smaller drops more of what hides under a surface");
    v("min_points", min_points, ParamRange{3, 1000000}, "a point-only model with fewer points is an error");
    v("min_thickness_ratio", min_thickness_ratio, ParamRange{0.0, 0.5},
      "a model thinner than this × diameter is coplanar, an error: its pose is ambiguous");
  }
};

// One tabled oriented pair: model points u and v (indices into PreparedModel::points_model)
// and the descriptor (Eq. 2.7) quantised to 8 bits each: byte 0 the width within the
// tabled range, bytes 1–3 the angles ∠(n_u, n_v), ∠(n_u, p_v − p_u), ∠(n_v, p_u − p_v) over [0, π].
struct ModelPair {
  std::uint32_t u = 0;
  std::uint32_t v = 0;
  std::uint32_t descriptor = 0;
};

// The prepared model. Plain data (Save/Load write every field); built only by Prepare.
struct PreparedModel {
  PrepareParams params;
  std::uint64_t fingerprint = 0;  // of the input mesh and the params (cache validity)

  float diameter_m = 0.0F;
  Eigen::Vector3f center_model = Eigen::Vector3f::Zero();  // bounding-box centre
  Eigen::Vector3f box_min_model = Eigen::Vector3f::Zero();  // the bounding box
  Eigen::Vector3f box_max_model = Eigen::Vector3f::Zero();
  float radius_m = 0.0F;          // of the bounding sphere about center_model
  float sample_spacing_m = 0.0F;
  float pair_width_m = 0.0F;
  float pair_tolerance_m = 0.0F;  // tabled widths: pair_width_m ± this
  float surface_area_m2 = 0.0F;   // estimated for point-only models
  float median_visible_area_m2 = 0.0F;  // over the views: the typical area the camera sees
  std::size_t n_input_points = 0; // vertices of the mesh

  // Dense oriented samples seen from at least one view (never the parts hidden inside).
  std::vector<Eigen::Vector3f> points_model;
  std::vector<Eigen::Vector3f> normals_model;  // unit, outward

  // Pair table: the pairs of key k are pairs[bucket_start[k] .. bucket_start[k + 1]).
  // key = ((distance_bin × A + angle_bin_1) × A + angle_bin_2) × A + angle_bin_3, A = n_angle_bins.
  int n_angle_bins = 0;
  std::vector<std::uint32_t> bucket_start;
  std::vector<ModelPair> pairs;

  // Views: unit directions from the object towards the camera (model frame). The dense
  // samples view v sees are view_points[view_start[v] .. view_start[v + 1]); its verification
  // subsample, in a seeded random order, verify_points[verify_start[v] .. verify_start[v + 1]).
  std::vector<Eigen::Vector3f> view_directions_model;
  std::vector<std::uint32_t> view_start;
  std::vector<std::uint32_t> view_points;
  std::vector<std::uint32_t> verify_start;
  std::vector<std::uint32_t> verify_points;
  // Normals of the verification points as a PCA of the model's surface within radius
  // smooth_normal_radius_m × 1.3^level sees them (a rim thinner than the radius takes the
  // walls' normal, as the scene's PCA does): smooth_normals[level × n + i] for dense point i
  // (zero for points not in any verification list).
  std::vector<Eigen::Vector3f> smooth_normals;

  // Silhouette probes of view v (model frame, just outside its outline at the outline's
  // depth): contour_points[contour_start[v] .. contour_start[v + 1]). Where the object truly
  // is, the scene there is background or an occluder, not a surface continuing the object.
  std::vector<std::uint32_t> contour_start;
  std::vector<Eigen::Vector3f> contour_points;

  // Distance to the surface over the bounding box: a grid of cells of surface_distance_cell_m
  // from box_min_model, surface_distance_size cells per axis, each the distance from the
  // cell's centre to the nearest dense sample in units of surface_distance_unit_m (saturating
  // at 255). A scene point inside the box but far from the surface occupies the object's
  // space: it cannot be an occluder in front of it (solids do not interpenetrate).
  float surface_distance_cell_m = 0.0F;
  float surface_distance_unit_m = 0.0F;
  Eigen::Vector3i surface_distance_size = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> surface_distance;

  // The distance from a model-frame point to the surface; +inf outside the box.
  [[nodiscard]] float SurfaceDistanceM(const Eigen::Vector3f& p_model) const;

  double prepare_time_s = 0.0;  // how long Prepare took (not saved; 0 after Load)

  [[nodiscard]] std::size_t n_views() const { return view_directions_model.size(); }
  // The view whose direction is closest to `towards_camera_model` (any length > 0).
  [[nodiscard]] std::size_t NearestView(const Eigen::Vector3f& towards_camera_model) const;
};

// Prepares `mesh` (model frame, metres). A mesh with faces is sampled uniformly by area
// (the faces, not only the vertices), normals interpolated from the vertex normals or, if
// it has none, the faces'; a point-only scan uses its points and their normals. Throws
// Error naming what is wrong: no points, fewer than min_points points (point-only), no
// normals (point-only), non-finite coordinates, zero area, or all points in one plane.
[[nodiscard]] PreparedModel Prepare(const Mesh& mesh, const PrepareParams& params = {});

// The fingerprint Prepare would give `mesh` with `params` (FNV-1a of both and the format version).
[[nodiscard]] std::uint64_t ModelFingerprint(const Mesh& mesh, const PrepareParams& params);

// Version of the binary cache format and of what Prepare computes (raise it when either
// changes); a file of another version is stale.
inline constexpr std::uint32_t kPreparedModelFormatVersion = 2;

// Writes `model` to `path` (binary: magic, version, fingerprint, every field). Throws
// FileError when the file cannot be written.
void SavePreparedModel(const PreparedModel& model, const std::filesystem::path& path);

// Reads a file written by SavePreparedModel. Throws FileError naming the file and what is
// wrong: not a touchtrack model cache, another format version, truncated, or inconsistent
// (an index out of range, a table that does not add up).
[[nodiscard]] PreparedModel LoadPreparedModel(const std::filesystem::path& path);

enum class CacheStatus {
  kLoaded,             // the cache matched the mesh and params
  kBuiltNoCache,       // there was no cache file; it was written
  kRebuiltStale,       // the cache was for another mesh, params or format version; rewritten
  kRebuiltUnreadable,  // the cache could not be read (truncated, corrupt); rewritten
};

struct PrepareCachedResult {
  PreparedModel model;
  CacheStatus status = CacheStatus::kBuiltNoCache;
  std::string note;  // why the cache was not used, when it was not
};

// Loads the model from `cache_path` when it holds this mesh and params (same fingerprint
// and version); otherwise prepares it and writes the cache. Throws what Prepare throws, and
// FileError when the cache cannot be written.
[[nodiscard]] PrepareCachedResult PrepareCached(const Mesh& mesh, const PrepareParams& params,
                                                const std::filesystem::path& cache_path);

}  // namespace touchtrack
