// The Kinect v1 sensor model (ALGORITHMS.md §1). Effects are applied in this order, each
// only when its flag is on:
//   1. boundary bleeding   (deterministic: a square-window min filter across depth jumps)
//   2. lateral noise       (each pixel reports a neighbour displaced by round(N(0, σ)) px)
//   3. grazing dropout     (by the pixel's own ideal normal; pixels without one are kept)
//   4. IR shadow           (the projector view must see the point)
//   5. axial noise         (z += N(0, a + b (z − z0)²))
//   6. disparity quantisation
//   7. range limits, then uint16 in depth_unit_m
// then colour: gain g(frame) (lighting_change) and N(0, color_sigma) per channel.
//
// Randomness. Each pixel i of frame f draws one 64-bit random, the i-th output of a
// counter-based generator keyed on (seed, f) (PixelRandom): no state carries from pixel to
// pixel, so a pixel's draws depend on nothing but (seed, f, i), not on which pixels have
// depth, on what was simulated before, or on the order or thread rows are processed in.
// Each effect reads its own bits of it, so turning one effect on or off does not change
// another's draws:
//   bits  0–11  lateral dx bin      bits 24–35  axial bin        bits 48–63  position in
//   bits 12–23  lateral dy bin      bits 36–47  colour bin                   the axial bin
// Normals come from tables of the inverse normal CDF at 4096 equal-probability bins. Axial
// noise: linearly interpolated inside a bin by 16 bits of position, with exact sampling
// (Marsaglia's tail method, from a second stream keyed on the pixel) in the two outer
// bins: every bin has its exact probability 1/4096, the shape inside a bin is uniform
// instead of Gaussian (a relative variance error below 1e-4). Lateral offsets and colour
// noise are integers anyway: each bin holds round(σ Φ⁻¹(bin midpoint)). The colour table
// holds a triple per bin, one value per channel, each channel's column a fixed permutation
// of the bins: each channel has the exact binned distribution, the channels' correlation
// is below 0.005, and a pixel's three channels cost one lookup.
//
// Speed. The work is done a row at a time in short loops over row buffers, so that only
// the views and the frame go through memory: the pixel randoms, their table lookups and
// the lateral gather are one scalar loop (DrawRow); bleeding, grazing, the shadow's
// projection, axial noise, quantisation, range, the conversion to uint16 and colour are
// branch-free loops the compiler vectorises (twice: SSE2 and AVX2, see below); the IR
// shadow compares with a 3×3 max filter of the projector's depth, so each pixel needs one
// lookup instead of up to nine.
#include "touchtrack/sim/kinect_sensor.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/core/split_mix.h"
#include "sim/row_loops.h"

namespace touchtrack {
namespace {

constexpr std::size_t kTableSize = 4096;  // equal-probability bins of N(0, 1): 12 bits of a random each
constexpr float kFar = std::numeric_limits<float>::infinity();

// The pixel random's bit fields (see the top of the file).
constexpr unsigned kLateralXShift = 0;
constexpr unsigned kLateralYShift = 12;
constexpr unsigned kAxialShift = 24;
constexpr unsigned kColorShift = 36;
constexpr unsigned kAxialPositionShift = 48;  // the top 16 bits
constexpr std::uint64_t kBinMask = kTableSize - 1U;

// Rounds half up; inline, unlike std::lround (a libm call without SSE4.1). For a
// non-negative float the double sum is exact, so this equals std::lround.
inline std::int64_t RoundNonNegative(float value) { return static_cast<std::int64_t>(static_cast<double>(value) + 0.5); }

using sim_detail::Select;

// c ? 0 : v, one bitwise operation.
inline float ZeroIf(bool c, float v) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(v) & (static_cast<std::uint32_t>(c) - 1U));
}

// round(v) with ties to even, for |v| < 2^22: adding and subtracting 1.5 × 2^23.
inline float RoundNearest(float v) { return (v + 12582912.0F) - 12582912.0F; }

// round(v) with halves rounded up, for 0 ≤ v < 2^22, branch-free and vectorisable: adding
// and subtracting 1.5 × 2^23 rounds to the nearest integer with ties to even, and the
// (exact) remainder tells a tie rounded down.
inline float RoundHalfUp(float v) {
  const float nearest = RoundNearest(v);
  return nearest + Select(v - nearest == 0.5F, 1.0F, 0.0F);
}


// Streams of one frame.
enum class Stream : std::uint64_t { kPixel = 1, kAxialTail = 3, kLighting = 5 };

std::uint64_t StreamKey(std::uint64_t seed, std::int64_t frame_index, Stream stream) {
  return Mix64(Mix64(seed ^ 0x5EED5EED5EED5EEDULL) ^
               Mix64(static_cast<std::uint64_t>(frame_index) * kSplitMixGamma + static_cast<std::uint64_t>(stream)));
}


// The pixel randoms: wyrand (Wang Yi's 64-bit generator, a 64 × 64 → 128-bit multiply per
// output), counter-based like SplitMix64: the i-th output of the stream keyed k is
// PixelRandom(k + (i + 1) γ). One multiply instead of SplitMix64's two.
__extension__ using Uint128 = unsigned __int128;
constexpr std::uint64_t kPixelGamma = 0xA0761D6478BD642FULL;
inline std::uint64_t PixelRandom(std::uint64_t state) {
  const Uint128 product = static_cast<Uint128>(state) * static_cast<Uint128>(state ^ 0xE7037ED1A0B428DBULL);
  return static_cast<std::uint64_t>(product >> 64U) ^ static_cast<std::uint64_t>(product);
}

