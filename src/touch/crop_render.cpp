#include "touchtrack/touch/crop_render.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace touchtrack {

CropRect ProjectBoxToCrop(const Eigen::Vector3f& box_min_model, const Eigen::Vector3f& box_max_model, float margin_m,
                          const Pose& camera_T_model, const CameraIntrinsics& intrinsics) {
  const Eigen::Vector3f lo = box_min_model - Eigen::Vector3f::Constant(margin_m);
  const Eigen::Vector3f hi = box_max_model + Eigen::Vector3f::Constant(margin_m);
  float u_min = 1e9F;
  float v_min = 1e9F;
  float u_max = -1e9F;
  float v_max = -1e9F;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p_model((corner & 1) != 0 ? hi.x() : lo.x(), (corner & 2) != 0 ? hi.y() : lo.y(),
                                  (corner & 4) != 0 ? hi.z() : lo.z());
    const Eigen::Vector3f p_camera = camera_T_model * p_model;
    if (p_camera.z() <= 0.01F) return {};
    const Eigen::Vector2f uv = intrinsics.Project(p_camera);
    u_min = std::min(u_min, uv.x());
    v_min = std::min(v_min, uv.y());
    u_max = std::max(u_max, uv.x());
    v_max = std::max(v_max, uv.y());
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(u_min)));
  const int y0 = std::max(0, static_cast<int>(std::floor(v_min)));
  const int x1 = std::min(intrinsics.width_px - 1, static_cast<int>(std::ceil(u_max)));
  const int y1 = std::min(intrinsics.height_px - 1, static_cast<int>(std::ceil(v_max)));
  if (x1 < x0 || y1 < y0) return {};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

namespace {

void ResetCrop(const CropRect& rect, CropDepth& out) {
  out.rect = rect;
  out.depth_m.assign(static_cast<std::size_t>(std::max(0, rect.width)) * static_cast<std::size_t>(std::max(0, rect.height)),
                     0.0F);
}

struct ScreenVertex {
  float u = 0.0F;
  float v = 0.0F;
  float inv_z = 0.0F;
};

// One triangle into the crop: barycentrics in the image, 1/z interpolated linearly (the
// perspective-correct depth), nearest wins.
void RasteriseTriangle(const std::array<ScreenVertex, 3>& s, CropDepth& out) {
  const CropRect& r = out.rect;
  const float area = (s[1].u - s[0].u) * (s[2].v - s[0].v) - (s[2].u - s[0].u) * (s[1].v - s[0].v);
  if (std::abs(area) < 1e-12F) return;
  const float inv_area = 1.0F / area;
  const int x_begin = std::max(r.x0, static_cast<int>(std::ceil(std::min({s[0].u, s[1].u, s[2].u}))));
  const int x_end = std::min(r.x0 + r.width - 1, static_cast<int>(std::floor(std::max({s[0].u, s[1].u, s[2].u}))));
  const int y_begin = std::max(r.y0, static_cast<int>(std::ceil(std::min({s[0].v, s[1].v, s[2].v}))));
  const int y_end = std::min(r.y0 + r.height - 1, static_cast<int>(std::floor(std::max({s[0].v, s[1].v, s[2].v}))));
  for (int y = y_begin; y <= y_end; ++y) {
    const auto yf = static_cast<float>(y);
    for (int x = x_begin; x <= x_end; ++x) {
      const auto xf = static_cast<float>(x);
      const float w0 = ((s[1].u - xf) * (s[2].v - yf) - (s[2].u - xf) * (s[1].v - yf)) * inv_area;
      const float w1 = ((s[2].u - xf) * (s[0].v - yf) - (s[0].u - xf) * (s[2].v - yf)) * inv_area;
      const float w2 = 1.0F - w0 - w1;
      constexpr float kEps = -1e-5F;
      if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
      const float inv_z = w0 * s[0].inv_z + w1 * s[1].inv_z + w2 * s[2].inv_z;
      if (inv_z <= 0.0F) continue;
      const float z = 1.0F / inv_z;
      float& d = out.depth_m[out.Index(x, y)];
      if (d == 0.0F || z < d) d = z;
    }
  }
}

}  // namespace

void RenderCropDepth(const Mesh& mesh, const Pose& camera_T_model, const CameraIntrinsics& intrinsics,
                     const CropRect& rect, float near_m, CropDepth& out, std::vector<Eigen::Vector3f>& scratch_camera) {
  ResetCrop(rect, out);
  if (rect.empty()) return;
  scratch_camera.resize(mesh.vertices.size());
  const Eigen::Matrix3f rotation = camera_T_model.linear();
  const Eigen::Vector3f translation = camera_T_model.translation();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) scratch_camera[i] = rotation * mesh.vertices[i] + translation;
  const auto x_lo = static_cast<float>(rect.x0) - 1.0F;
  const auto x_hi = static_cast<float>(rect.x0 + rect.width);
  const auto y_lo = static_cast<float>(rect.y0) - 1.0F;
  const auto y_hi = static_cast<float>(rect.y0 + rect.height);
  for (const Eigen::Vector3i& face : mesh.faces) {
    std::array<ScreenVertex, 3> s;
    bool usable = true;
    bool left = true;
    bool right = true;
    bool above = true;
    bool below = true;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = scratch_camera[static_cast<std::size_t>(face[k])];
      if (p.z() <= near_m) {
        usable = false;
        break;
      }
      const float inv_z = 1.0F / p.z();
      auto& sv = s[static_cast<std::size_t>(k)];
      sv = {intrinsics.fx_px * p.x() * inv_z + intrinsics.cx_px, intrinsics.fy_px * p.y() * inv_z + intrinsics.cy_px,
            inv_z};
      left = left && sv.u < x_lo;
      right = right && sv.u > x_hi;
      above = above && sv.v < y_lo;
      below = below && sv.v > y_hi;
    }
    if (!usable || left || right || above || below) continue;
    RasteriseTriangle(s, out);
  }
}

void SplatCropDepth(const std::vector<Eigen::Vector3f>& points_model, const Pose& camera_T_model,
                    const CameraIntrinsics& intrinsics, const CropRect& rect, float splat_size_m, float near_m,
                    CropDepth& out) {
  ResetCrop(rect, out);
  if (rect.empty()) return;
  for (const Eigen::Vector3f& p_model : points_model) {
    const Eigen::Vector3f p = camera_T_model * p_model;
    if (p.z() <= near_m) continue;
    const Eigen::Vector2f uv = intrinsics.Project(p);
    const float half_px = std::max(0.5F, 0.5F * splat_size_m * intrinsics.fx_px / p.z());
    const int x_begin = std::max(rect.x0, static_cast<int>(std::ceil(uv.x() - half_px)));
    const int x_end = std::min(rect.x0 + rect.width - 1, static_cast<int>(std::floor(uv.x() + half_px)));
    const int y_begin = std::max(rect.y0, static_cast<int>(std::ceil(uv.y() - half_px)));
    const int y_end = std::min(rect.y0 + rect.height - 1, static_cast<int>(std::floor(uv.y() + half_px)));
    for (int y = y_begin; y <= y_end; ++y) {
      for (int x = x_begin; x <= x_end; ++x) {
        float& d = out.depth_m[out.Index(x, y)];
        if (d == 0.0F || p.z() < d) d = p.z();
      }
    }
  }
}

}  // namespace touchtrack
