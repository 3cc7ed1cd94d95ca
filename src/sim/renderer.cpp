// The CPU rasteriser (renderer.h). Objects first: each triangle is clipped against the
// near plane in the camera frame, projected and scanned over the pixel centres of its
// bounding box (narrowed per row to where its edges allow) with edge functions (a top-left
// fill rule breaks ties), depth-tested on z interpolated perspective-correctly (1/z is
// affine in the image). Only the rows a triangle reaches are cleared, when it first
// reaches them. Then one pass over every pixel, row by row, intersects the planes, keeps
// the nearer surface and writes the background where nothing was hit, so each buffer is
// written once per pixel and cleared only where objects are drawn.
//
// The plane pass works on row buffers in short loops the compiler vectorises: along a row,
// with r = Unproject(x, y, 1), n · r, r · e1 and r · e2 are affine in x, so a plane's depth
// is d / (a + b x); its Lambert numerator n · (light − p) is one value over the whole plane
// (n · p = d there), so shading needs |light − p| alone. Normals are written in runs of
// equal pixels.
//
// RenderDepth runs the same code with every attribute compiled out (kFull = false), so
// its depth equals Render's bit for bit; there wide triangles are scanned a row span at a
// time in a vectorised loop (RasterSpanDepth) computing the same expressions.
#include "touchtrack/sim/renderer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "touchtrack/core/error.h"
#include "sim/row_loops.h"

namespace touchtrack {
namespace {

struct Shading {
  Eigen::Vector3f light_camera;
  float ambient = 0.0F;
  float light_intensity = 0.0F;
};

// albedo × (ambient + intensity × max(0, n·l)), l the unit vector from p to the light.
inline Rgb8 Shade(const Eigen::Vector3f& albedo, const Eigen::Vector3f& n_camera, const Eigen::Vector3f& p_camera,
                  const Shading& shading) {
  const Eigen::Vector3f to_light = shading.light_camera - p_camera;
  const float distance_sq = to_light.squaredNorm();
  const float cos_incidence = distance_sq > 0.0F ? n_camera.dot(to_light) / std::sqrt(distance_sq) : 0.0F;
  const float factor = shading.ambient + shading.light_intensity * std::max(0.0F, cos_incidence);
  const auto channel = [factor](float a) {
    return static_cast<std::uint8_t>(std::min(255.0F, std::max(0.0F, a * factor)) + 0.5F);
  };
  return {channel(albedo.x()), channel(albedo.y()), channel(albedo.z())};
}

inline Eigen::Vector3f ToVector(Rgb8 c) {
  return {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)};
}

using sim_detail::Select;

// A triangle corner ready to rasterise: image position, 1/z and the attributes.
struct RasterVertex {
  float x_px = 0.0F;
  float y_px = 0.0F;
  float inv_z = 0.0F;
  Eigen::Vector3f n_camera = Eigen::Vector3f::Zero();
  Eigen::Vector3f color = Eigen::Vector3f::Zero();  // 0..255
};

// A corner in the camera frame, before projection (for near-plane clipping).
struct CameraVertex {
  Eigen::Vector3f p_camera;
  Eigen::Vector3f n_camera;
  Eigen::Vector3f color;
};

// One edge a→b of a triangle as the function s · ((b − a) × (P − a)) in the image, with
// (a, b) in a canonical (lexicographic) order and s = ±1. Two triangles sharing an edge
// evaluate the same expression, so their values at any pixel are exact negatives and the
// fill rule gives every pixel on the edge to exactly one of them.
struct EdgeFunction {
  double ax = 0.0;
  double ay = 0.0;
  double dx = 0.0;
  double dy = 0.0;
  double sign = 1.0;
  bool top_left = false;  // a pixel exactly on the edge belongs to this triangle