// Acklam's rational approximation of the inverse standard normal CDF (relative error
// 1.2e-9), refined by one Halley step on erfc.
double InverseNormalCdf(double p) {
  constexpr std::array<double, 6> a{-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                    1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr std::array<double, 5> b{-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                    6.680131188771972e+01,  -1.328068155288572e+01};
  constexpr std::array<double, 6> c{-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                    -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr std::array<double, 4> d{7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                    3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x = 0.0;
  if (p < kLow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

// The axial noise's table, from the edges e_b = Φ⁻¹(b / 4096) of 4096 equal-probability
// bins: a draw in bin b at 16-bit position f is e_b + (e_{b+1} − e_b) (f + 0.5) / 65536,
// i.e. line[b][0] + line[b][1] t with t = 1 + f / 65536. The two outer bins are sampled
// exactly from the tails beyond Φ⁻¹(1 − 1/4096) (NormalTail).
struct AxialTable {
  std::array<std::array<float, 2>, kTableSize> line{};
  float tail_start = 0.0F;
};

const AxialTable& Axial() {
  static const AxialTable table = [] {
    AxialTable t;
    std::array<double, kTableSize + 1> edge{};
    for (std::size_t b = 1; b < kTableSize; ++b) {
      edge[b] = InverseNormalCdf(static_cast<double>(b) / static_cast<double>(kTableSize));
    }
    for (std::size_t b = 1; b + 1 < kTableSize; ++b) {
      const double width = edge[b + 1] - edge[b];
      t.line[b][0] = static_cast<float>(edge[b] - width * (1.0 - 0.5 / 65536.0));
      t.line[b][1] = static_cast<float>(width);
    }
    t.tail_start = static_cast<float>(edge[kTableSize - 1]);
    return t;
  }();
  return table;
}

// A standard normal draw conditioned on exceeding r (Marsaglia 1964), from its own stream.
float NormalTail(float r_start, std::uint64_t key) {
  SplitMix64 rng(key);
  const double r = r_start;
  double x = 0.0;
  double y = 0.0;
  do {
    x = -std::log(rng.OpenUnit()) / r;
    y = -std::log(rng.OpenUnit());
  } while (2.0 * y < x * x);
  return static_cast<float>(r + x);
}

// bins[b] = round(σ Φ⁻¹((b + 0.5) / n)), halves up, clamped to ±127: walks the bins in
// order against the probabilities Φ((k + 0.5) / σ) at which the rounded value steps.
void RoundedNormalBins(float sigma, std::size_t n_bins, std::vector<std::int8_t>& bins) {
  bins.assign(n_bins, 0);
  if (!(sigma > 0.0F)) return;
  const auto step_probability = [sigma](int k) {  // P(σ N < k + 0.5)
    return 0.5 * std::erfc(-(static_cast<double>(k) + 0.5) / (static_cast<double>(sigma) * std::numbers::sqrt2));
  };
  int k = -127;
  double next_step = step_probability(k);
  for (std::size_t b = 0; b < n_bins; ++b) {
    const double p = (static_cast<double>(b) + 0.5) / static_cast<double>(n_bins);
    while (k < 127 && p >= next_step) {
      ++k;
      next_step = step_probability(k);
    }
    bins[b] = static_cast<std::int8_t>(k);
  }
}

// round(N(0, σ)) lateral offsets per 12-bit bin; `reach` is the largest |offset|.
struct LateralTable {
  float sigma_px = -1.0F;
  std::vector<std::int8_t> bins;
  int reach_px = 0;
};

const LateralTable& Lateral(float sigma_px) {
  thread_local LateralTable table;
  if (table.sigma_px != sigma_px) {
    RoundedNormalBins(sigma_px, kTableSize, table.bins);
    table.reach_px = 0;
    for (const std::int8_t offset : table.bins) table.reach_px = std::max(table.reach_px, std::abs(static_cast<int>(offset)));
    table.sigma_px = sigma_px;
  }
  return table;
}

// The colour noise: per 12-bit bin, three int8 values (r, g, b) in the low three bytes,
// each channel's column a fixed permutation of round(σ N) over the bins. The permutations
// come from a fixed generator (the table is a function of σ alone; the seed picks the
// bins), retried until the channels' correlations over the table are below 0.005.
struct ColorNoiseTable {
  float sigma = -1.0F;
  std::vector<std::uint32_t> triples;
};

const ColorNoiseTable& ColorNoise(float sigma) {
  thread_local ColorNoiseTable table;
  if (table.sigma == sigma) return table;
  std::vector<std::int8_t> bins;
  RoundedNormalBins(sigma, kTableSize, bins);
  double mean = 0.0;
  double variance = 0.0;
  for (const std::int8_t v : bins) mean += v;
  mean /= static_cast<double>(kTableSize);
  for (const std::int8_t v : bins) variance += (v - mean) * (v - mean);
  std::array<std::vector<std::uint32_t>, 3> order;
  SplitMix64 rng(0xC0105EEDULL);
  const auto shuffle = [&](std::vector<std::uint32_t>& o) {
    o.resize(kTableSize);
    for (std::size_t b = 0; b < kTableSize; ++b) o[b] = static_cast<std::uint32_t>(b);
    for (std::size_t b = kTableSize - 1; b > 0; --b) std::swap(o[b], o[static_cast<std::size_t>(rng.Next() % (b + 1))]);
  };
  const auto correlation = [&](const std::vector<std::uint32_t>& p, const std::vector<std::uint32_t>& q) {
    if (!(variance > 0.0)) return 0.0;
    double sum = 0.0;
    for (std::size_t b = 0; b < kTableSize; ++b) sum += (bins[p[b]] - mean) * (bins[q[b]] - mean);
    return sum / variance;
  };
  shuffle(order[0]);
  for (int attempt = 0; attempt < 256; ++attempt) {
    shuffle(order[1]);
    if (std::abs(correlation(order[0], order[1])) < 0.005) break;
  }
  for (int attempt = 0; attempt < 256; ++attempt) {
    shuffle(order[2]);
    if (std::abs(correlation(order[0], order[2])) < 0.005 && std::abs(correlation(order[1], order[2])) < 0.005) break;
  }
  table.triples.assign(kTableSize, 0U);
  for (unsigned channel = 0; channel < 3; ++channel) {
    for (std::size_t b = 0; b < kTableSize; ++b) {
      const auto value = static_cast<std::uint8_t>(bins[order[channel][b]]);
      table.triples[b] |= static_cast<std::uint32_t>(value) << (8U * channel);
    }
  }
  table.sigma = sigma;
  return table;
}

std::string SizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

void CheckViews(const RenderedView& camera_view, const RenderedView* projector_view,
                const CameraIntrinsics& intrinsics, const KinectSensorParams& params) {
  const std::string stage(KinectSensorParams::kStage);
  const std::size_t n_pixels = static_cast<std::size_t>(std::max(camera_view.width_px, 0)) *
                               static_cast<std::size_t>(std::max(camera_view.height_px, 0));
  if (camera_view.width_px != intrinsics.width_px || camera_view.height_px != intrinsics.height_px) {
    std::string message = stage;
    message += ": camera view is ";
    message += SizeText(camera_view.width_px, camera_view.height_px);
    message += " but the intrinsics are ";
    message += SizeText(intrinsics.width_px, intrinsics.height_px);
    message += "; expected the same size";
    throw Error(message);
  }
  if (camera_view.depth_m.size() != n_pixels) {
    throw Error(stage + ": camera view depth_m has " + std::to_string(camera_view.depth_m.size()) +
                " values; expected width x height = " + std::to_string(n_pixels));
  }
  if (params.grazing_dropout && camera_view.normals_camera.size() != n_pixels) {
    throw Error(stage + ".grazing_dropout: camera view normals_camera has " +
                std::to_string(camera_view.normals_camera.size()) + " values; expected width x height = " +
                std::to_string(n_pixels));
  }
  if (!camera_view.color.empty() &&
      (camera_view.color.width != camera_view.width_px || camera_view.color.height != camera_view.height_px)) {
    throw Error(stage + ": camera view colour is " + SizeText(camera_view.color.width, camera_view.color.height) +
                "; expected empty or " + SizeText(camera_view.width_px, camera_view.height_px));
  }
  if (!params.ir_shadow) return;
  if (projector_view == nullptr) {
    throw Error(stage +
                ".ir_shadow: is on but no projector view was given; expected a RenderedView from "
                "ProjectorFromCamera(params), or ir_shadow = false");
  }
  if (projector_view->width_px != camera_view.width_px || projector_view->height_px != camera_view.height_px ||
      projector_view->depth_m.size() != n_pixels) {
    std::string message = stage;
    message += ".ir_shadow: projector view is ";
    message += SizeText(projector_view->width_px, projector_view->height_px);
    message += " with ";
    message += std::to_string(projector_view->depth_m.size());
    message += " depths; expected the camera view's ";
    message += SizeText(camera_view.width_px, camera_view.height_px);
    throw Error(message);
  }
}

inline float Min(float a, float b) { return b < a ? b : a; }
inline float Max(float a, float b) { return a < b ? b : a; }

// Boundary bleeding, a row at a time: a pixel takes the nearest depth within the (2r+1)²
// window around it when that is more than `min_jump_m` nearer than its own (no depth counts
// as infinitely far, so the foreground bleeds into empty pixels too). Separable: the minima
// over each row's windows (RowMinima), then over 2r + 1 of those rows (BleedRow).
TOUCHTRACK_ROW_CLONES
void RowMinima(const float* __restrict depth_m, int width, int radius_px, float* __restrict far_row,
               float* __restrict out) {
  // First the row with "nothing" as infinitely far, then the window minima: interior pixels
  // over the full window (a vectorisable loop per offset), the ends clamped.
  for (int x = 0; x < width; ++x) {
    far_row[x] = Select(depth_m[x] > 0.0F, depth_m[x], kFar);
    out[x] = far_row[x];
  }
  const int x_begin = std::min(radius_px, width);
  const int x_end = std::max(x_begin, width - radius_px);
  for (int k = 1; k <= radius_px; ++k) {
    for (int x = x_begin; x < x_end; ++x) out[x] = Min(out[x], Min(far_row[x - k], far_row[x + k]));
  }
  const auto clamped = [&](int x) {
    float m = kFar;
    for (int xx = std::max(0, x - radius_px); xx <= std::min(width - 1, x + radius_px); ++xx) m = Min(m, far_row[xx]);
    out[x] = m;
  };
  for (int x = 0; x < x_begin; ++x) clamped(x);
  for (int x = x_end; x < width; ++x) clamped(x);
}

// The bled row from its own depth and the row minima of the rows [y0, y1] of its window,
// row k of them at minima + (k mod n_ring) × width.
TOUCHTRACK_ROW_CLONES
void BleedRow(const float* minima, int n_ring, int y0, int y1, const float* __restrict depth_m, int width,
              float min_jump_m, float* __restrict out) {
  const auto w = static_cast<std::size_t>(width);
  const auto row = [&](int k) { return minima + static_cast<std::size_t>(k % n_ring) * w; };
  // Two rows per pass (one loop that vectorises, where GCC would jam two of its own scalar).
  int k = y0 + 1;
  const float* __restrict const first = row(y0);
  if (k <= y1) {
    const float* __restrict const second = row(k);
    for (std::size_t x = 0; x < w; ++x) out[x] = Min(first[x], second[x]);
    ++k;
  } else {
    for (std::size_t x = 0; x < w; ++x) out[x] = first[x];
  }
  for (; k + 1 <= y1; k += 2) {
    const float* __restrict const a = row(k);
    const float* __restrict const b = row(k + 1);
    for (std::size_t x = 0; x < w; ++x) out[x] = Min(out[x], Min(a[x], b[x]));
  }
  if (k <= y1) {
    const float* __restrict const a = row(k);
    for (std::size_t x = 0; x < w; ++x) out[x] = Min(out[x], a[x]);
  }
  for (std::size_t x = 0; x < w; ++x) {
    const float z = depth_m[x];
    const float nearest = out[x];
    const bool bleeds = Select(z > 0.0F, z - min_jump_m, kFar) > nearest;
    out[x] = Select(bleeds, nearest, z);
  }
}

// The IR shadow's test, a row at a time: at each projector pixel the largest of its 3×3
// neighbourhood (clipped to the image) of the projector's depth, "nothing" counting as
// infinitely far. A point is lit when this is no nearer than the point by more than the
// tolerance: some pixel of the window shows nothing or a surface no nearer. (Accepting any
// of the 3×3 avoids speckle where the projected point falls between projector pixels on a
// slanted surface or at a silhouette, at the cost of shadows 1 px narrower on each side.)
TOUCHTRACK_ROW_CLONES
void WindowRowMaxima(const float* __restrict depth_m, int width, float* __restrict out) {
  const auto far = [depth_m](int x) { return Select(depth_m[x] > 0.0F, depth_m[x], kFar); };
  for (int x = 1; x + 1 < width; ++x) out[x] = Max(far(x), Max(far(x - 1), far(x + 1)));
  out[0] = width > 1 ? Max(far(0), far(1)) : far(0);
  if (width > 1) out[width - 1] = Max(far(width - 1), far(width - 2));
}

// What a row's scalar pass reads and writes (DrawRow).
struct DrawInputs {
  std::uint64_t pixel_key = 0;            // the pixel randoms' stream
  std::uint64_t tail_key = 0;             // the axial tails' streams
  const float* source_row = nullptr;      // depth at (0, y); valid to ± the lateral reach in x and y
  const std::int32_t* lateral_x = nullptr;  // per 12-bit bin: column offset
  const std::int32_t* lateral_y = nullptr;  // per 12-bit bin: row offset × the source's stride
  const std::array<float, 2>* axial = nullptr;  // AxialTable::line
  float tail_start = 0.0F;
  const std::uint32_t* color = nullptr;   // per 12-bit bin: colour noise triple
  float* z = nullptr;                     // out: the (lateral neighbour's) depth
  float* draw = nullptr;                  // out: axial N(0, 1)
  std::uint8_t* noise = nullptr;          // out: colour noise, 3 bytes per pixel (+1 spare)
};

// The scalar part of a row: each pixel's random, then what each effect looks up with it
// (table lookups and the lateral gather do not vectorise without gathers). One
// instantiation per combination of effects, so the loop carries no flags.
template <bool kLateral, bool kAxial, bool kColor>
void DrawRow(const DrawInputs& in, std::size_t row_start, std::size_t width) {
  // Everything in locals: the byte stores of the colour noise could alias `in`.
  const float* __restrict const source_row = in.source_row;
  const std::int32_t* __restrict const lateral_x = in.lateral_x;
  const std::int32_t* __restrict const lateral_y = in.lateral_y;
  const std::array<float, 2>* __restrict const axial = in.axial;
  const std::uint32_t* __restrict const color = in.color;
  const std::uint64_t tail_key = in.tail_key;
  const float tail_start = in.tail_start;
  float* __restrict const z = in.z;
  float* __restrict const draw = in.draw;
  std::uint8_t* __restrict const noise = in.noise;
  // The pixel's random: output row_start + x of the frame's stream.
  std::uint64_t state = in.pixel_key + static_cast<std::uint64_t>(row_start) * kPixelGamma;
#pragma GCC unroll 4
  for (std::size_t x = 0; x < width; ++x) {
    state += kPixelGamma;
    const std::uint64_t bits = PixelRandom(state);
    if constexpr (kLateral) {
      const std::ptrdiff_t offset =
          lateral_x[(bits >> kLateralXShift) & kBinMask] + lateral_y[(bits >> kLateralYShift) & kBinMask];
      z[x] = source_row[static_cast<std::ptrdiff_t>(x) + offset];
    } else {
      z[x] = source_row[x];
    }
    if constexpr (kAxial) {
      const std::size_t bin = (bits >> kAxialShift) & kBinMask;
      // t = 1 + f / 65536 ∈ [1, 2): the 16 position bits as the top of a float's mantissa.
      const auto t = std::bit_cast<float>(0x3F800000U | (static_cast<std::uint32_t>(bits >> kAxialPositionShift) << 7U));
      draw[x] = axial[bin][0] + axial[bin][1] * t;
      if (((bin + 1) & kBinMask) < 2) [[unlikely]] {  // the outer bins: exactly from the tails
        const float tail = NormalTail(tail_start, tail_key ^ Mix64(row_start + x));
        draw[x] = bin == 0 ? -tail : tail;
      }
    }
    if constexpr (kColor) std::memcpy(noise + 3 * x, &color[(bits >> kColorShift) & kBinMask], 4);
  }
}

using DrawRowFunction = void (*)(const DrawInputs&, std::size_t, std::size_t);

template <std::size_t... kIndex>
constexpr std::array<DrawRowFunction, sizeof...(kIndex)> DrawRowTable(std::index_sequence<kIndex...> /*indices*/) {
  return {&DrawRow<(kIndex & 4U) != 0, (kIndex & 2U) != 0, (kIndex & 1U) != 0>...};
}
// Indexed by lateral × 4 + axial × 2 + colour.
constexpr std::array<DrawRowFunction, 8> kDrawRow = DrawRowTable(std::make_index_sequence<8>{});

// Row buffers and rings of rows, kept per thread across calls so that a frame allocates
// nothing; every element is written before it is read.
struct SensorScratch {
  std::vector<float> source_ring;   // the lateral gather's source rows (see SimulateRows)
  std::vector<float> minima_ring;   // bleeding's row minima, 2r + 1 rows
  std::vector<float> far_row;       // RowMinima's scratch
  std::vector<float> window_ring;   // WindowRowMaxima of 3 projector rows
  std::vector<float> window;        // the row's 3×3 maxima, +inf after the last pixel
  std::vector<float> z;             // the row's depth through the effects
  std::vector<float> draw;          // axial N(0, 1) draws
  std::vector<std::int32_t> lookup; // IR shadow: projector pixel to test
  std::vector<float> threshold;     // IR shadow: nearest allowed projector depth
  std::vector<float> seen;          // IR shadow: the window maximum there
  std::vector<float> ray_x;         // per column: (x − cx) / fx
  std::vector<float> column;        // per column: x
  std::vector<std::uint8_t> noise;  // colour noise of the row, 3 bytes per pixel (+1 spare)
  std::array<std::int32_t, kTableSize> lateral_x{};  // lateral offsets per bin: columns
  std::array<std::int32_t, kTableSize> lateral_y{};  // and rows × the gather source's stride
  std::array<std::int16_t, 256> gained{};      // round(c × gain) per colour value
  std::array<std::uint8_t, 256> gained_byte{};  // round(min(c × gain, 255))
};

// Everything the row loop needs (SimulateRows).
struct RowJob {
  int width = 0;
  int height = 0;
  const RenderedView* camera_view = nullptr;
  const RenderedView* projector_view = nullptr;
  RgbdFrame* frame = nullptr;
  int pad_px = 0;            // the lateral offsets' reach
  int bleed_px = 0;          // 0: no bleeding
  float bleed_min_jump_m = 0.0F;
  float cy_px = 0.0F;
  float inv_fy = 0.0F;
  DrawInputs draws;
  DrawRowFunction draw_row = nullptr;
  bool lateral_noise = false;
  bool ir_shadow = false;
  bool axial_noise = false;
  bool quantise_disparity = false;
  bool range_limits = false;
  bool grazing_dropout = false;
  bool color_noise = false;
  bool lighting_change = false;
  float sigma_a_m = 0.0F;
  float sigma_b_per_m = 0.0F;
  float sigma_z0_m = 0.0F;
  float min_range_m = 0.0F;
  float max_range_m = 0.0F;
  float depth_unit_m = 0.0F;
  float bf = 0.0F;           // baseline × IR focal length
  float step_px = 0.0F;      // disparity quantum
  float bf_per_step = 0.0F;  // bf / step_px
  float fx_baseline = 0.0F;  // the camera's fx × baseline: the projector's disparity at depth z is this / z
  float cos_max_incidence_sq = 0.0F;
};

// The effects, row by row (the order of the top of the file). Bleeding and the lateral
// gather's source are streamed: bled rows are made as the gather first needs them into a
// ring of 2 pad + 1 rows (each row stored twice, at slot s and s + 2 pad + 1, so that the
// rows y − pad … y + pad always lie at one stride apart), edge-padded by pad pixels, rows
// outside the image repeating the edge rows; bleeding's row minima likewise in a ring of
// 2r + 1 rows, the projector's window maxima in one of 3. So only the views and the frame
// go through memory, a row at a time.
TOUCHTRACK_ROW_CLONES
void SimulateRows(RowJob job, SensorScratch& s) {
  const int width = job.width;
  const int height = job.height;
  const auto w = static_cast<std::size_t>(width);
  const RenderedView& camera_view = *job.camera_view;
  RgbdFrame& frame = *job.frame;
  const float* const camera_depth = camera_view.depth_m.data();

  // The source of the lateral gather: camera depth, or bled, or edge-padded rows in the ring.
  const int pad = job.lateral_noise ? job.pad_px : 0;
  const int radius = job.bleed_px;
  const bool ring = job.lateral_noise || radius > 0;
  const int n_ring = 2 * pad + 1;
  const std::size_t stride = ring ? w + 2 * static_cast<std::size_t>(pad) : w;
  const int n_minima = 2 * radius + 1;
  if (ring) s.source_ring.resize(2 * static_cast<std::size_t>(n_ring) * stride);
  if (radius > 0) {
    s.minima_ring.resize(static_cast<std::size_t>(n_minima) * w);
    s.far_row.resize(w);
  }
  float* const ring_base = ring ? s.source_ring.data() + static_cast<std::size_t>(pad) : nullptr;
  float* const minima_base = radius > 0 ? s.minima_ring.data() : nullptr;
  int next_minima = 0;     // the next row whose minima to make
  int next_source = -pad;  // the next ring row to make
  // The projector's 3×3 window maxima, a row at a time.
  const float* const projector_depth = job.ir_shadow ? job.projector_view->depth_m.data() : nullptr;
  if (job.ir_shadow) {
    s.window_ring.resize(3 * w);
    s.window.resize(w + 1);
    s.window[w] = kFar;  // where points outside the projector's view look: always lit
  }
  float* const window_ring = s.window_ring.data();
  int next_window = 0;

  float* __restrict const z_row = s.z.data();
  const float* __restrict const draw = s.draw.data();
  std::int32_t* __restrict const lookup = s.lookup.data();
  float* __restrict const threshold = s.threshold.data();
  float* __restrict const seen = s.seen.data();
  float* __restrict const window = s.window.data();
  const float* __restrict const column = s.column.data();
  const float* __restrict const ray_x = s.ray_x.data();
  const bool ir_shadow = job.ir_shadow;
  const bool axial_noise = job.axial_noise;
  const bool quantise_disparity = job.quantise_disparity;
  const bool range_limits = job.range_limits;
  const float sigma_a_m = job.sigma_a_m;
  const float sigma_b_per_m = job.sigma_b_per_m;
  const float sigma_z0_m = job.sigma_z0_m;
  const float min_range_m = job.min_range_m;
  const float max_range_m = job.max_range_m;
  const float depth_unit_m = job.depth_unit_m;
  const float bf = job.bf;
  const float step_px = job.step_px;
  const float bf_per_step = job.bf_per_step;
  const float fx_baseline = job.fx_baseline;
  const auto width_f = static_cast<float>(width);
  const bool has_color = !camera_view.color.empty();
  if (job.lateral_noise) {
    for (std::size_t b = 0; b < kTableSize; ++b) {
      s.lateral_y[b] = s.lateral_x[b] * static_cast<std::int32_t>(stride);
    }
    job.draws.lateral_x = s.lateral_x.data();
    job.draws.lateral_y = s.lateral_y.data();
  }
  for (int y = 0; y < height; ++y) {
    const std::size_t row_start = static_cast<std::size_t>(y) * w;
    // 1. Bleeding (and the ring): the rows up to y + pad.
    if (ring) {
      for (; next_source <= y + pad; ++next_source) {
        // Ring row k holds source row clamp(k), at slots (k + pad) mod (2 pad + 1) and that + 2 pad + 1.
        const int source_y = std::clamp(next_source, 0, height - 1);
        const int slot = (next_source + pad) % n_ring;
        float* const row = ring_base + static_cast<std::size_t>(slot) * stride;
        const float* const depth_row = camera_depth + static_cast<std::size_t>(source_y) * w;
        if (radius > 0) {
          const int y0 = std::max(0, source_y - radius);
          const int y1 = std::min(height - 1, source_y + radius);
          for (; next_minima <= y1; ++next_minima) {
            RowMinima(camera_depth + static_cast<std::size_t>(next_minima) * w, width, radius, s.far_row.data(),
                      minima_base + static_cast<std::size_t>(next_minima % n_minima) * w);
          }
          BleedRow(minima_base, n_minima, y0, y1, depth_row, width, job.bleed_min_jump_m, row);
        } else {
          std::memcpy(row, depth_row, w * sizeof(float));
        }
        std::fill(row - pad, row, row[0]);
        std::fill(row + width, row + width + pad, row[width - 1]);
        std::memcpy(row + static_cast<std::size_t>(n_ring) * stride - pad, row - pad, stride * sizeof(float));
      }
      job.draws.source_row = ring_base + static_cast<std::size_t>(y % n_ring + pad) * stride;
    } else {
      job.draws.source_row = camera_depth + row_start;
    }
    // 2. Lateral noise (the depth of a neighbour (x + dx, y + dy)) and the row's draws.
    job.draw_row(job.draws, row_start, w);
    // 3. Grazing: cos(incidence) = n · (−ray) / |ray|; a zero normal (no ideal surface) keeps the depth.
    if (job.grazing_dropout) {
      const float ray_y = (static_cast<float>(y) - job.cy_px) * job.inv_fy;
      const float ray_y_sq_1 = ray_y * ray_y + 1.0F;
      const float cos_max_incidence_sq = job.cos_max_incidence_sq;
      const float* __restrict const n = reinterpret_cast<const float*>(camera_view.normals_camera.data() + row_start);
      for (std::size_t x = 0; x < w; ++x) {
        const float nx = n[3 * x];
        const float ny = n[3 * x + 1];
        const float nz = n[3 * x + 2];
        const float rx = ray_x[x];
        const float n_dot_back_ray = -(nx * rx + ny * ray_y + nz);
        const float ray_sq = rx * rx + ray_y_sq_1;
        const bool has_normal = nx * nx + ny * ny + nz * nz > 0.0F;
        const bool grazing = (n_dot_back_ray <= 0.0F) | (n_dot_back_ray * n_dot_back_ray < cos_max_incidence_sq * ray_sq);
        z_row[x] = ZeroIf(has_normal & grazing, z_row[x]);
      }
    }
    // 4. IR shadow: the point must be lit by the projector: where the projector sees it,
    // then (scalar) what the projector's 3×3 window shows there.
    if (ir_shadow) {
      for (; next_window <= std::min(height - 1, y + 1); ++next_window) {
        WindowRowMaxima(projector_depth + static_cast<std::size_t>(next_window) * w, width,
                        window_ring + static_cast<std::size_t>(next_window % 3) * w);
      }
      const float* __restrict const own = window_ring + static_cast<std::size_t>(y % 3) * w;
      const float* __restrict const above = window_ring + static_cast<std::size_t>(std::max(0, y - 1) % 3) * w;
      const float* __restrict const below = window_ring + static_cast<std::size_t>(std::min(height - 1, y + 1) % 3) * w;
      for (std::size_t x = 0; x < w; ++x) window[x] = Max(own[x], Max(above[x], below[x]));
      for (std::size_t x = 0; x < w; ++x) {
        const float z = z_row[x];
        const float u_plus_half = column[x] - fx_baseline / Select(z > 0.0F, z, 1.0F) + 0.5F;
        // Outside the projector view there is nothing to test against. The real projector's
        // pattern spans a wider field than the IR camera's (a Kinect v1 loses only a few
        // columns at its left edge, not the fx·b/z ≈ 40 px that an equal field of view would
        // cost), so such points count as lit; only occluders inside the view cast shadows.
        const bool inside = (u_plus_half > 0.0F) & (u_plus_half < width_f);
        // 0 < u + 0.5 < width, so truncation is the floor: the nearest pixel, inside the row.
        lookup[x] = Select(inside, static_cast<std::int32_t>(Select(inside, u_plus_half, 0.0F)), width);
        threshold[x] = z - (0.01F * z + 0.002F);
      }
#pragma GCC unroll 8
      for (std::size_t x = 0; x < w; ++x) seen[x] = window[lookup[x]];
    }
    // 4–7 in one pass, each effect selected by its flag: the shadow's verdict, axial noise
    // z += σ(z) N, disparity quantisation (d = b f / z rounded to the step, z = b f / d),
    // range limits, then uint16 units (rounded half up; 65535 where it does not fit).
    std::uint16_t* __restrict const out = frame.depth.pixels.data() + row_start;
    for (std::size_t x = 0; x < w; ++x) {
      float z = ZeroIf(ir_shadow & (seen[x] < threshold[x]), z_row[x]);
      const float dz = z - sigma_z0_m;
      const float noisy = z + (sigma_a_m + sigma_b_per_m * dz * dz) * draw[x];
      z = Select(axial_noise & (z > 0.0F), noisy, z);
      const bool valid = z > 0.0F;
      const float disparity_steps = bf_per_step / Select(valid, z, 1.0F);
      const float steps = RoundNearest(Select(disparity_steps < 4e6F, disparity_steps, 4e6F));
      const float disparity_q = steps * step_px;
      const bool nonzero = disparity_q > 0.0F;
      const float z_q = ZeroIf(!nonzero, bf / Select(nonzero, disparity_q, 1.0F));
      z = Select(quantise_disparity & valid, z_q, z);
      z = ZeroIf(range_limits & ((z < min_range_m) | (z > max_range_m)), z);
      const float units = z / depth_unit_m;
      const float rounded = ZeroIf(!(z > 0.0F), RoundHalfUp(Select(units < 65535.0F, units, 65535.0F)));
      out[x] = static_cast<std::uint16_t>(static_cast<std::int32_t>(rounded));
    }

    // Colour: round(c × gain) + round(N(0, σ)), clamped to a byte.
    if (!has_color) continue;
    const auto* __restrict const in = reinterpret_cast<const std::uint8_t*>(camera_view.color.pixels.data() + row_start);
    auto* __restrict const color_out = reinterpret_cast<std::uint8_t*>(frame.color.pixels.data() + row_start);
    const std::uint8_t* __restrict const noise = s.noise.data();
    const std::size_t n_bytes = 3 * w;
    if (job.color_noise && job.lighting_change) {
      for (std::size_t j = 0; j < n_bytes; ++j) {
        const int value = s.gained[in[j]] + static_cast<std::int8_t>(noise[j]);
        color_out[j] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
      }
    } else if (job.color_noise) {
      for (std::size_t j = 0; j < n_bytes; ++j) {
        const int value = static_cast<int>(in[j]) + static_cast<std::int8_t>(noise[j]);
        color_out[j] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
      }
    } else if (job.lighting_change) {
      for (std::size_t j = 0; j < n_bytes; ++j) color_out[j] = s.gained_byte[in[j]];
    } else {
      std::memcpy(color_out, in, n_bytes);
    }
  }
}

}  // namespace

KinectSensorParams KinectSensorParams::Ideal() {
  KinectSensorParams params;
  params.quantise_disparity = false;
  params.axial_noise = false;
  params.lateral_noise = false;
  params.range_limits = false;
  params.grazing_dropout = false;
  params.ir_shadow = false;
  params.boundary_bleeding = false;
  params.color_noise = false;
  params.lighting_change = false;
  return params;
}

Pose ProjectorFromCamera(const KinectSensorParams& params) {
  Pose projector_T_camera = Pose::Identity();
  projector_T_camera.translation() = Eigen::Vector3f(-params.baseline_m, 0.0F, 0.0F);
  return projector_T_camera;
}

float LightingGain(const KinectSensorParams& params, std::int64_t frame_index) {
  if (!params.lighting_change) return 1.0F;
  SplitMix64 rng(StreamKey(params.seed, 0, Stream::kLighting));
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const double phase_slow = kTwoPi * rng.OpenUnit();
  const double phase_fast = kTwoPi * rng.OpenUnit();
  const auto f = static_cast<double>(frame_index);
  // Two unit sines with independent phases: zero mean and unit variance over the frames.
  const double wave = std::sin(kTwoPi * f / 150.0 + phase_slow) + std::sin(kTwoPi * f / 41.0 + phase_fast);
  return std::clamp(static_cast<float>(1.0 + static_cast<double>(params.lighting_gain_sigma) * wave), 0.3F, 2.0F);
}

void SimulateKinectInto(const RenderedView& camera_view, const RenderedView* projector_view,
                        const CameraIntrinsics& intrinsics, std::int64_t frame_index, double timestamp_s,
                        const KinectSensorParams& params, RgbdFrame& frame) {
  CheckViews(camera_view, projector_view, intrinsics, params);
  const int width = camera_view.width_px;
  const int height = camera_view.height_px;
  const auto n_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const auto w = static_cast<std::size_t>(width);

  // Buffers are reused (fresh pages cost a fault each, 10-20 µs apiece on some VMs).
  frame.depth.width = width;
  frame.depth.height = height;
  frame.depth.pixels.resize(n_pixels);
  frame.depth_unit_m = params.depth_unit_m;
  frame.intrinsics = intrinsics;
  frame.timestamp_s = timestamp_s;
  frame.frame_index = frame_index;
  const bool has_color = !camera_view.color.empty();
  if (has_color) {
    frame.color.width = width;
    frame.color.height = height;
    frame.color.pixels.resize(n_pixels);
  } else {
    frame.color = ColorImage();
  }
  if (n_pixels == 0) return;

  thread_local SensorScratch scratch;
  SensorScratch& s = scratch;
  s.z.resize(w);
  s.draw.resize(w);
  s.lookup.resize(w);
  s.threshold.resize(w);
  s.seen.resize(w);
  s.ray_x.resize(w);
  s.column.resize(w);
  s.noise.resize(3 * w + 1);
  const float inv_fx = 1.0F / intrinsics.fx_px;
  for (int x = 0; x < width; ++x) {
    s.column[static_cast<std::size_t>(x)] = static_cast<float>(x);
    s.ray_x[static_cast<std::size_t>(x)] = (static_cast<float>(x) - intrinsics.cx_px) * inv_fx;
  }

  RowJob job;
  job.width = width;
  job.height = height;
  job.camera_view = &camera_view;
  job.projector_view = projector_view;
  job.frame = &frame;
  job.lateral_noise = params.lateral_noise;
  job.ir_shadow = params.ir_shadow;
  job.axial_noise = params.axial_noise;
  job.quantise_disparity = params.quantise_disparity;
  job.range_limits = params.range_limits;
  job.grazing_dropout = params.grazing_dropout;
  job.color_noise = has_color && params.color_noise;
  job.lighting_change = has_color && params.lighting_change;
  job.bleed_px = params.boundary_bleeding ? std::max(params.bleed_px, 0) : 0;
  job.bleed_min_jump_m = params.bleed_min_jump_m;
  job.cy_px = intrinsics.cy_px;
  job.inv_fy = 1.0F / intrinsics.fy_px;
  job.sigma_a_m = params.axial_sigma_a_m;
  job.sigma_b_per_m = params.axial_sigma_b_per_m;
  job.sigma_z0_m = params.axial_sigma_z0_m;
  job.min_range_m = params.min_range_m;
  job.max_range_m = params.max_range_m;
  job.depth_unit_m = params.depth_unit_m;
  job.bf = params.baseline_m * params.ir_focal_px;
  job.step_px = params.disparity_step_px;
  job.bf_per_step = job.bf / job.step_px;
  // Where the projector sees the point of pixel (x, y) at depth z: the projector is the
  // camera moved by +baseline along x with the same intrinsics, so at (x − fx b / z, y).
  job.fx_baseline = intrinsics.fx_px * params.baseline_m;
  const float cos_max_incidence = std::cos(params.max_incidence_deg * (std::numbers::pi_v<float> / 180.0F));
  job.cos_max_incidence_sq = cos_max_incidence * cos_max_incidence;

  // The row's draws.
  DrawInputs& draws = job.draws;
  draws.pixel_key = StreamKey(params.seed, frame_index, Stream::kPixel);
  draws.tail_key = StreamKey(params.seed, frame_index, Stream::kAxialTail);
  if (params.lateral_noise) {
    const LateralTable& lateral = Lateral(params.lateral_sigma_px);
    for (std::size_t b = 0; b < kTableSize; ++b) s.lateral_x[b] = lateral.bins[b];
    job.pad_px = lateral.reach_px;
  }
  if (params.axial_noise) {
    const AxialTable& axial = Axial();
    draws.axial = axial.line.data();
    draws.tail_start = axial.tail_start;
  }
  draws.color = job.color_noise ? ColorNoise(params.color_sigma).triples.data() : nullptr;
  draws.z = s.z.data();
  draws.draw = s.draw.data();
  draws.noise = s.noise.data();
  job.draw_row = kDrawRow[(params.lateral_noise ? 4U : 0U) + (params.axial_noise ? 2U : 0U) + (job.color_noise ? 1U : 0U)];

  if (job.lighting_change) {
    const float gain = LightingGain(params, frame_index);
    for (int c = 0; c < 256; ++c) {
      const float gained = static_cast<float>(c) * gain;
      s.gained[static_cast<std::size_t>(c)] = static_cast<std::int16_t>(RoundNonNegative(gained));
      s.gained_byte[static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(RoundNonNegative(std::clamp(gained, 0.0F, 255.0F)));
    }
  }
  SimulateRows(job, s);
}

RgbdFrame SimulateKinect(const RenderedView& camera_view, const RenderedView* projector_view,
                         const CameraIntrinsics& intrinsics, std::int64_t frame_index, double timestamp_s,
                         const KinectSensorParams& params) {
  RgbdFrame frame;
  SimulateKinectInto(camera_view, projector_view, intrinsics, frame_index, timestamp_s, params, frame);
  return frame;
}

}  // namespace touchtrack
