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
// Randomness. Every draw of a frame comes from SplitMix64 streams keyed on (seed,
// frame_index, effect), so the same (seed, frame) gives byte-identical output whatever was
// simulated before, and turning one effect on or off does not change another's draws.
// Normals come from a table of the inverse normal CDF at 4096 equal-probability bins,
// linearly interpolated inside a bin, with exact sampling (Marsaglia's tail method) in the
// two outer bins: every bin has its exact probability 1/4096, the shape inside a bin is
// uniform instead of Gaussian (a relative variance error below 1e-4), and it costs a
// table lookup per draw instead of a log and a sine (Box–Muller). Lateral offsets and
// colour noise (integers anyway) use the bin midpoints, scaled by σ and rounded. Draws are made for every pixel, valid or not, so a pixel's noise
// does not depend on which other pixels have depth.
#include "touchtrack/sim/kinect_sensor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr std::size_t kNormalTableSize = 4096;  // equal-probability bins, 12 bits of a random
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

// Rounds half up; inline, unlike std::lround (a libm call without SSE4.1). For a
// non-negative float the double sum is exact, so this equals std::lround.
inline int RoundToInt(float value) { return static_cast<int>(std::floor(static_cast<double>(value) + 0.5)); }
inline std::int64_t RoundNonNegative(float value) { return static_cast<std::int64_t>(static_cast<double>(value) + 0.5); }

// The SplitMix64 finaliser: a bijective 64-bit mix.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

// Streams of one frame; each effect has its own.
enum class Stream : std::uint64_t { kLateral = 1, kAxial = 2, kAxialTail = 3, kColor = 4, kLighting = 5 };

std::uint64_t StreamKey(std::uint64_t seed, std::int64_t frame_index, Stream stream) {
  return Mix64(Mix64(seed ^ 0x5EED5EED5EED5EEDULL) ^
               Mix64(static_cast<std::uint64_t>(frame_index) * kGolden + static_cast<std::uint64_t>(stream)));
}