  void Set(const RasterVertex& from, const RasterVertex& to, double orientation) {
    const bool canonical = from.x_px < to.x_px || (from.x_px == to.x_px && from.y_px < to.y_px);
    const RasterVertex& a = canonical ? from : to;
    const RasterVertex& b = canonical ? to : from;
    ax = a.x_px;
    ay = a.y_px;
    dx = static_cast<double>(b.x_px) - ax;
    dy = static_cast<double>(b.y_px) - ay;
    sign = canonical ? orientation : -orientation;
    // Direction of the edge in the triangle wound so that the inside is positive; with y
    // down a top edge runs to +x and a left edge runs up (−y).
    const double dir_x = sign * dx;
    const double dir_y = sign * dy;
    top_left = dir_y < 0.0 || (dir_y == 0.0 && dir_x > 0.0);
  }
  [[nodiscard]] double RowTerm(double y) const { return dx * (y - ay); }
  [[nodiscard]] double Value(double row_term, double x) const { return sign * (row_term - dy * (x - ax)); }
  [[nodiscard]] bool Inside(double value) const { return value > 0.0 || (value == 0.0 && top_left); }
  // Narrows [x_begin, x_end] to a range that holds every pixel of the row inside this
  // edge, with a pixel to spare on the open side (the exact test runs on each pixel).
  void Narrow(double row_term, double& x_begin, double& x_end) const {
    // value(x) = sign · row_term − sign · dy · (x − ax), zero at x = ax + row_term / dy.
    const double slope = -sign * dy;
    if (slope == 0.0) {
      if (!Inside(sign * row_term)) x_end = x_begin - 1.0;  // the whole row is outside
      return;
    }
    const double root = ax + row_term / dy;
    if (slope > 0.0) x_begin = std::max(x_begin, std::floor(root) - 1.0);
    else x_end = std::min(x_end, std::ceil(root) + 1.0);
  }
};

struct ObjectContext {
  const SceneObject* object = nullptr;
  bool interpolate_normals = false;
  bool interpolate_colors = false;
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero();
};

// floor and ceil of a float already clamped into int range, without libm.
inline int FloorToInt(float v) {
  const auto t = static_cast<int>(v);
  return t - (static_cast<float>(t) > v ? 1 : 0);
}
inline int CeilToInt(float v) {
  const auto t = static_cast<int>(v);
  return t + (static_cast<float>(t) < v ? 1 : 0);
}

// The pixel centres [x0, x1] × [y0, y1] inside a bounding box.
struct PixelBox {
  int x0 = 0;
  int x1 = -1;
  int y0 = 0;
  int y1 = -1;
};

// The pixel centres of a bounding box, clipped to the image; false when there are none
// (or the box is not finite).
inline bool PixelRange(float min_x, float max_x, float min_y, float max_y, int width, int height, PixelBox& box) {
  if (!std::isfinite(min_x + max_x + min_y + max_y)) return false;
  const auto last_x = static_cast<float>(width - 1);
  const auto last_y = static_cast<float>(height - 1);
  box.x0 = CeilToInt(std::max(0.0F, std::min(min_x, last_x + 1.0F)));
  box.x1 = FloorToInt(std::min(last_x, std::max(max_x, -1.0F)));
  box.y0 = CeilToInt(std::max(0.0F, std::min(min_y, last_y + 1.0F)));
  box.y1 = FloorToInt(std::min(last_y, std::max(max_y, -1.0F)));
  return box.x0 <= box.x1 && box.y0 <= box.y1;
}

// The render target: the view, and which of its depth rows were cleared this render.
struct Target {
  RenderedView& view;
  std::vector<std::uint8_t>& row_cleared;
};

// One row span [xa, xb] of a triangle at once, for the depth-only render: the three edge
// tests (in double, the very expressions of EdgeFunction, so a span and the scalar loop
// agree bit for bit), the perspective-correct depth and the depth test, in a loop the
// compiler vectorises. Writes the depth where the triangle is nearer.
struct SpanSetup {
  std::array<double, 3> ax{};
  std::array<double, 3> dy{};
  std::array<double, 3> sign{};
  std::array<double, 3> row{};  // EdgeFunction::RowTerm of the row
  std::array<bool, 3> top_left{};
  double inv_sum = 0.0;
  std::array<float, 3> w{};  // the corners' 1/z
};

TOUCHTRACK_ROW_CLONES
void RasterSpanDepth(const SpanSetup& setup, int xa, int xb, float* __restrict depth_row) {
  const double ax0 = setup.ax[0];
  const double ax1 = setup.ax[1];
  const double ax2 = setup.ax[2];
  const double dy0 = setup.dy[0];
  const double dy1 = setup.dy[1];
  const double dy2 = setup.dy[2];
  const double s0 = setup.sign[0];
  const double s1 = setup.sign[1];
  const double s2 = setup.sign[2];
  const double r0 = setup.row[0];
  const double r1 = setup.row[1];
  const double r2 = setup.row[2];
  const bool t0 = setup.top_left[0];
  const bool t1 = setup.top_left[1];
  const bool t2 = setup.top_left[2];
  const double inv_sum = setup.inv_sum;
  const float w0 = setup.w[0];
  const float w1 = setup.w[1];
  const float w2 = setup.w[2];
  for (int x = xa; x <= xb; ++x) {
    const auto xd = static_cast<double>(x);
    const double e0 = s0 * (r0 - dy0 * (xd - ax0));
    const double e1 = s1 * (r1 - dy1 * (xd - ax1));
    const double e2 = s2 * (r2 - dy2 * (xd - ax2));
    const bool inside = ((e0 > 0.0) | ((e0 == 0.0) & t0)) & ((e1 > 0.0) | ((e1 == 0.0) & t1)) &
                        ((e2 > 0.0) | ((e2 == 0.0) & t2));
    const auto l0 = static_cast<float>(e0 * inv_sum);
    const auto l1 = static_cast<float>(e1 * inv_sum);
    const auto l2 = static_cast<float>(e2 * inv_sum);
    const float inv_z = l0 * w0 + l1 * w1 + l2 * w2;
    const bool drawn = inside & (inv_z > 0.0F);
    const float z = 1.0F / Select(drawn, inv_z, 1.0F);
    const float depth = depth_row[x];
    const bool win = drawn & ((depth == 0.0F) | (z < depth));
    depth_row[x] = Select(win, z, depth);
  }
}

// Triangles at least this wide go through RasterSpanDepth in the depth-only render (in the
// full render the attributes of each pixel cost far more than its edge tests); narrower
// ones (most triangles of a fine mesh) through the scalar loop, which skips a pixel at its
// first failing edge.
constexpr int kMinVectorSpan = 16;

template <bool kFull>
class Rasteriser {
 public:
  Rasteriser(const CameraIntrinsics& intrinsics, const Shading& shading, Target target)
      : intrinsics_(intrinsics), shading_(shading), view_(target.view), row_cleared_(target.row_cleared),
        inv_fx_(1.0F / intrinsics.fx_px), inv_fy_(1.0F / intrinsics.fy_px) {}

  // Rasterises one projected triangle with the (camera-facing) face normal `n_face`.
  void Triangle(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                const Eigen::Vector3f& n_face, const ObjectContext& object) {
    PixelBox box;
    if (!PixelRange(std::min({v0.x_px, v1.x_px, v2.x_px}), std::max({v0.x_px, v1.x_px, v2.x_px}),
                    std::min({v0.y_px, v1.y_px, v2.y_px}), std::max({v0.y_px, v1.y_px, v2.y_px}),
                    intrinsics_.width_px, intrinsics_.height_px, box)) {
      return;  // outside the image or between pixel centres
    }
    TriangleInBox(v0, v1, v2, box, n_face, object);
  }

