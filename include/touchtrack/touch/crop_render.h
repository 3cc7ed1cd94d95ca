// A small z-buffer of the model's surface over one image rectangle (the object's crop), for
// the touch stage: the depth the camera would measure of the model alone at a pose. Triangles
// are rasterised at the pixel centres (pixel (x, y) samples the ray through (x, y), the
// convention of CameraIntrinsics) with perspective-correct depth; back faces too, as sim's
// renderer does. A model without faces is splatted from its points instead.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "touchtrack/core/camera_intrinsics.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/core/pose.h"

namespace touchtrack {

// Pixels x0 ≤ x < x0 + width, y0 ≤ y < y0 + height of the image.
struct CropRect {
  int x0 = 0;
  int y0 = 0;
  int width = 0;
  int height = 0;
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
  [[nodiscard]] bool Contains(int x, int y) const { return x >= x0 && y >= y0 && x < x0 + width && y < y0 + height; }
};

// The image rectangle of the model's box (model frame) at camera_T_model, grown by margin_m on
// every side of the box, clipped to the image; empty when the box is behind the camera or
// outside the image.
[[nodiscard]] CropRect ProjectBoxToCrop(const Eigen::Vector3f& box_min_model, const Eigen::Vector3f& box_max_model,
                                        float margin_m, const Pose& camera_T_model, const CameraIntrinsics& intrinsics);

// The rendered depth of one crop: depth_m[(y − y0) × width + (x − x0)], z of the nearest
// surface in metres, 0 where the model is not hit.
struct CropDepth {
  CropRect rect;
  std::vector<float> depth_m;
  [[nodiscard]] std::size_t Index(int x, int y) const {
    return static_cast<std::size_t>(y - rect.y0) * static_cast<std::size_t>(rect.width) +
           static_cast<std::size_t>(x - rect.x0);
  }
  [[nodiscard]] float At(int x, int y) const { return depth_m[Index(x, y)]; }
};

// Renders the mesh's triangles (near_m: nearer geometry is dropped) into `out` over `rect`,
// reusing its buffer. `scratch_camera` holds the vertices in the camera frame (reused too).
void RenderCropDepth(const Mesh& mesh, const Pose& camera_T_model, const CameraIntrinsics& intrinsics,
                     const CropRect& rect, float near_m, CropDepth& out, std::vector<Eigen::Vector3f>& scratch_camera);

// For point-only models: each point splatted as a square of splat_size_m (its side at the
// point's depth, at least one pixel), nearest wins.
void SplatCropDepth(const std::vector<Eigen::Vector3f>& points_model, const Pose& camera_T_model,
                    const CameraIntrinsics& intrinsics, const CropRect& rect, float splat_size_m, float near_m,
                    CropDepth& out);

}  // namespace touchtrack