// SplitMix64: the i-th output is Mix64(key + (i + 1) γ), a counter-based generator.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t key) : state_(key) {}
  std::uint64_t Next() {
    state_ += kGolden;
    return Mix64(state_);
  }
  // Uniform in (0, 1].
  double NextOpenUnit() {
    return (static_cast<double>(Next() >> 11U) + 1.0) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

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

struct NormalTables {
  std::array<float, kNormalTableSize + 1> edge{};  // Φ⁻¹(i / 4096); the two ends unused
  std::array<float, kNormalTableSize> mid{};       // Φ⁻¹((i + 0.5) / 4096)
  float tail_start = 0.0F;                         // Φ⁻¹(1 − 1/4096)
};

const NormalTables& Tables() {
  static const NormalTables tables = [] {
    NormalTables t;
    for (std::size_t i = 1; i < kNormalTableSize; ++i) {
      t.edge[i] = static_cast<float>(InverseNormalCdf(static_cast<double>(i) / static_cast<double>(kNormalTableSize)));
    }
    for (std::size_t i = 0; i < kNormalTableSize; ++i) {
      t.mid[i] = static_cast<float>(InverseNormalCdf((static_cast<double>(i) + 0.5) / static_cast<double>(kNormalTableSize)));
    }
    t.tail_start = t.edge[kNormalTableSize - 1];
    t.edge[0] = -t.tail_start;  // placeholders; the outer bins sample the tail exactly
    t.edge[kNormalTableSize] = t.tail_start;
    return t;
  }();
  return tables;
}

// Standard normal draws, three per 64-bit random (12 bits of bin, 9 of position in it).
class NormalSampler {
 public:
  NormalSampler(std::uint64_t key, std::uint64_t tail_key) : bits_rng_(key), tail_rng_(tail_key), tables_(Tables()) {}

  float Next() {
    if (n_bits_left_ == 0) {
      bits_ = bits_rng_.Next();
      n_bits_left_ = 3;
    }
    --n_bits_left_;
    const auto bin = static_cast<std::size_t>(bits_ & (kNormalTableSize - 1U));
    const auto fraction = static_cast<float>((bits_ >> 12U) & 511U);
    bits_ >>= 21U;
    if (bin == 0) return -Tail();
    if (bin == kNormalTableSize - 1) return Tail();
    const float lo = tables_.edge[bin];
    const float hi = tables_.edge[bin + 1];
    return lo + (hi - lo) * ((fraction + 0.5F) * (1.0F / 512.0F));
  }

 private:
  // A normal draw conditioned on exceeding tail_start (Marsaglia 1964).
  float Tail() {
    const double r = tables_.tail_start;
    double x = 0.0;
    double y = 0.0;
    do {
      x = -std::log(tail_rng_.NextOpenUnit()) / r;
      y = -std::log(tail_rng_.NextOpenUnit());
    } while (2.0 * y < x * x);
    return static_cast<float>(r + x);
  }

  SplitMix64 bits_rng_;
  SplitMix64 tail_rng_;
  const NormalTables& tables_;
  std::uint64_t bits_ = 0;
  int n_bits_left_ = 0;
};

// round(σ N(0, 1)) pixel offsets, five per 64-bit random: a table of the rounded bin
// midpoints, built per call.
class OffsetSampler {
 public:
  OffsetSampler(std::uint64_t key, float sigma_px) : rng_(key) {
    const NormalTables& tables = Tables();
    for (std::size_t bin = 0; bin < kNormalTableSize; ++bin) {
      offsets_[bin] = static_cast<std::int8_t>(std::clamp(RoundToInt(sigma_px * tables.mid[bin]), -127, 127));
    }
  }
  int Next() {
    if (n_left_ == 0) {
      bits_ = rng_.Next();
      n_left_ = 5;
    }
    --n_left_;
    const auto bin = static_cast<std::size_t>(bits_ & (kNormalTableSize - 1U));
    bits_ >>= 12U;
    return offsets_[bin];
  }

 private:
  SplitMix64 rng_;
  std::array<std::int8_t, kNormalTableSize> offsets_{};
  std::uint64_t bits_ = 0;
  int n_left_ = 0;
};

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

// Boundary bleeding: a pixel takes the nearest depth within the (2r+1)² window around it
// when that is more than `min_jump_m` nearer than its own (no depth counts as infinitely
// far, so the foreground bleeds into empty pixels too). Separable: row minima, then
// column minima of those.
void Bleed(const float* depth_m, int width, int height, int radius_px, float min_jump_m, std::vector<float>& row_min,
           std::vector<float>& out) {
  // (both buffers hold at least width × height values)
  constexpr float kFar = std::numeric_limits<float>::infinity();
  const auto w = static_cast<std::size_t>(width);
  for (int y = 0; y < height; ++y) {
    const float* row = depth_m + static_cast<std::size_t>(y) * w;
    float* row_out = row_min.data() + static_cast<std::size_t>(y) * w;
    // First the row with "nothing" as infinitely far, then the window minima: interior
    // pixels over the full window (a vectorisable loop per offset), the ends clamped.
    float* far_row = out.data() + static_cast<std::size_t>(y) * w;  // out's row y is free until the column pass
    for (int x = 0; x < width; ++x) far_row[x] = row[x] > 0.0F ? row[x] : kFar;
    for (int x = 0; x < width; ++x) row_out[x] = far_row[x];
    const int x_begin = std::min(radius_px, width);
    const int x_end = std::max(x_begin, width - radius_px);
    for (int k = 1; k <= radius_px; ++k) {
      for (int x = x_begin; x < x_end; ++x) row_out[x] = std::min(row_out[x], std::min(far_row[x - k], far_row[x + k]));
    }
    const auto clamped = [&](int x) {
      float m = kFar;
      for (int xx = std::max(0, x - radius_px); xx <= std::min(width - 1, x + radius_px); ++xx) m = std::min(m, far_row[xx]);
      row_out[x] = m;
    };
    for (int x = 0; x < x_begin; ++x) clamped(x);
    for (int x = x_end; x < width; ++x) clamped(x);
  }
  for (int y = 0; y < height; ++y) {
    const int y0 = std::max(0, y - radius_px);
    const int y1 = std::min(height - 1, y + radius_px);
    const float* own = depth_m + static_cast<std::size_t>(y) * w;
    float* row_out = out.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < width; ++x) row_out[x] = kFar;
    for (int yy = y0; yy <= y1; ++yy) {
      const float* mins = row_min.data() + static_cast<std::size_t>(yy) * w;
      for (int x = 0; x < width; ++x) row_out[x] = std::min(row_out[x], mins[x]);
    }
    for (int x = 0; x < width; ++x) {
      const float z = own[x];
      const float nearest = row_out[x];
      const bool bleeds = z > 0.0F ? nearest < z - min_jump_m : nearest < kFar;
      row_out[x] = bleeds ? nearest : z;
    }
  }
}