  // The same, with the triangle's pixel-centre box already known (and not empty).
  void TriangleInBox(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2, const PixelBox& box,
                     const Eigen::Vector3f& n_face, const ObjectContext& object) {
    if constexpr (!kFull) {
      if (box.x1 - box.x0 + 1 >= kMinVectorSpan) {
        WideTriangleDepth(v0, v1, v2, box);
        return;
      }
    }
    const int x0 = box.x0;
    const int x1 = box.x1;
    const int y0 = box.y0;
    const int y1 = box.y1;
    const double area = (static_cast<double>(v1.x_px) - v0.x_px) * (static_cast<double>(v2.y_px) - v0.y_px) -
                        (static_cast<double>(v1.y_px) - v0.y_px) * (static_cast<double>(v2.x_px) - v0.x_px);
    if (area == 0.0) return;
    const double orientation = area > 0.0 ? 1.0 : -1.0;
    // Edge k is opposite vertex k: its value is proportional to vertex k's barycentric,
    // and the three values sum to |area| everywhere.
    std::array<EdgeFunction, 3> edges;
    edges[0].Set(v1, v2, orientation);
    edges[1].Set(v2, v0, orientation);
    edges[2].Set(v0, v1, orientation);
    const double inv_sum = 1.0 / (orientation * area);

    const float w0 = v0.inv_z;
    const float w1 = v1.inv_z;
    const float w2 = v2.inv_z;
    float* const depth_m = view_.depth_m.data();
    const bool narrow = x1 - x0 > 4;
    for (int y = y0; y <= y1; ++y) {
      const auto yd = static_cast<double>(y);
      const double row0 = edges[0].RowTerm(yd);
      const double row1 = edges[1].RowTerm(yd);
      const double row2 = edges[2].RowTerm(yd);
      int xa = x0;
      int xb = x1;
      if (narrow) {
        double begin = x0;
        double end = x1;
        edges[0].Narrow(row0, begin, end);
        edges[1].Narrow(row1, begin, end);
        edges[2].Narrow(row2, begin, end);
        if (begin > end) continue;
        xa = static_cast<int>(begin);
        xb = static_cast<int>(end);
      }
      const std::size_t row_start = view_.Index(0, y);
      ClearRowOnce(y, row_start);
      for (int x = xa; x <= xb; ++x) {
        const auto xd = static_cast<double>(x);
        const double e0 = edges[0].Value(row0, xd);
        if (!edges[0].Inside(e0)) continue;
        const double e1 = edges[1].Value(row1, xd);
        if (!edges[1].Inside(e1)) continue;
        const double e2 = edges[2].Value(row2, xd);
        if (!edges[2].Inside(e2)) continue;
        const auto l0 = static_cast<float>(e0 * inv_sum);
        const auto l1 = static_cast<float>(e1 * inv_sum);
        const auto l2 = static_cast<float>(e2 * inv_sum);
        const float inv_z = l0 * w0 + l1 * w1 + l2 * w2;
        if (!(inv_z > 0.0F)) continue;
        const float z = 1.0F / inv_z;
        const std::size_t i = row_start + static_cast<std::size_t>(x);
        float& depth = depth_m[i];
        if (depth != 0.0F && !(z < depth)) continue;
        depth = z;
        if constexpr (kFull) Attributes(i, x, y, z, l0 * w0 * z, l1 * w1 * z, l2 * w2 * z, v0, v1, v2, n_face, object);
      }
    }
  }

 private:
  // Depth only, a triangle at least kMinVectorSpan pixels wide: the setup of TriangleInBox,
  // each row narrowed to where its edges allow, then as a span where that is still wide.
  // (Not inlined: TriangleInBox runs for every small triangle, and keeps its setup lean.)
  [[gnu::noinline]] void WideTriangleDepth(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                                           const PixelBox& box) {
    const double area = (static_cast<double>(v1.x_px) - v0.x_px) * (static_cast<double>(v2.y_px) - v0.y_px) -
                        (static_cast<double>(v1.y_px) - v0.y_px) * (static_cast<double>(v2.x_px) - v0.x_px);
    if (area == 0.0) return;
    const double orientation = area > 0.0 ? 1.0 : -1.0;
    std::array<EdgeFunction, 3> edges;
    edges[0].Set(v1, v2, orientation);
    edges[1].Set(v2, v0, orientation);
    edges[2].Set(v0, v1, orientation);
    const double inv_sum = 1.0 / (orientation * area);
    const float w0 = v0.inv_z;
    const float w1 = v1.inv_z;
    const float w2 = v2.inv_z;
    float* const depth_m = view_.depth_m.data();
    SpanSetup span;
    for (std::size_t k = 0; k < 3; ++k) {
      span.ax[k] = edges[k].ax;
      span.dy[k] = edges[k].dy;
      span.sign[k] = edges[k].sign;
      span.top_left[k] = edges[k].top_left;
    }
    span.inv_sum = inv_sum;
    span.w = {w0, w1, w2};
    for (int y = box.y0; y <= box.y1; ++y) {
      const auto yd = static_cast<double>(y);
      const double row0 = edges[0].RowTerm(yd);
      const double row1 = edges[1].RowTerm(yd);
      const double row2 = edges[2].RowTerm(yd);
      double begin = box.x0;
      double end = box.x1;
      edges[0].Narrow(row0, begin, end);
      edges[1].Narrow(row1, begin, end);
      edges[2].Narrow(row2, begin, end);
      if (begin > end) continue;
      const auto xa = static_cast<int>(begin);
      const auto xb = static_cast<int>(end);
      const std::size_t row_start = view_.Index(0, y);
      ClearRowOnce(y, row_start);
      if (xb - xa + 1 >= kMinVectorSpan) {
        span.row = {row0, row1, row2};
        RasterSpanDepth(span, xa, xb, depth_m + row_start);
        continue;
      }
      for (int x = xa; x <= xb; ++x) {
        const auto xd = static_cast<double>(x);
        const double e0 = edges[0].Value(row0, xd);
        if (!edges[0].Inside(e0)) continue;
        const double e1 = edges[1].Value(row1, xd);
        if (!edges[1].Inside(e1)) continue;
        const double e2 = edges[2].Value(row2, xd);
        if (!edges[2].Inside(e2)) continue;
        const auto l0 = static_cast<float>(e0 * inv_sum);
        const auto l1 = static_cast<float>(e1 * inv_sum);
        const auto l2 = static_cast<float>(e2 * inv_sum);
        const float inv_z = l0 * w0 + l1 * w1 + l2 * w2;
        if (!(inv_z > 0.0F)) continue;
        const float z = 1.0F / inv_z;
        float& depth = depth_m[row_start + static_cast<std::size_t>(x)];
        if (depth != 0.0F && !(z < depth)) continue;
        depth = z;
      }
    }
  }

