// Depth image → camera-frame points (thesis Appendix A: p = ((u - cx) z / fx, (v - cy) z / fy, z))
// with normals from the organised neighbourhood.
//
// Two passes over the image. The first converts raw depth to an organised float z buffer in
// metres (0 = no measurement or out of range) with a border of zeros as wide as the normal
// step, so neighbours never need a bounds check. The second emits each valid pixel's point
// and, from the z buffer and per-column/per-row ray tables, its normal: the cross product of
// a horizontal and a vertical central difference, falling back to a one-sided difference
// where one neighbour is missing or across a depth edge.
#include "touchtrack/scene/unproject.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// A neighbour is usable when it has depth and is not across a depth edge.
inline bool Usable(float z_neighbour_m, float z_m, float max_jump_m) {
  return z_neighbour_m > 0.0F && std::abs(z_neighbour_m - z_m) <= max_jump_m;
}

}  // namespace

UnprojectResult Unproject(const RgbdFrame& frame, const UnprojectParams& params) {
  const int width = frame.depth.width;
  const int height = frame.depth.height;
  const bool has_color = frame.HasColor();
  if (has_color && (frame.color.width != width || frame.color.height != height)) {
    throw Error("colour image is " + std::to_string(frame.color.width) + "x" + std::to_string(frame.color.height) +
                " but depth is " + std::to_string(width) + "x" + std::to_string(height) +
                "; expected colour registered to depth, of the same size");
  }

  UnprojectResult result;
  result.n_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (result.n_pixels == 0) return result;

  const CameraIntrinsics& k = frame.intrinsics;
  const int step = params.compute_normals ? std::max(params.normal_step_px, 1) : 0;
  const int padded_width = width + 2 * step;
  const int padded_height = height + 2 * step;

  // Ray tables: x_camera = ray_x[u] * z, y_camera = ray_y[v] * z. Indexed with the border
  // offset so that neighbour lookups at u ± step stay inside (the border has z = 0 anyway).
  std::vector<float> ray_x(static_cast<std::size_t>(padded_width));
  std::vector<float> ray_y(static_cast<std::size_t>(padded_height));
  for (int u = -step; u < width + step; ++u) {
    ray_x[static_cast<std::size_t>(u + step)] = (static_cast<float>(u) - k.cx_px) / k.fx_px;
  }
  for (int v = -step; v < height + step; ++v) {
    ray_y[static_cast<std::size_t>(v + step)] = (static_cast<float>(v) - k.cy_px) / k.fy_px;
  }

  // Pass 1: organised z buffer in metres, 0 where invalid or out of range.
  std::vector<float> z_buffer(static_cast<std::size_t>(padded_width) * static_cast<std::size_t>(padded_height), 0.0F);
  const float unit_m = frame.depth_unit_m;
  const float min_m = params.min_depth_m;
  const float max_m = params.max_depth_m;
  std::size_t n_in_range = 0;
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* depth_row = frame.depth.pixels.data() + static_cast<std::ptrdiff_t>(y) * width;
    float* z_row = z_buffer.data() + static_cast<std::ptrdiff_t>(y + step) * padded_width + step;
    std::size_t n_row = 0;
    for (int x = 0; x < width; ++x) {
      const float z_m = static_cast<float>(depth_row[x]) * unit_m;
      const bool in_range = depth_row[x] != 0 && z_m >= min_m && z_m <= max_m;
      z_row[x] = in_range ? z_m : 0.0F;
      n_row += in_range ? 1U : 0U;
    }
    n_in_range += n_row;
  }
  result.n_in_range = n_in_range;

  PointCloud& cloud = result.cloud_camera;
  cloud.points.resize(n_in_range);
  cloud.pixel_index.resize(n_in_range);
  if (has_color) cloud.colors.resize(n_in_range);
  if (params.compute_normals) cloud.normals.resize(n_in_range);
  if (n_in_range == 0) return result;

  Eigen::Vector3f* points_out = cloud.points.data();
  std::int32_t* index_out = cloud.pixel_index.data();
  Eigen::Vector3f* normals_out = cloud.normals.data();
  Rgb8* colors_out = cloud.colors.data();
  const float ratio = params.max_depth_jump_ratio;
  const std::ptrdiff_t row_step = static_cast<std::ptrdiff_t>(step) * padded_width;
  std::size_t n_fallback = 0;
  std::size_t out = 0;

  // Pass 2: points, colours and normals of the valid pixels, in pixel order.
  for (int y = 0; y < height; ++y) {
    const float* z_row = z_buffer.data() + static_cast<std::ptrdiff_t>(y + step) * padded_width + step;
    const float* rx = ray_x.data() + step;  // rx[x] = ray of column x; rx[x ± step] valid
    const float ry = ray_y[static_cast<std::size_t>(y + step)];
    const float ry_up = ray_y[static_cast<std::size_t>(y)];
    const float ry_down = ray_y[static_cast<std::size_t>(y + 2 * step)];
    const Rgb8* color_row = has_color ? frame.color.pixels.data() + static_cast<std::ptrdiff_t>(y) * width : nullptr;
    const std::int32_t row_index = y * width;
    for (int x = 0; x < width; ++x) {
      const float z = z_row[x];
      if (z == 0.0F) continue;
      const float rxc = rx[x];
      points_out[out] = Eigen::Vector3f(rxc * z, ry * z, z);
      index_out[out] = row_index + x;
      if (has_color) colors_out[out] = color_row[x];
      if (step > 0) {
        const float max_jump_m = ratio * z;
        const float z_right = z_row[x + step];
        const float z_left = z_row[x - step];
        const float z_down = z_row[x + row_step];
        const float z_up = z_row[x - row_step];
        const bool right_ok = Usable(z_right, z, max_jump_m);
        const bool left_ok = Usable(z_left, z, max_jump_m);
        const bool down_ok = Usable(z_down, z, max_jump_m);
        const bool up_ok = Usable(z_up, z, max_jump_m);
        if ((right_ok || left_ok) && (down_ok || up_ok)) {
          // Horizontal difference P(a) - P(b), with a = right or centre, b = left or centre.
          const float za = right_ok ? z_right : z;
          const float rxa = right_ok ? rx[x + step] : rxc;
          const float zb = left_ok ? z_left : z;
          const float rxb = left_ok ? rx[x - step] : rxc;
          const float hx = rxa * za - rxb * zb;
          const float hz = za - zb;
          const float hy = ry * hz;
          // Vertical difference P(c) - P(d), with c = down or centre, d = up or centre.
          const float zc = down_ok ? z_down : z;
          const float ryc = down_ok ? ry_down : ry;
          const float zd = up_ok ? z_up : z;
          const float ryd = up_ok ? ry_up : ry;
          const float vz = zc - zd;
          const float vx = rxc * vz;
          const float vy = ryc * zc - ryd * zd;
          // n = h × v.
          const float nx = hy * vz - hz * vy;
          const float ny = hz * vx - hx * vz;
          const float nz = hx * vy - hy * vx;
          const float length_sq = nx * nx + ny * ny + nz * nz;
          if (length_sq > 0.0F) {
            // Orient towards the camera: n · p < 0, and n · p has the sign of n · ray.
            const float facing = nx * rxc + ny * ry + nz;
            const float scale = (facing > 0.0F ? -1.0F : 1.0F) / std::sqrt(length_sq);
            normals_out[out] = Eigen::Vector3f(nx * scale, ny * scale, nz * scale);
            ++out;
            continue;
          }
        }
        // No usable pair of differences: face the camera.
        const float inverse_length = 1.0F / std::sqrt(rxc * rxc + ry * ry + 1.0F);
        normals_out[out] = Eigen::Vector3f(-rxc * inverse_length, -ry * inverse_length, -inverse_length);
        ++n_fallback;
      }
      ++out;
    }
  }
  result.n_fallback_normals = n_fallback;
  return result;
}

}  // namespace touchtrack