// Whether the projector sees p_camera (depth z at pixel (x, y)): outside the projector
// view, yes (see below); inside, its nearest projector pixel, or one of that pixel's 8 neighbours, must show nothing, or a depth no nearer than
// the point by more than 1 % of its depth + 2 mm. Accepting any of the 3×3 avoids speckle
// where the projected point falls between projector pixels on a slanted surface or at a
// silhouette, at the cost of shadows 1 px narrower on each side.
bool LitByProjector(const Eigen::Vector3f& p_camera, const Pose& projector_T_camera,
                    const CameraIntrinsics& intrinsics, const RenderedView& projector_view) {
  const Eigen::Vector3f p_projector = projector_T_camera * p_camera;
  const float z = p_projector.z();
  if (!(z > 0.0F)) return false;
  const float inv_z = 1.0F / z;
  const float u = intrinsics.fx_px * p_projector.x() * inv_z + intrinsics.cx_px;
  const float v = intrinsics.fy_px * p_projector.y() * inv_z + intrinsics.cy_px;
  const int width = projector_view.width_px;
  const int height = projector_view.height_px;
  // Outside the projector view there is nothing to test against. The real projector's
  // pattern spans a wider field than the IR camera's (a Kinect v1 loses only a few columns
  // at its left edge, not the fx·b/z ≈ 40 px that an equal field of view would cost), so
  // such points count as lit; only occluders inside the view cast shadows.
  if (!(u > -0.5F && v > -0.5F && u < static_cast<float>(width) - 0.5F && v < static_cast<float>(height) - 0.5F)) {
    return true;
  }
  // u + 0.5 > 0, so truncation is the floor: the nearest pixel.
  const int iu = std::min(static_cast<int>(u + 0.5F), width - 1);
  const int iv = std::min(static_cast<int>(v + 0.5F), height - 1);
  const float nearest_allowed_m = z - (0.01F * z + 0.002F);
  const auto lit_at = [&](int px, int py) {
    const float seen = projector_view.depth_m[projector_view.Index(px, py)];
    return seen <= 0.0F || seen >= nearest_allowed_m;
  };
  if (lit_at(iu, iv)) return true;
  for (int py = std::max(0, iv - 1); py <= std::min(height - 1, iv + 1); ++py) {
    for (int px = std::max(0, iu - 1); px <= std::min(width - 1, iu + 1); ++px) {
      if (lit_at(px, py)) return true;
    }
  }
  return false;
}

std::uint16_t ToDepthUnits(float z_m, float depth_unit_m) {
  if (!(z_m > 0.0F)) return 0;
  const float units = z_m / depth_unit_m;
  if (!(units < 65535.0F)) return 65535;
  return static_cast<std::uint16_t>(RoundNonNegative(units));
}