  // The depth row is cleared when a triangle first reaches it.
  void ClearRowOnce(int y, std::size_t row_start) {
    if (row_cleared_[static_cast<std::size_t>(y)] != 0) return;
    std::fill_n(view_.depth_m.data() + row_start, static_cast<std::size_t>(view_.width_px), 0.0F);
    row_cleared_[static_cast<std::size_t>(y)] = 1;
  }

  // Normal, label and shaded colour of pixel i, from the corners' perspective-correct weights.
  void Attributes(std::size_t i, int x, int y, float z, float q0, float q1, float q2, const RasterVertex& v0,
                  const RasterVertex& v1, const RasterVertex& v2, const Eigen::Vector3f& n_face,
                  const ObjectContext& object) {
    const Eigen::Vector3f p_camera((static_cast<float>(x) - intrinsics_.cx_px) * inv_fx_ * z,
                                   (static_cast<float>(y) - intrinsics_.cy_px) * inv_fy_ * z, z);
    Eigen::Vector3f n_camera = n_face;
    if (object.interpolate_normals) {
      const Eigen::Vector3f n = q0 * v0.n_camera + q1 * v1.n_camera + q2 * v2.n_camera;
      const float norm = n.norm();
      if (norm > 1e-12F) {
        n_camera = n / norm;
        if (n_camera.dot(p_camera) > 0.0F) n_camera = -n_camera;
      }
    }
    const Eigen::Vector3f albedo =
        object.interpolate_colors ? Eigen::Vector3f(q0 * v0.color + q1 * v1.color + q2 * v2.color) : object.albedo;
    view_.normals_camera[i] = n_camera;
    view_.labels[i] = object.object->label;
    view_.color.pixels[i] = Shade(albedo, n_camera, p_camera, shading_);
  }

  const CameraIntrinsics& intrinsics_;
  const Shading& shading_;
  RenderedView& view_;
  std::vector<std::uint8_t>& row_cleared_;
  float inv_fx_;
  float inv_fy_;
};

// Scratch arrays kept across calls so that rendering a frame allocates nothing.
struct ObjectScratch {
  std::vector<Eigen::Vector3f> p_camera;
  std::vector<Eigen::Vector3f> n_camera;
  std::vector<RasterVertex> projected;
};

std::string ObjectName(std::size_t index) {
  std::string name = "render: object ";
  name += std::to_string(index);
  return name;
}

void CheckObject(const SceneObject& object, std::size_t index) {
  if (object.mesh == nullptr) {
    std::string message = ObjectName(index);
    message += ": SceneObject::mesh is null; expected a mesh";
    throw Error(message);
  }
  const Mesh& mesh = *object.mesh;
  const std::size_t n_vertices = mesh.n_vertices();
  const auto size_problem = [&](std::size_t n, const char* what) {
    if (n == 0 || n == n_vertices) return;
    std::string message = ObjectName(index);
    message += ": the mesh has ";
    message += std::to_string(n);
    message += " ";
    message += what;
    message += " for ";
    message += std::to_string(n_vertices);
    message += " vertices; expected none or one per vertex";
    throw Error(message);
  };
  size_problem(mesh.normals.size(), "normals");
  size_problem(mesh.colors.size(), "colours");
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int vertex = mesh.faces[f][k];
      if (vertex >= 0 && static_cast<std::size_t>(vertex) < n_vertices) continue;
      std::string message = ObjectName(index);
      message += ": face ";
      message += std::to_string(f);
      message += " has vertex index ";
      message += std::to_string(vertex);
      message += "; expected an index in [0, ";
      message += std::to_string(n_vertices);
      message += ")";
      throw Error(message);
    }
  }
}

RasterVertex Project(const CameraIntrinsics& intrinsics, const CameraVertex& v) {
  RasterVertex out;
  const float inv_z = 1.0F / v.p_camera.z();
  out.x_px = intrinsics.fx_px * v.p_camera.x() * inv_z + intrinsics.cx_px;
  out.y_px = intrinsics.fy_px * v.p_camera.y() * inv_z + intrinsics.cy_px;
  out.inv_z = inv_z;
  out.n_camera = v.n_camera;
  out.color = v.color;
  return out;
}

