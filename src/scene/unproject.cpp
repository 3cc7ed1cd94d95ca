// Depth image → camera-frame points (thesis Appendix A: p = ((u - cx) z / fx, (v - cy) z / fy, z))
// with normals from the organised neighbourhood.
//
// Speed (≤ 2 ms for 640×480 with normals on one core) comes from working a row at a time
// in structure-of-arrays buffers that stay in L1, with loops GCC vectorises:
//  1. a counting pass sizes the output;
//  2. a ring of 2 × step + 1 rows of z in metres (0 = no measurement or out of range), each
//     with a border of zeros as wide as the normal step, so neighbours need no bounds check;
//  3. per row, a branch-free loop computes each pixel's point and normal (the cross product
//     of a horizontal and a vertical difference, central where both neighbours are usable,
//     one-sided where one is missing or across a depth edge), then Eigen's vectorised
//     rsqrt normalises the row;
//  4. the row's valid pixels are copied out run by run (interleaving SoA into the cloud's
//     arrays of Vector3f), which vectorises too, instead of pixel by pixel.
#include "touchtrack/scene/unproject.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

// The row loop is written without branches so that it vectorises: under the default
// -ftrapping-math GCC does not if-convert a select whose arms do floating-point arithmetic,
// so usability is a float mask in {0, 1} that multiplies the one-sided differences.

// 1 when the neighbour has depth and is not across a depth edge (|z_n - z| <= max_jump_m), else 0.
inline float UsableMask(float z_neighbour_m, float z_m, float max_jump_m) {
  return static_cast<float>(static_cast<int>(z_neighbour_m > 0.0F) &
                            static_cast<int>(std::abs(z_neighbour_m - z_m) <= max_jump_m));
}

// Added to |n|² so that its rsqrt is finite even for a (never seen) degenerate cross product.
constexpr float kTiny = 1e-30F;

// Logical or of two masks in {0, 1}.
inline float Either(float mask_a, float mask_b) { return mask_a + mask_b - mask_a * mask_b; }

// The one in-range test, shared by the counting and the main pass so that they agree:
// 1 when z is positive, finite and within [min_m, max_m] (never for a NaN z from a strange
// depth unit), else 0. Branch-free.
inline int InRange(float z_m, float min_m, float max_m) {
  return static_cast<int>(z_m > 0.0F) & static_cast<int>(z_m >= min_m) & static_cast<int>(z_m <= max_m) &
         static_cast<int>(z_m < std::numeric_limits<float>::infinity());
}

// z in metres when in range, else +0.
inline float InRangeDepthM(std::uint16_t raw, float unit_m, float min_m, float max_m) {
  const float z_m = static_cast<float>(raw) * unit_m;
  return InRange(z_m, min_m, max_m) != 0 ? z_m : 0.0F;
}

// z == 0 as one integer compare (z is never -0 or NaN here).
inline bool IsZero(float z) { return std::bit_cast<std::uint32_t>(z) == 0U; }

// The first x' >= x with z_row[x'] == 0 (or width): the end of a run of valid pixels. Runs
// are long (tens to hundreds of pixels), so on x86-64 four pixels are tested at once.
int EndOfRun(const float* z_row, int x, int width) {
#if defined(__SSE2__)
  const __m128 zero = _mm_setzero_ps();
  while (x + 4 <= width && _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(z_row + x), zero)) == 0) x += 4;
#endif
  while (x < width && !IsZero(z_row[x])) ++x;
  return x;
}

// Structure-of-arrays buffers for one row.
struct RowBuffers {
  explicit RowBuffers(int width) : storage(6 * static_cast<std::size_t>(width), 0.0F) {}
  [[nodiscard]] float* Get(int which, int width) {
    return storage.data() + static_cast<std::ptrdiff_t>(which) * static_cast<std::ptrdiff_t>(width);
  }
  std::vector<float> storage;
};