std::uint8_t ToColorByte(float value) {
  return static_cast<std::uint8_t>(RoundNonNegative(std::clamp(value, 0.0F, 255.0F)));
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
  const double phase_slow = kTwoPi * rng.NextOpenUnit();
  const double phase_fast = kTwoPi * rng.NextOpenUnit();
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

  // Buffers are reused (fresh pages cost a fault each, 10-20 µs apiece on some VMs); every
  // element is written before it is read, so no state carries over between calls.
  frame.depth.width = width;
  frame.depth.height = height;
  frame.depth.pixels.resize(n_pixels);
  frame.depth_unit_m = params.depth_unit_m;
  frame.intrinsics = intrinsics;
  frame.timestamp_s = timestamp_s;
  frame.frame_index = frame_index;

  // 1. Boundary bleeding, into a per-thread scratch buffer kept across calls.
  thread_local std::vector<float> bled;
  thread_local std::vector<float> row_min;
  const float* depth_m = camera_view.depth_m.data();
  if (params.boundary_bleeding && params.bleed_px > 0 && n_pixels > 0) {
    if (bled.size() < n_pixels) bled.resize(n_pixels);
    if (row_min.size() < n_pixels) row_min.resize(n_pixels);
    Bleed(depth_m, width, height, params.bleed_px, params.bleed_min_jump_m, row_min, bled);
    depth_m = bled.data();
  }

  // 2. Lateral noise is fused into the pass below: pixel (x, y) reads the bled depth at
  // (x + dx, y + dy), clamped to the image.
  OffsetSampler offsets(StreamKey(params.seed, frame_index, Stream::kLateral),
                        params.lateral_noise ? params.lateral_sigma_px : 0.0F);

  // 3–7, one pass. The flags and constants are copied to locals, so the compiler keeps
  // them in registers (the output stores could otherwise alias `params`).
  const bool lateral_noise = params.lateral_noise;
  const bool grazing_dropout = params.grazing_dropout;
  const bool ir_shadow = params.ir_shadow;
  const bool axial_noise = params.axial_noise;
  const bool quantise_disparity = params.quantise_disparity;
  const bool range_limits = params.range_limits;
  const float sigma_a_m = params.axial_sigma_a_m;
  const float sigma_b_per_m = params.axial_sigma_b_per_m;
  const float sigma_z0_m = params.axial_sigma_z0_m;
  const float min_range_m = params.min_range_m;
  const float max_range_m = params.max_range_m;
  const float depth_unit_m = params.depth_unit_m;
  const float cos_max_incidence = std::cos(params.max_incidence_deg * (std::numbers::pi_v<float> / 180.0F));
  const float cos_max_incidence_sq = cos_max_incidence * cos_max_incidence;
  const Pose projector_T_camera = ProjectorFromCamera(params);
  const float bf = params.baseline_m * params.ir_focal_px;
  const float step_px = params.disparity_step_px;
  NormalSampler axial(StreamKey(params.seed, frame_index, Stream::kAxial),
                      StreamKey(params.seed, frame_index, Stream::kAxialTail));
  const float inv_fx = 1.0F / intrinsics.fx_px;
  const float inv_fy = 1.0F / intrinsics.fy_px;
  for (int y = 0; y < height; ++y) {
    const float ray_y = (static_cast<float>(y) - intrinsics.cy_px) * inv_fy;
    std::uint16_t* row_out = frame.depth.pixels.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
      const float ray_x = (static_cast<float>(x) - intrinsics.cx_px) * inv_fx;
      float z = depth_m[i];
      if (lateral_noise) {
        const int sx = std::clamp(x + offsets.Next(), 0, width - 1);
        const int sy = std::clamp(y + offsets.Next(), 0, height - 1);
        z = depth_m[static_cast<std::size_t>(sy) * w + static_cast<std::size_t>(sx)];
      }
      const float axial_draw = axial_noise ? axial.Next() : 0.0F;
      if (z > 0.0F && grazing_dropout) {
        // cos(incidence) = n · (−ray) / |ray|; a zero normal (no ideal surface) keeps the depth.
        const Eigen::Vector3f& n = camera_view.normals_camera[i];
        if (n.squaredNorm() > 0.0F) {
          const float n_dot_back_ray = -(n.x() * ray_x + n.y() * ray_y + n.z());
          const float ray_sq = ray_x * ray_x + ray_y * ray_y + 1.0F;
          if (n_dot_back_ray <= 0.0F || n_dot_back_ray * n_dot_back_ray < cos_max_incidence_sq * ray_sq) z = 0.0F;
        }
      }
      if (z > 0.0F && ir_shadow) {
        const Eigen::Vector3f p_camera(ray_x * z, ray_y * z, z);
        if (!LitByProjector(p_camera, projector_T_camera, intrinsics, *projector_view)) z = 0.0F;
      }
      if (z > 0.0F && axial_noise) {
        const float dz = z - sigma_z0_m;
        z += (sigma_a_m + sigma_b_per_m * dz * dz) * axial_draw;
      }
      if (z > 0.0F && quantise_disparity) {
        const float disparity_q = static_cast<float>(RoundNonNegative(bf / z / step_px)) * step_px;
        z = disparity_q > 0.0F ? bf / disparity_q : 0.0F;
      }
      if (range_limits && (z < min_range_m || z > max_range_m)) z = 0.0F;
      row_out[x] = ToDepthUnits(z, depth_unit_m);
    }
  }

  // Colour.
  if (camera_view.color.empty()) {
    frame.color = ColorImage();
  } else {
    if (!params.color_noise && !params.lighting_change) {
      frame.color.width = width;
      frame.color.height = height;
      frame.color.pixels.assign(camera_view.color.pixels.begin(), camera_view.color.pixels.end());
    } else {
      frame.color.width = width;
      frame.color.height = height;
      frame.color.pixels.resize(n_pixels);
      const float gain = LightingGain(params, frame_index);
      // The noise is drawn as round(N(0, σ)) from a table (as the lateral offsets): exact
      // for integer colours, and within rounding of c × gain + N(0, σ) otherwise.
      OffsetSampler noise(StreamKey(params.seed, frame_index, Stream::kColor), params.color_sigma);
      const Rgb8* in = camera_view.color.pixels.data();
      Rgb8* out = frame.color.pixels.data();
      if (params.color_noise) {
        const auto channel = [&](std::uint8_t c) {
          return ToColorByte(static_cast<float>(RoundNonNegative(static_cast<float>(c) * gain) + noise.Next()));
        };
        for (std::size_t i = 0; i < n_pixels; ++i) {
          out[i].r = channel(in[i].r);
          out[i].g = channel(in[i].g);
          out[i].b = channel(in[i].b);
        }
      } else {
        for (std::size_t i = 0; i < n_pixels; ++i) {
          out[i].r = ToColorByte(static_cast<float>(in[i].r) * gain);
          out[i].g = ToColorByte(static_cast<float>(in[i].g) * gain);
          out[i].b = ToColorByte(static_cast<float>(in[i].b) * gain);
        }
      }
    }
  }
}

RgbdFrame SimulateKinect(const RenderedView& camera_view, const RenderedView* projector_view,
                         const CameraIntrinsics& intrinsics, std::int64_t frame_index, double timestamp_s,
                         const KinectSensorParams& params) {
  RgbdFrame frame;
  SimulateKinectInto(camera_view, projector_view, intrinsics, frame_index, timestamp_s, params, frame);
  return frame;
}

}  // namespace touchtrack