template <bool kFull>
void RenderObject(const CameraIntrinsics& intrinsics, const SceneObject& object, float near_m,
                  ObjectScratch& scratch, Rasteriser<kFull>& rasteriser) {
  const Mesh& mesh = *object.mesh;
  ObjectContext context;
  context.object = &object;
  context.interpolate_normals = kFull && mesh.HasNormals();
  context.interpolate_colors = kFull && mesh.HasColors();
  context.albedo = ToVector(object.albedo);

  const std::size_t n_vertices = mesh.n_vertices();
  const Eigen::Matrix3f camera_R_model = object.camera_T_model.linear();
  const Eigen::Vector3f camera_t_model = object.camera_T_model.translation();
  scratch.p_camera.resize(n_vertices);
  scratch.n_camera.resize(context.interpolate_normals ? n_vertices : 0);
  scratch.projected.resize(n_vertices);
  for (std::size_t i = 0; i < n_vertices; ++i) {
    const Eigen::Vector3f p_camera = camera_R_model * mesh.vertices[i] + camera_t_model;
    scratch.p_camera[i] = p_camera;
    RasterVertex& projected = scratch.projected[i];
    if (context.interpolate_normals) {
      scratch.n_camera[i] = camera_R_model * mesh.normals[i];
      projected.n_camera = scratch.n_camera[i];
    }
    if (context.interpolate_colors) projected.color = ToVector(mesh.colors[i]);
    if (p_camera.z() >= near_m) {
      const float inv_z = 1.0F / p_camera.z();
      projected.x_px = intrinsics.fx_px * p_camera.x() * inv_z + intrinsics.cx_px;
      projected.y_px = intrinsics.fy_px * p_camera.y() * inv_z + intrinsics.cy_px;
      projected.inv_z = inv_z;
    }
  }

  for (const Eigen::Vector3i& face : mesh.faces) {
    const std::array<std::size_t, 3> ids{static_cast<std::size_t>(face[0]), static_cast<std::size_t>(face[1]),
                                         static_cast<std::size_t>(face[2])};
    const Eigen::Vector3f& a = scratch.p_camera[ids[0]];
    const Eigen::Vector3f& b = scratch.p_camera[ids[1]];
    const Eigen::Vector3f& c = scratch.p_camera[ids[2]];
    const bool a_in = a.z() >= near_m;
    const bool b_in = b.z() >= near_m;
    const bool c_in = c.z() >= near_m;
    if (!a_in && !b_in && !c_in) continue;
    const RasterVertex& ra = scratch.projected[ids[0]];
    const RasterVertex& rb = scratch.projected[ids[1]];
    const RasterVertex& rc = scratch.projected[ids[2]];
    PixelBox box;
    if (a_in && b_in && c_in) {
      // Cheap rejection before the normal: no pixel centre inside the bounding box.
      const float min_x = std::min({ra.x_px, rb.x_px, rc.x_px});
      const float max_x = std::max({ra.x_px, rb.x_px, rc.x_px});
      const float min_y = std::min({ra.y_px, rb.y_px, rc.y_px});
      const float max_y = std::max({ra.y_px, rb.y_px, rc.y_px});
      if (!PixelRange(min_x, max_x, min_y, max_y, intrinsics.width_px, intrinsics.height_px, box)) continue;
    }
    Eigen::Vector3f n_face = (b - a).cross(c - a);
    if constexpr (kFull) {
      const float norm = n_face.norm();
      if (!(norm > 0.0F)) continue;  // degenerate
      n_face /= norm;
      if (n_face.dot(a) > 0.0F) n_face = -n_face;  // n · p is one value over the face's plane
    } else {
      if (!(n_face.norm() > 0.0F)) continue;  // the same test as above, so both renders skip the same faces
    }

    if (a_in && b_in && c_in) {
      rasteriser.TriangleInBox(ra, rb, rc, box, n_face, context);
      continue;
    }
    // Sutherland–Hodgman against z = near_m, keeping z ≥ near_m: 3 or 4 corners.
    std::array<CameraVertex, 3> corners;
    for (int k = 0; k < 3; ++k) {
      const std::size_t id = ids[static_cast<std::size_t>(k)];
      CameraVertex& corner = corners[static_cast<std::size_t>(k)];
      corner.p_camera = scratch.p_camera[id];
      corner.n_camera = context.interpolate_normals ? scratch.n_camera[id] : Eigen::Vector3f::Zero();
      corner.color = scratch.projected[id].color;
    }
    std::array<CameraVertex, 4> polygon;
    int n_polygon = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const CameraVertex& current = corners[k];
      const CameraVertex& next = corners[(k + 1) % 3];
      const bool current_in = current.p_camera.z() >= near_m;
      const bool next_in = next.p_camera.z() >= near_m;
      if (current_in) polygon[static_cast<std::size_t>(n_polygon++)] = current;
      if (current_in != next_in) {
        const float t = (near_m - current.p_camera.z()) / (next.p_camera.z() - current.p_camera.z());
        CameraVertex& cut = polygon[static_cast<std::size_t>(n_polygon++)];
        cut.p_camera = current.p_camera + t * (next.p_camera - current.p_camera);
        cut.p_camera.z() = near_m;
        cut.n_camera = current.n_camera + t * (next.n_camera - current.n_camera);
        cut.color = current.color + t * (next.color - current.color);
      }
    }
    std::array<RasterVertex, 4> projected;
    for (int k = 0; k < n_polygon; ++k) {
      projected[static_cast<std::size_t>(k)] = Project(intrinsics, polygon[static_cast<std::size_t>(k)]);
    }
    for (int k = 1; k + 1 < n_polygon; ++k) {
      rasteriser.Triangle(projected[0], projected[static_cast<std::size_t>(k)],
                          projected[static_cast<std::size_t>(k + 1)], n_face, context);
    }
  }
}

// Per-plane constants of the row pass.
struct PlaneSetup {
  const GroundPlane* plane = nullptr;
  Eigen::Vector3f n_facing_camera;
  Eigen::Vector3f e1;
  Eigen::Vector3f e2;
  Eigen::Vector3f albedo_a;
  Eigen::Vector3f albedo_b;
  float inv_checker_size = 0.0F;
  float light_numerator = 0.0F;  // n · (light − p) with n facing the camera: one value for every p on the plane
};