// Points and normals of one row. The normals come out unnormalised, oriented towards the
// camera, with |n|² in length_sq: (n_x, n_y, n_z) * rsqrt(length_sq) is the unit normal.
// Where there is no usable horizontal and vertical pair the normal is the fallback -ray
// (facing the camera). Returns how many valid pixels (z > 0) got the fallback.
int RowPointsAndNormals(const float* __restrict z_row, const float* __restrict z_row_up,
                        const float* __restrict z_row_down, const float* __restrict ray_x, int step, int width,
                        float ry, float ry_up, float ry_down, float ratio, float* __restrict p_x,
                        float* __restrict p_y, float* __restrict n_x, float* __restrict n_y, float* __restrict n_z,
                        float* __restrict length_sq) {
  int n_fallback = 0;
  for (int x = 0; x < width; ++x) {
    const float z = z_row[x];
    const float max_jump_m = ratio * z;
    const float z_right = z_row[x + step];
    const float z_left = z_row[x - step];
    const float z_down = z_row_down[x];
    const float z_up = z_row_up[x];
    const float right_ok = UsableMask(z_right, z, max_jump_m);
    const float left_ok = UsableMask(z_left, z, max_jump_m);
    const float down_ok = UsableMask(z_down, z, max_jump_m);
    const float up_ok = UsableMask(z_up, z, max_jump_m);
    const float rxc = ray_x[x];
    const float px = rxc * z;
    const float py = ry * z;
    // Horizontal difference h: P(right) - P(left), or one-sided against the centre. The
    // masked sum of the two one-sided differences is exactly that.
    const float hx = right_ok * (ray_x[x + step] * z_right - px) + left_ok * (px - ray_x[x - step] * z_left);
    const float hz = right_ok * (z_right - z) + left_ok * (z - z_left);
    const float hy = ry * hz;  // same row: y = ry × z
    // Vertical difference w: P(down) - P(up), or one-sided.
    const float wy = down_ok * (ry_down * z_down - py) + up_ok * (py - ry_up * z_up);
    const float wz = down_ok * (z_down - z) + up_ok * (z - z_up);
    const float wx = rxc * wz;  // same column: x = rx × z
    // n = h × w, oriented towards the camera: n · p < 0, and n · p has the sign of n · ray.
    const float nx = hy * wz - hz * wy;
    const float ny = hz * wx - hx * wz;
    const float nz = hx * wy - hy * wx;
    const float sign = -std::copysign(1.0F, nx * rxc + ny * ry + nz);
    const float have_pair = Either(right_ok, left_ok) * Either(down_ok, up_ok);
    // No usable pair: the fallback normal -ray. (With a pair, h and w are non-zero and not
    // parallel, as the five points are not collinear; kTiny only keeps rsqrt finite.)
    const float fallback = 1.0F - have_pair;
    const float l2 = nx * nx + ny * ny + nz * nz + kTiny;
    p_x[x] = px;
    p_y[x] = py;
    n_x[x] = have_pair * (sign * nx) - fallback * rxc;
    n_y[x] = have_pair * (sign * ny) - fallback * ry;
    n_z[x] = have_pair * (sign * nz) - fallback;
    length_sq[x] = have_pair * l2 + fallback * (rxc * rxc + ry * ry + 1.0F);
    n_fallback += static_cast<int>(fallback) & static_cast<int>(z > 0.0F);  // fallback is 0 or 1
  }
  return n_fallback;
}

void RowPoints(const float* __restrict z_row, const float* __restrict ray_x, int width, float ry,
               float* __restrict p_x, float* __restrict p_y) {
  for (int x = 0; x < width; ++x) {
    p_x[x] = ray_x[x] * z_row[x];
    p_y[x] = ry * z_row[x];
  }
}

