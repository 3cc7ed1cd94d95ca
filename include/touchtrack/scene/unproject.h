// Depth image → point cloud in the camera frame (thesis Appendix A, §3.2.2 "Data
// Pre-processing"), with normals from the organised pixel neighbourhood.
#pragma once

#include <cstddef>
#include <string_view>

#include "touchtrack/core/params.h"
#include "touchtrack/core/point_cloud.h"
#include "touchtrack/core/rgbd_frame.h"

namespace touchtrack {

struct UnprojectParams {
  static constexpr std::string_view kStage = "scene.unproject";

  float min_depth_m = 0.2F;   // nearer measurements are dropped (Kinect v1 returns data from ~0.5 m, RealSense D400 from ~0.2 m)
  float max_depth_m = 4.0F;   // farther ones are dropped; the depth step grows as z², so far data is coarse
  bool compute_normals = true;  // normals cost time; the tracker needs them, `info` does not
  int normal_step_px = 2;     // neighbour offset for normals: larger smooths noise but blurs edges
  float max_depth_jump_ratio = 0.05F;  // a neighbour whose depth differs by more than this × z is
                                       // across a depth edge and is not used for the normal

  template <class Visitor>
  void VisitFields(Visitor& v) {
    v("min_depth_m", min_depth_m, ParamRange{0.0, 20.0}, "nearer depth is dropped");
    v("max_depth_m", max_depth_m, ParamRange{0.01, 20.0}, "farther depth is dropped; far data is coarse (step ~ z²)");
    v("compute_normals", compute_normals, ParamRange{}, "estimate a normal per point from its pixel neighbours");
    v("normal_step_px", normal_step_px, ParamRange{1, 8}, "neighbour offset for normals: larger smooths noise, blurs edges");
    v("max_depth_jump_ratio", max_depth_jump_ratio, ParamRange{0.001, 1.0},
      "neighbours farther than this × z in depth are across an edge and not used for normals");
  }
};

struct UnprojectResult {
  PointCloud cloud_camera;         // camera frame, metres; pixel_index always set; colors when the frame has colour
  std::size_t n_pixels = 0;        // width × height
  std::size_t n_in_range = 0;      // valid depth within [min_depth_m, max_depth_m] (= cloud size)
  std::size_t n_fallback_normals = 0;  // points with too few valid neighbours: their normal faces the camera
};

// Unprojects every pixel with a depth in range. Normals (when compute_normals) are unit,
// oriented towards the camera: n · p < 0.
[[nodiscard]] UnprojectResult Unproject(const RgbdFrame& frame, const UnprojectParams& params = {});

// The same into `result`, reusing the capacity of its arrays. A frame loop that keeps one
// result avoids allocating (and page-faulting) ~8 MB of points and normals every frame.
void UnprojectInto(const RgbdFrame& frame, const UnprojectParams& params, UnprojectResult& result);

}  // namespace touchtrack