PlaneSetup SetUpPlane(const GroundPlane& plane, const Shading& shading) {
  PlaneSetup setup;
  setup.plane = &plane;
  const float norm = plane.n_camera.norm();
  const Eigen::Vector3f n = plane.n_camera / norm;
  // Points of the plane satisfy n · p = d, so n · p has the sign of d everywhere on it.
  setup.n_facing_camera = plane.d_m > 0.0F ? Eigen::Vector3f(-n) : n;
  const Eigen::Vector3f helper =
      std::fabs(n.x()) < 0.9F ? Eigen::Vector3f(1.0F, 0.0F, 0.0F) : Eigen::Vector3f(0.0F, 1.0F, 0.0F);
  setup.e1 = n.cross(helper).normalized();
  setup.e2 = n.cross(setup.e1);
  setup.albedo_a = ToVector(plane.albedo_a);
  setup.albedo_b = ToVector(plane.albedo_b);
  setup.inv_checker_size = 1.0F / plane.checker_size_m;
  // n_facing · p = −|d| / |n| on the plane.
  setup.light_numerator = setup.n_facing_camera.dot(shading.light_camera) + std::fabs(plane.d_m) / norm;
  return setup;
}

void CheckPlane(const GroundPlane& plane, std::size_t index) {
  const float norm = plane.n_camera.norm();
  if (std::isfinite(norm) && norm > 0.0F && std::isfinite(plane.d_m) && std::isfinite(plane.checker_size_m) &&
      plane.checker_size_m > 0.0F) {
    return;
  }
  std::string message = "render: plane ";
  message += std::to_string(index);
  message += ": expected a finite non-zero normal, a finite offset and a positive checker size";
  throw Error(message);
}

// Parity of floor(value) (up to ties at integers), branch-free and without a float-to-int
// conversion: adding 1.5 × 2^23 to value − 0.5 rounds it to an integer whose parity is the
// sum's last mantissa bit. For |value| ≥ 2^22 (points near the horizon) the parity is moot.
inline std::uint32_t FloorParityBits(float value) { return std::bit_cast<std::uint32_t>((value - 0.5F) + 12582912.0F); }

// round(value) for 0 ≤ value ≤ 255 as an integer, without a conversion: the low mantissa
// bits of value + 1.5 × 2^23.
inline std::uint32_t ByteOf(float value) { return std::bit_cast<std::uint32_t>(value + 12582912.0F) & 0xFFU; }

// Row buffers of the finishing pass, reused across rows and calls.
struct RowScratch {
  std::vector<float> z;                // nearest depth so far, +inf where nothing
  std::vector<std::int32_t> plane;     // index of the nearest plane, −1 where an object (or nothing) is nearer
  std::vector<std::int32_t> label;     // that plane's label, −1 where none
  std::vector<float> distance;         // |light − p|², then |light − p|
  std::vector<std::uint32_t> color;    // shaded plane colour, r | g << 8 | b << 16; 0 elsewhere
  std::vector<std::uint16_t> kind;     // 0: an object's pixel (kept), 1: nothing, 2 + k: plane k
  std::vector<std::int32_t> any;       // per plane: whether it is nearest anywhere in the row
  std::vector<Eigen::Vector3f> kind_normals;  // per kind ≥ 1: the normal to write
};

// Fills n pixels of normals with one value, four pixels (three 16-byte stores) at a time.
void FillNormals(Eigen::Vector3f* out, std::size_t n, const Eigen::Vector3f& value) {
  std::array<float, 12> block{};
  for (std::size_t k = 0; k < 4; ++k) {
    block[3 * k] = value.x();
    block[3 * k + 1] = value.y();
    block[3 * k + 2] = value.z();
  }
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) std::memcpy(static_cast<void*>(out + i), block.data(), sizeof block);
  for (; i < n; ++i) out[i] = value;
}