// dst[3i + 0..2] = (a[i], b[i], c[i]) for i in [0, n): SoA row buffers into an array of
// Vector3f. GCC does not vectorise this interleaving with SSE2 alone (it wants SSSE3), so on
// x86-64 it is a 4×3 transpose by hand; elsewhere the plain loop.
void Interleave(const float* __restrict a, const float* __restrict b, const float* __restrict c, int n,
                float* __restrict dst) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= n; i += 4) {
    const __m128 va = _mm_loadu_ps(a + i);  // a0 a1 a2 a3
    const __m128 vb = _mm_loadu_ps(b + i);
    const __m128 vc = _mm_loadu_ps(c + i);
    const __m128 t1 = _mm_shuffle_ps(va, vb, _MM_SHUFFLE(2, 0, 2, 0));  // a0 a2 b0 b2
    const __m128 t2 = _mm_shuffle_ps(vb, vc, _MM_SHUFFLE(3, 1, 3, 1));  // b1 b3 c1 c3
    const __m128 t3 = _mm_shuffle_ps(vc, va, _MM_SHUFFLE(3, 1, 2, 0));  // c0 c2 a1 a3
    float* out = dst + 3 * i;
    _mm_storeu_ps(out, _mm_shuffle_ps(t1, t3, _MM_SHUFFLE(2, 0, 2, 0)));      // a0 b0 c0 a1
    _mm_storeu_ps(out + 4, _mm_shuffle_ps(t2, t1, _MM_SHUFFLE(3, 1, 2, 0)));  // b1 c1 a2 b2
    _mm_storeu_ps(out + 8, _mm_shuffle_ps(t3, t2, _MM_SHUFFLE(3, 1, 3, 1)));  // c2 a3 b3 c3
  }
#endif
  for (; i < n; ++i) {
    dst[3 * i] = a[i];
    dst[3 * i + 1] = b[i];
    dst[3 * i + 2] = c[i];
  }
}

}  // namespace

