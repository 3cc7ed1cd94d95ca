// The plane the objects stand on (thesis §3.2.2 "Plane segmentation", §3.3.3): from three
// pixels the user clicks (the thesis' way), or fitted automatically (seeded RANSAC and a
// least-squares refinement); then every point on or below it is removed.
//
// A plane is n · p = d in the camera frame, n unit and oriented towards the camera (so the
// camera, at the origin, is on the positive side: d < 0). The signed distance n · p − d
// is positive above the plane (the camera's side), the convention of sim's GroundPlane.
// (The type is `Plane`, not `GroundPlane`: sim already names its rendered plane so.)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "touchtrack/core/params.h"
#include "touchtrack/core/point_cloud.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack {

struct Plane {
  Eigen::Vector3f n_camera = Eigen::Vector3f(0.0F, -1.0F, 0.0F);  // unit, towards the camera
  float d_m = -0.5F;                                               // n · p = d on the plane

  // n · p − d: positive on the camera's side (above), negative below.
  [[nodiscard]] float SignedDistanceM(const Eigen::Vector3f& p_camera) const { return n_camera.dot(p_camera) - d_m; }
};

// --- From three pixels --------------------------------------------------------------------

struct PlaneFromPixelsParams {
  static constexpr std::string_view kStage = "scene.plane_from_pixels";

  int search_radius_px = 2;    // a clicked pixel without depth takes the median depth within this radius
  float min_angle_deg = 2.0F;  // the smallest angle of the triangle ABC; thinner ones count as collinear

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("search_radius_px", search_radius_px, ParamRange{0, 20},
      "a clicked pixel without depth uses the median depth this near: larger forgives sloppy clicks");
    v("min_angle_deg", min_angle_deg, ParamRange{0.01, 30.0},
      "smallest angle of the clicked triangle: thinner triangles are collinear (an unstable plane)");
  }
};

// The plane through the points under three pixels (x, y) of `frame` (unprojected with
// frame.intrinsics), oriented towards the camera. Throws Error when a pixel is outside the
// image, has no depth within search_radius_px, or the three points are (nearly) collinear
// or coincide, naming the pixel and what was expected.
[[nodiscard]] Plane PlaneFromPixels(const RgbdFrame& frame, const std::array<Eigen::Vector2i, 3>& pixels,
                                    const PlaneFromPixelsParams& params = {});

// --- Automatic fit ------------------------------------------------------------------------

struct GroundPlaneParams {
  static constexpr std::string_view kStage = "scene.ground_plane";

  std::uint64_t seed = 1;            // RANSAC's draws
  int n_iterations = 200;            // RANSAC hypotheses: more finds smaller planes, costs linearly
  int n_sample_points = 3000;        // hypotheses are scored on this many points spread over the cloud
  float inlier_distance_m = 0.012F;  // |n · p − d| below this is on the plane; Kinect noise is ~5 mm at 1.5 m
  float up_weight = 2.0F;            // a plane's score is its inliers × (1 + up_weight × max(0, −n_y)):
                                     // planes facing up in the image (tables, floors) beat walls
  float min_inlier_fraction = 0.05F; // the best plane must hold this share of the points, else no plane
  float min_extent_m = 0.1F;         // and its points must span this much across (5th–95th percentile, in both
                                     // directions of the plane), else its tilt is undetermined: no plane
  int n_refine_iterations = 2;       // least-squares refits on the inliers of the whole cloud

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("seed", seed, ParamRange{}, "seed of RANSAC's draws");
    v("n_iterations", n_iterations, ParamRange{1, 100000}, "RANSAC hypotheses: more finds smaller planes, costs linearly");
    v("n_sample_points", n_sample_points, ParamRange{10, 10000000},
      "points hypotheses are scored on: more is steadier, costs linearly");
    v("inlier_distance_m", inlier_distance_m, ParamRange{0.0001, 0.2},
      "distance that counts as on the plane: larger absorbs noise, eats low object parts");
    v("up_weight", up_weight, ParamRange{0.0, 100.0},
      "preference for planes facing up in the image (tables) over walls; 0 = largest plane wins");
    v("min_inlier_fraction", min_inlier_fraction, ParamRange{0.0, 1.0},
      "share of the points the plane must hold, else no plane is reported");
    v("min_extent_m", min_extent_m, ParamRange{0.0, 10.0},
      "the plane's points must span this much in both directions of the plane (5th-95th percentile), else no plane: "
      "a table seen edge-on (the camera a few cm above it) is a strip, and a strip fixes no tilt about its length");
    v("n_refine_iterations", n_refine_iterations, ParamRange{0, 20}, "least-squares refits on all inliers");
  }
};

struct GroundPlaneResult {
  bool valid = false;
  std::string reason;            // why there is no plane when !valid
  Plane plane;                   // oriented towards the camera
  std::size_t n_points = 0;      // points of the cloud
  std::size_t n_inliers = 0;     // of the whole cloud within inlier_distance_m of the refined plane
  float extent_m = 0.0F;         // how far its inliers span across (the narrower in-plane direction, 5th–95th percentile)
  float rms_m = 0.0F;            // RMS distance of the inliers to the plane
};

// The dominant supporting plane of `cloud_camera` (camera frame): the RANSAC plane with the
// best score (inliers weighted towards planes that face up in the image), refined by
// least squares. Deterministic in params.seed. !valid with a reason when the cloud has
// fewer than 3 points, no plane holds min_inlier_fraction of them, or the best one's points
// span less than min_extent_m across (a strip: its tilt about the strip is noise).
[[nodiscard]] GroundPlaneResult FitGroundPlane(const PointCloud& cloud_camera, const GroundPlaneParams& params = {});

// --- Removal ------------------------------------------------------------------------------

struct RemovePlaneResult {
  PointCloud cloud_camera;     // the points more than tolerance_m above the plane, every array kept
  std::size_t n_removed = 0;   // on the plane (within tolerance) or below it
};

// Keeps only the points with n · p − d > tolerance_m (above the plane by more than the
// tolerance); every array of the cloud (normals, colours, pixel index) follows its points.
[[nodiscard]] RemovePlaneResult RemovePlane(const PointCloud& cloud_camera, const Plane& plane, float tolerance_m);

}  // namespace touchtrack