// Intersects the planes and writes the background: every pixel, row by row. Objects' pixels
// are those of cleared rows with a depth; other rows hold stale depth and are not read.
template <bool kFull>
[[gnu::always_inline]] inline void FinishPass(const CameraIntrinsics& intrinsics, const std::vector<PlaneSetup>& planes,
                                              float near_m, const Shading& shading,
                                              const std::vector<std::uint8_t>& row_cleared, RenderedView& view,
                                              RowScratch& row) {
  const int width = view.width_px;
  const auto n_row = static_cast<std::size_t>(width);
  row.z.resize(n_row);
  row.plane.resize(n_row);
  row.label.resize(n_row);
  row.distance.resize(n_row);
  row.color.resize(n_row);
  row.kind.resize(n_row);
  row.any.resize(planes.size());
  row.kind_normals.assign(2 + planes.size(), Eigen::Vector3f::Zero());
  for (std::size_t k = 0; k < planes.size(); ++k) row.kind_normals[2 + k] = planes[k].n_facing_camera;
  float* __restrict const row_z = row.z.data();
  std::int32_t* __restrict const row_plane = row.plane.data();
  std::int32_t* __restrict const row_label = row.label.data();
  float* __restrict const row_distance = row.distance.data();
  std::uint32_t* __restrict const row_color = row.color.data();
  std::uint16_t* __restrict const row_kind = row.kind.data();
  const float inv_fx = 1.0F / intrinsics.fx_px;
  const float inv_fy = 1.0F / intrinsics.fy_px;
  const float rx0 = -intrinsics.cx_px * inv_fx;
  const float infinity = std::numeric_limits<float>::infinity();
  const float light_x = shading.light_camera.x();
  const float light_y = shading.light_camera.y();
  const float light_z = shading.light_camera.z();
  const float ambient = shading.ambient;
  const float light_intensity = shading.light_intensity;
  for (int y = 0; y < view.height_px; ++y) {
    const float ry = (static_cast<float>(y) - intrinsics.cy_px) * inv_fy;
    const std::size_t row_start = view.Index(0, y);
    float* __restrict const depth = view.depth_m.data() + row_start;
    const bool cleared = row_cleared[static_cast<std::size_t>(y)] != 0;
    // One loop for every row buffer (fill_n would be a memset call apiece).
    for (int x = 0; x < width; ++x) {
      row_z[x] = Select(cleared & (depth[x] != 0.0F), depth[x], infinity);
      row_plane[x] = -1;
      if constexpr (kFull) {
        row_label[x] = -1;
        row_color[x] = 0U;
      }
    }
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const PlaneSetup& p = planes[k];
      const Eigen::Vector3f& n = p.plane->n_camera;
      const float denom_row = n.x() * rx0 + n.y() * ry + n.z();
      const float denom_step = n.x() * inv_fx;
      const float d_m = p.plane->d_m;
      const auto plane_index = static_cast<std::int32_t>(k);
      const std::int32_t label = p.plane->label;
      std::int32_t any = 0;
      for (int x = 0; x < width; ++x) {
        const float z = d_m / (denom_row + denom_step * static_cast<float>(x));  // t of the ray, r.z = 1
        const bool nearer = (z >= near_m) & (z < row_z[x]);
        row_z[x] = Select(nearer, z, row_z[x]);
        row_plane[x] = Select(nearer, plane_index, row_plane[x]);
        if constexpr (kFull) row_label[x] = Select(nearer, label, row_label[x]);
        any |= static_cast<std::int32_t>(nearer);
      }
      row.any[k] = any;
    }
    if constexpr (!kFull) {
      // Depth only: the nearest of objects and planes, 0 where nothing.
      for (int x = 0; x < width; ++x) depth[x] = Select(row_z[x] < infinity, row_z[x], 0.0F);
      continue;
    }

    // Shading, plane by plane where the plane is nearest somewhere in the row (a later plane
    // may have taken every pixel an earlier one had: the select keeps what is right).
    for (std::size_t k = 0; k < planes.size(); ++k) {
      if (row.any[k] == 0) continue;
      const PlaneSetup& p = planes[k];
      const float e1_row = (p.e1.x() * rx0 + p.e1.y() * ry + p.e1.z()) * p.inv_checker_size;
      const float e1_step = p.e1.x() * inv_fx * p.inv_checker_size;
      const float e2_row = (p.e2.x() * rx0 + p.e2.y() * ry + p.e2.z()) * p.inv_checker_size;
      const float e2_step = p.e2.x() * inv_fx * p.inv_checker_size;
      const auto plane_index = static_cast<std::int32_t>(k);
      // Lambert: ambient + intensity × numerator / |light − p| where the numerator is positive.
      const float numerator = p.light_numerator;
      const bool lit = numerator > 0.0F;
      if (lit) {
        for (int x = 0; x < width; ++x) {
          const float z = Select(row_plane[x] == plane_index, row_z[x], 1.0F);
          const float lx = light_x - (rx0 + inv_fx * static_cast<float>(x)) * z;
          const float ly = light_y - ry * z;
          const float lz = light_z - z;
          const float distance_sq = lx * lx + ly * ly + lz * lz;
          row_distance[x] = Select(distance_sq > 1e-30F, distance_sq, 1e-30F);
        }
        // Eigen's packet sqrt: std::sqrt in a loop does not vectorise (errno).
        Eigen::Map<Eigen::ArrayXf> distance(row_distance, width);
        distance = distance.sqrt();
      }
      const float lit_scale = lit ? light_intensity * numerator : 0.0F;
      // albedo × factor ≤ 255 everywhere when the brightest albedo at the largest factor
      // (cos = 1) is: then the clamp is skipped.
      const float factor_max = ambient + light_intensity;
      const bool clamp = std::max(p.albedo_a.maxCoeff(), p.albedo_b.maxCoeff()) * factor_max > 255.0F;
      const float limit = clamp ? 255.0F : std::numeric_limits<float>::max();
      const float a_r = p.albedo_a.x();
      const float a_g = p.albedo_a.y();
      const float a_b = p.albedo_a.z();
      const std::uint32_t odd_r = std::bit_cast<std::uint32_t>(p.albedo_b.x() - a_r);  // albedo_b − albedo_a
      const std::uint32_t odd_g = std::bit_cast<std::uint32_t>(p.albedo_b.y() - a_g);
      const std::uint32_t odd_b = std::bit_cast<std::uint32_t>(p.albedo_b.z() - a_b);
      for (int x = 0; x < width; ++x) {
        const auto xf = static_cast<float>(x);
        const bool mine = row_plane[x] == plane_index;
        const float z = Select(mine, row_z[x], 1.0F);
        const float factor = ambient + lit_scale / Select(lit, row_distance[x], 1.0F);
        // 0 or ~0: the checker square's parity as a mask.
        const std::uint32_t odd =
            0U - ((FloorParityBits(z * (e1_row + e1_step * xf)) ^ FloorParityBits(z * (e2_row + e2_step * xf))) & 1U);
        const float r = (a_r + std::bit_cast<float>(odd_r & odd)) * factor;
        const float g = (a_g + std::bit_cast<float>(odd_g & odd)) * factor;
        const float b = (a_b + std::bit_cast<float>(odd_b & odd)) * factor;
        const std::uint32_t packed =
            ByteOf(r < limit ? r : limit) | (ByteOf(g < limit ? g : limit) << 8U) | (ByteOf(b < limit ? b : limit) << 16U);
        row_color[x] = Select(mine, packed, row_color[x]);
      }
    }

    // Depth, labels and the kind of each pixel.
    std::int32_t* __restrict const labels = view.labels.data() + row_start;
    if (cleared) {
      for (int x = 0; x < width; ++x) {
        const std::int32_t k = row_plane[x];
        const bool object = (k < 0) & (depth[x] != 0.0F);
        depth[x] = Select(k >= 0, row_z[x], depth[x]);
        labels[x] = Select(object, labels[x], row_label[x]);
        row_kind[x] = static_cast<std::uint16_t>(Select(k >= 0, k + 2, Select(object, 0, 1)));
      }
    } else {
      for (int x = 0; x < width; ++x) {
        const std::int32_t k = row_plane[x];
        depth[x] = Select(k >= 0, row_z[x], 0.0F);
        labels[x] = row_label[x];
        row_kind[x] = static_cast<std::uint16_t>(Select(k >= 0, k + 2, 1));
      }
    }

    // Normals, in runs of one kind (objects' runs are kept).
    Eigen::Vector3f* const normals = view.normals_camera.data() + row_start;
    for (int x = 0; x < width;) {
      const std::uint16_t kind = row_kind[x];
      int end = x + 1;
      // Four pixels at a time while they all have this kind.
      const std::uint64_t four = 0x0001000100010001ULL * kind;
      std::uint64_t next = 0;
      while (end + 4 <= width && (std::memcpy(&next, row_kind + end, 8), next == four)) end += 4;
      while (end < width && row_kind[end] == kind) ++end;
      if (kind != 0) FillNormals(normals + x, static_cast<std::size_t>(end - x), row.kind_normals[kind]);
      x = end;
    }

    // Colour bytes from the packed colours, objects' pixels kept (a byte loop the compiler
    // vectorises with AVX2).
    std::uint8_t* __restrict const rgb = reinterpret_cast<std::uint8_t*>(view.color.pixels.data() + row_start);
    if (cleared) {
      for (std::size_t x = 0; x < n_row; ++x) {
        const bool keep = row_kind[x] == 0;
        const std::uint32_t c = row_color[x];
        rgb[3 * x] = keep ? rgb[3 * x] : static_cast<std::uint8_t>(c);
        rgb[3 * x + 1] = keep ? rgb[3 * x + 1] : static_cast<std::uint8_t>(c >> 8U);
        rgb[3 * x + 2] = keep ? rgb[3 * x + 2] : static_cast<std::uint8_t>(c >> 16U);
      }
    } else {
      for (std::size_t x = 0; x < n_row; ++x) {
        const std::uint32_t c = row_color[x];
        rgb[3 * x] = static_cast<std::uint8_t>(c);
        rgb[3 * x + 1] = static_cast<std::uint8_t>(c >> 8U);
        rgb[3 * x + 2] = static_cast<std::uint8_t>(c >> 16U);
      }
    }
  }
}