void UnprojectInto(const RgbdFrame& frame, const UnprojectParams& params, UnprojectResult& result) {
  const int width = frame.depth.width;
  const int height = frame.depth.height;
  const bool has_color = frame.HasColor();
  if (has_color && (frame.color.width != width || frame.color.height != height)) {
    throw Error("colour image is " + std::to_string(frame.color.width) + "x" + std::to_string(frame.color.height) +
                " but depth is " + std::to_string(width) + "x" + std::to_string(height) +
                "; expected colour registered to depth, of the same size");
  }
  const float unit_m = frame.depth_unit_m;
  const float min_m = params.min_depth_m;
  const float max_m = params.max_depth_m;
  const std::uint16_t* depth = frame.depth.pixels.data();

  result.n_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  result.n_fallback_normals = 0;
  std::size_t n_in_range = 0;
  for (int y = 0; y < height; ++y) {
    const std::uint16_t* depth_row = depth + static_cast<std::ptrdiff_t>(y) * width;
    int n_row = 0;  // an int per row so that the loop vectorises
    for (int x = 0; x < width; ++x) n_row += InRange(static_cast<float>(depth_row[x]) * unit_m, min_m, max_m);
    n_in_range += static_cast<std::size_t>(n_row);
  }
  result.n_in_range = n_in_range;

  PointCloud& cloud = result.cloud_camera;
  cloud.points.resize(n_in_range);
  cloud.pixel_index.resize(n_in_range);
  if (has_color) cloud.colors.resize(n_in_range);
  else cloud.colors.clear();
  if (params.compute_normals) cloud.normals.resize(n_in_range);
  else cloud.normals.clear();
  if (n_in_range == 0) return;

  const CameraIntrinsics& k = frame.intrinsics;
  const bool normals = params.compute_normals;
  const int step = normals ? std::max(params.normal_step_px, 1) : 0;
  const int padded_width = width + 2 * step;

  // Ray tables: x_camera = ray_x[u] * z for u in [-step, width + step); y_camera = RayY(v) * z.
  std::vector<float> ray_x_table(static_cast<std::size_t>(padded_width));
  for (int u = -step; u < width + step; ++u) {
    ray_x_table[static_cast<std::size_t>(u + step)] = (static_cast<float>(u) - k.cx_px) / k.fx_px;
  }
  const float* ray_x = ray_x_table.data() + step;
  const auto RayY = [&k](int v) { return (static_cast<float>(v) - k.cy_px) / k.fy_px; };

  // Ring of z rows: row r lives in slot r % n_slots; rows outside the image read the zero row.
  const int n_slots = 2 * step + 1;
  std::vector<float> ring(static_cast<std::size_t>(n_slots + 1) * static_cast<std::size_t>(padded_width), 0.0F);
  const auto Slot = [&](int row) -> float* {
    const int slot = row >= 0 && row < height ? row % n_slots : n_slots;  // n_slots = the zero row
    return ring.data() + static_cast<std::ptrdiff_t>(slot) * padded_width + step;
  };
  const auto FillRow = [&](int row) {
    if (row >= height) return;
    float* z_row = Slot(row);
    const std::uint16_t* depth_row = depth + static_cast<std::ptrdiff_t>(row) * width;
    for (int x = 0; x < width; ++x) z_row[x] = InRangeDepthM(depth_row[x], unit_m, min_m, max_m);
  };
  for (int row = 0; row < step; ++row) FillRow(row);

  RowBuffers buffers(width);
  float* p_x = buffers.Get(0, width);
  float* p_y = buffers.Get(1, width);
  float* n_x = buffers.Get(2, width);
  float* n_y = buffers.Get(3, width);
  float* n_z = buffers.Get(4, width);
  float* length_sq = buffers.Get(5, width);
  using RowArray = Eigen::Map<Eigen::ArrayXf>;

  // The cloud's Vector3f arrays as flat floats (Vector3f is three packed floats).
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  float* points_out = cloud.points.data()->data();
  float* normals_out = normals ? cloud.normals.data()->data() : nullptr;
  std::int32_t* index_out = cloud.pixel_index.data();
  Rgb8* colors_out = cloud.colors.data();
  const float ratio = params.max_depth_jump_ratio;
  std::size_t n_fallback = 0;
  std::size_t out = 0;

  for (int y = 0; y < height; ++y) {
    FillRow(y + step);
    const float* z_row = Slot(y);
    const float ry = RayY(y);
    if (normals) {
      n_fallback += static_cast<std::size_t>(RowPointsAndNormals(z_row, Slot(y - step), Slot(y + step), ray_x, step,
                                                                 width, ry, RayY(y - step), RayY(y + step), ratio,
                                                                 p_x, p_y, n_x, n_y, n_z, length_sq));
      // Eigen's array rsqrt is vectorised (a loop of std::sqrt is not, because of errno).
      RowArray(length_sq, width) = RowArray(length_sq, width).rsqrt();
      RowArray(n_x, width) *= RowArray(length_sq, width);
      RowArray(n_y, width) *= RowArray(length_sq, width);
      RowArray(n_z, width) *= RowArray(length_sq, width);
    } else {
      RowPoints(z_row, ray_x, width, ry, p_x, p_y);
    }

    const std::int32_t row_index = y * width;
    int x = 0;
    while (x < width) {
      while (x < width && IsZero(z_row[x])) ++x;
      const int run_begin = x;
      x = EndOfRun(z_row, x, width);
      const int n_run = x - run_begin;
      if (n_run == 0) continue;
      Interleave(p_x + run_begin, p_y + run_begin, z_row + run_begin, n_run, points_out + 3 * out);
      for (int i = 0; i < n_run; ++i) index_out[out + static_cast<std::size_t>(i)] = row_index + run_begin + i;
      if (has_color) {
        std::memcpy(colors_out + out, frame.color.pixels.data() + row_index + run_begin,
                    static_cast<std::size_t>(n_run) * sizeof(Rgb8));
      }
      if (normals) Interleave(n_x + run_begin, n_y + run_begin, n_z + run_begin, n_run, normals_out + 3 * out);
      out += static_cast<std::size_t>(n_run);
    }
  }
  result.n_fallback_normals = n_fallback;
}

UnprojectResult Unproject(const RgbdFrame& frame, const UnprojectParams& params) {
  UnprojectResult result;
  UnprojectInto(frame, params, result);
  return result;
}

}  // namespace touchtrack