TOUCHTRACK_ROW_CLONES
void FinishPassFull(const CameraIntrinsics& intrinsics, const std::vector<PlaneSetup>& planes, float near_m,
                    const Shading& shading, const std::vector<std::uint8_t>& row_cleared, RenderedView& view,
                    RowScratch& row) {
  FinishPass<true>(intrinsics, planes, near_m, shading, row_cleared, view, row);
}

TOUCHTRACK_ROW_CLONES
void FinishPassDepth(const CameraIntrinsics& intrinsics, const std::vector<PlaneSetup>& planes, float near_m,
                     const Shading& shading, const std::vector<std::uint8_t>& row_cleared, RenderedView& view,
                     RowScratch& row) {
  FinishPass<false>(intrinsics, planes, near_m, shading, row_cleared, view, row);
}

template <bool kFull>
void RenderInto(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
                const std::vector<GroundPlane>& planes, const RenderParams& params, RenderedView& view) {
  if (const std::optional<std::string> problem = intrinsics.Problem()) {
    std::string message = "render: intrinsics: ";
    message += *problem;
    throw Error(message);
  }
  if (!(params.near_m > 0.0F) || !std::isfinite(params.near_m)) {
    throw Error("render: near_m must be a positive finite distance");
  }
  for (std::size_t i = 0; i < objects.size(); ++i) CheckObject(objects[i], i);
  for (std::size_t i = 0; i < planes.size(); ++i) CheckPlane(planes[i], i);

  const int width = intrinsics.width_px;
  const int height = intrinsics.height_px;
  const std::size_t n_pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  view.width_px = width;
  view.height_px = height;
  // Nothing is cleared here: objects clear the depth rows they reach, and the finishing
  // pass writes every other pixel of every buffer.
  view.depth_m.resize(n_pixels);
  if constexpr (kFull) {
    view.normals_camera.resize(n_pixels);
    view.labels.resize(n_pixels);
    view.color.width = width;
    view.color.height = height;
    view.color.pixels.resize(n_pixels);
  } else {
    view.normals_camera.clear();
    view.labels.clear();
    view.color.width = 0;
    view.color.height = 0;
    view.color.pixels.clear();
  }

  Shading shading;
  shading.light_camera = Eigen::Vector3f(params.light_x_m, params.light_y_m, params.light_z_m);
  shading.ambient = params.ambient;
  shading.light_intensity = params.light_intensity;

  thread_local std::vector<std::uint8_t> row_cleared;
  row_cleared.assign(static_cast<std::size_t>(height), 0);
  thread_local ObjectScratch scratch;
  Rasteriser<kFull> rasteriser(intrinsics, shading, Target{view, row_cleared});
  for (const SceneObject& object : objects) RenderObject(intrinsics, object, params.near_m, scratch, rasteriser);

  thread_local std::vector<PlaneSetup> plane_setups;
  thread_local RowScratch row_scratch;
  plane_setups.clear();
  for (const GroundPlane& plane : planes) plane_setups.push_back(SetUpPlane(plane, shading));
  if constexpr (kFull) {
    FinishPassFull(intrinsics, plane_setups, params.near_m, shading, row_cleared, view, row_scratch);
  } else {
    FinishPassDepth(intrinsics, plane_setups, params.near_m, shading, row_cleared, view, row_scratch);
  }
}

}  // namespace

void Render(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
            const std::vector<GroundPlane>& planes, const RenderParams& params, RenderedView& view) {
  RenderInto<true>(intrinsics, objects, planes, params, view);
}

void RenderDepth(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
                 const std::vector<GroundPlane>& planes, const RenderParams& params, RenderedView& view) {
  RenderInto<false>(intrinsics, objects, planes, params, view);
}

}  // namespace touchtrack
