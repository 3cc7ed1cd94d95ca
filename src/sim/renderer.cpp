// The CPU rasteriser (renderer.h). Objects first: each triangle is clipped against the
// near plane in the camera frame, projected and scanned over the pixel centres of its
// bounding box with edge functions (a top-left fill rule breaks ties), depth-tested on z
// interpolated perspective-correctly (1/z is affine in the image). Then one pass over
// every pixel, row by row, intersects the planes, keeps the nearer surface and writes the
// background where nothing was hit, so each buffer is cleared only where it is not drawn.
#include "touchtrack/sim/renderer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "touchtrack/core/error.h"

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
};

struct ObjectContext {
  const SceneObject* object = nullptr;
  bool interpolate_normals = false;
  bool interpolate_colors = false;
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero();
};

class Rasteriser {
 public:
  Rasteriser(const CameraIntrinsics& intrinsics, const Shading& shading, RenderedView& view)
      : intrinsics_(intrinsics), shading_(shading), view_(view),
        inv_fx_(1.0F / intrinsics.fx_px), inv_fy_(1.0F / intrinsics.fy_px) {}

  // Rasterises one projected triangle with the (camera-facing) face normal `n_face`.
  void Triangle(const RasterVertex& v0, const RasterVertex& v1, const RasterVertex& v2,
                const Eigen::Vector3f& n_face, const ObjectContext& object) {
    const float min_x = std::min({v0.x_px, v1.x_px, v2.x_px});
    const float max_x = std::max({v0.x_px, v1.x_px, v2.x_px});
    const float min_y = std::min({v0.y_px, v1.y_px, v2.y_px});
    const float max_y = std::max({v0.y_px, v1.y_px, v2.y_px});
    if (!std::isfinite(min_x + max_x + min_y + max_y)) return;
    const auto last_x = static_cast<float>(intrinsics_.width_px - 1);
    const auto last_y = static_cast<float>(intrinsics_.height_px - 1);
    const float x_begin = std::max(0.0F, std::ceil(min_x));
    const float x_end = std::min(last_x, std::floor(max_x));
    const float y_begin = std::max(0.0F, std::ceil(min_y));
    const float y_end = std::min(last_y, std::floor(max_y));
    if (x_begin > x_end || y_begin > y_end) return;  // outside the image or between pixel centres

    const double area = (static_cast<double>(v1.x_px) - v0.x_px) * (static_cast<double>(v2.y_px) - v0.y_px) -
                        (static_cast<double>(v1.y_px) - v0.y_px) * (static_cast<double>(v2.x_px) - v0.x_px);
    if (area == 0.0) return;
    const double orientation = area > 0.0 ? 1.0 : -1.0;
    // Edge k is opposite vertex k: its value is proportional to vertex k's barycentric.
    std::array<EdgeFunction, 3> edges;
    edges[0].Set(v1, v2, orientation);
    edges[1].Set(v2, v0, orientation);
    edges[2].Set(v0, v1, orientation);

    const int x0 = static_cast<int>(x_begin);
    const int x1 = static_cast<int>(x_end);
    const int y0 = static_cast<int>(y_begin);
    const int y1 = static_cast<int>(y_end);
    const float w0 = v0.inv_z;
    const float w1 = v1.inv_z;
    const float w2 = v2.inv_z;
    for (int y = y0; y <= y1; ++y) {
      const auto yd = static_cast<double>(y);
      const double row0 = edges[0].RowTerm(yd);
      const double row1 = edges[1].RowTerm(yd);
      const double row2 = edges[2].RowTerm(yd);
      const std::size_t row_start = view_.Index(0, y);
      for (int x = x0; x <= x1; ++x) {
        const auto xd = static_cast<double>(x);
        const double e0 = edges[0].Value(row0, xd);
        if (!edges[0].Inside(e0)) continue;
        const double e1 = edges[1].Value(row1, xd);
        if (!edges[1].Inside(e1)) continue;
        const double e2 = edges[2].Value(row2, xd);
        if (!edges[2].Inside(e2)) continue;
        const double inv_sum = 1.0 / (e0 + e1 + e2);
        const auto l0 = static_cast<float>(e0 * inv_sum);
        const auto l1 = static_cast<float>(e1 * inv_sum);
        const auto l2 = static_cast<float>(e2 * inv_sum);
        const float inv_z = l0 * w0 + l1 * w1 + l2 * w2;
        if (!(inv_z > 0.0F)) continue;
        const float z = 1.0F / inv_z;
        const std::size_t i = row_start + static_cast<std::size_t>(x);
        float& depth = view_.depth_m[i];
        if (depth != 0.0F && !(z < depth)) continue;
        depth = z;

        const Eigen::Vector3f p_camera((static_cast<float>(x) - intrinsics_.cx_px) * inv_fx_ * z,
                                       (static_cast<float>(y) - intrinsics_.cy_px) * inv_fy_ * z, z);
        // Perspective-correct weights of the corners' attributes.
        const float q0 = l0 * w0 * z;
        const float q1 = l1 * w1 * z;
        const float q2 = l2 * w2 * z;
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
    }
  }

 private:
  const CameraIntrinsics& intrinsics_;
  const Shading& shading_;
  RenderedView& view_;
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

void RenderObject(const CameraIntrinsics& intrinsics, const SceneObject& object, float near_m,
                  ObjectScratch& scratch, Rasteriser& rasteriser) {
  const Mesh& mesh = *object.mesh;
  ObjectContext context;
  context.object = &object;
  context.interpolate_normals = mesh.HasNormals();
  context.interpolate_colors = mesh.HasColors();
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
    if (a_in && b_in && c_in) {
      // Cheap rejection before the normal: no pixel centre inside the bounding box.
      const float min_x = std::min({ra.x_px, rb.x_px, rc.x_px});
      const float max_x = std::max({ra.x_px, rb.x_px, rc.x_px});
      const float min_y = std::min({ra.y_px, rb.y_px, rc.y_px});
      const float max_y = std::max({ra.y_px, rb.y_px, rc.y_px});
      if (std::ceil(min_x) > std::floor(max_x) || std::ceil(min_y) > std::floor(max_y)) continue;
    }
    Eigen::Vector3f n_face = (b - a).cross(c - a);
    const float norm = n_face.norm();
    if (!(norm > 0.0F)) continue;  // degenerate
    n_face /= norm;
    if (n_face.dot(a) > 0.0F) n_face = -n_face;  // n · p is one value over the face's plane

    if (a_in && b_in && c_in) {
      rasteriser.Triangle(ra, rb, rc, n_face, context);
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
};

PlaneSetup SetUpPlane(const GroundPlane& plane) {
  PlaneSetup setup;
  setup.plane = &plane;
  const Eigen::Vector3f n = plane.n_camera.normalized();
  // Points of the plane satisfy n · p = d, so n · p has the sign of d everywhere on it.
  setup.n_facing_camera = plane.d_m > 0.0F ? Eigen::Vector3f(-n) : n;
  const Eigen::Vector3f helper =
      std::fabs(n.x()) < 0.9F ? Eigen::Vector3f(1.0F, 0.0F, 0.0F) : Eigen::Vector3f(0.0F, 1.0F, 0.0F);
  setup.e1 = n.cross(helper).normalized();
  setup.e2 = n.cross(setup.e1);
  setup.albedo_a = ToVector(plane.albedo_a);
  setup.albedo_b = ToVector(plane.albedo_b);
  setup.inv_checker_size = 1.0F / plane.checker_size_m;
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

// c ? a : b without a branch: GCC does not if-convert float selects under -ftrapping-math,
// so a loop with `?:` on floats would not vectorise; a select of bits does.
inline float Select(bool c, float a, float b) {
  const std::uint32_t mask = 0U - static_cast<std::uint32_t>(c);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}

// Parity of floor(value), branch-free and without a float-to-int conversion (which does
// not vectorise under -ftrapping-math): adding 1.5 × 2^23 rounds to an integer whose parity
// is the sum's last mantissa bit. |value| ≥ 4e6 (and NaN) saturate; their parity is moot.
inline std::uint32_t FloorParity(float value) {
  const float upper = Select(value < 4e6F, value, 4e6F);
  const float clamped = Select(upper > -4e6F, upper, -4e6F);
  const float shifted = clamped + 12582912.0F;
  const float rounded = shifted - 12582912.0F;
  return (std::bit_cast<std::uint32_t>(shifted) ^ static_cast<std::uint32_t>(rounded > clamped)) & 1U;
}

// Row buffers of the finishing pass, reused across rows and calls.
struct RowScratch {
  std::vector<float> z;        // nearest depth so far, +inf where nothing
  std::vector<int> plane;      // index of the nearest plane, −1 where an object (or nothing) is nearer
  std::vector<float> factor;   // shading factor of the nearest plane
  std::vector<std::uint32_t> odd;  // checker parity of the nearest plane
  std::vector<float> cosine;   // n · (light − p), then divided by |light − p|
  std::vector<float> distance; // |light − p|², then |light − p|
};

// Intersects the planes and writes the background: every pixel, row by row. The loops over
// a row are branch-free so that they vectorise; along a row, with r = Unproject(x, y, 1),
// n · r, r · e1 and r · e2 are affine in x.
void FinishPass(const CameraIntrinsics& intrinsics, const std::vector<PlaneSetup>& planes, float near_m,
                const Shading& shading, RenderedView& view, RowScratch& row) {
  const int width = view.width_px;
  const auto n_row = static_cast<std::size_t>(width);
  row.z.resize(n_row);
  row.plane.resize(n_row);
  row.factor.resize(n_row);
  row.odd.resize(n_row);
  row.cosine.resize(n_row);
  row.distance.resize(n_row);
  float* __restrict const row_z = row.z.data();
  int* __restrict const row_plane = row.plane.data();
  float* __restrict const row_factor = row.factor.data();
  std::uint32_t* __restrict const row_odd = row.odd.data();
  float* __restrict const row_cosine = row.cosine.data();
  float* __restrict const row_distance = row.distance.data();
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
    const float* __restrict const depth = view.depth_m.data() + row_start;
    if (!planes.empty()) {
      for (int x = 0; x < width; ++x) {
        const float depth_m = depth[x];
        row_z[x] = Select(depth_m == 0.0F, infinity, depth_m);
        row_plane[x] = -1;
      }
    }
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const PlaneSetup& p = planes[k];
      const Eigen::Vector3f& n = p.plane->n_camera;
      const float denom_row = n.x() * rx0 + n.y() * ry + n.z();
      const float denom_step = n.x() * inv_fx;
      const float d_m = p.plane->d_m;
      const int plane_index = static_cast<int>(k);
      for (int x = 0; x < width; ++x) {
        const float z = d_m / (denom_row + denom_step * static_cast<float>(x));  // t of the ray, r.z = 1
        const bool nearer = (z >= near_m) & (z < row_z[x]);
        row_z[x] = Select(nearer, z, row_z[x]);
        row_plane[x] = nearer ? plane_index : row_plane[x];
      }
    }
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const PlaneSetup& p = planes[k];
      const float e1_row = (p.e1.x() * rx0 + p.e1.y() * ry + p.e1.z()) * p.inv_checker_size;
      const float e1_step = p.e1.x() * inv_fx * p.inv_checker_size;
      const float e2_row = (p.e2.x() * rx0 + p.e2.y() * ry + p.e2.z()) * p.inv_checker_size;
      const float e2_step = p.e2.x() * inv_fx * p.inv_checker_size;
      const float nx = p.n_facing_camera.x();
      const float ny = p.n_facing_camera.y();
      const float nz = p.n_facing_camera.z();
      const int plane_index = static_cast<int>(k);
      for (int x = 0; x < width; ++x) {
        const auto xf = static_cast<float>(x);
        const float z_nearest = row_z[x];
        const float z = Select(row_plane[x] == plane_index, z_nearest, 1.0F);
        const float lx = light_x - (rx0 + inv_fx * xf) * z;
        const float ly = light_y - ry * z;
        const float lz = light_z - z;
        const float distance_sq = lx * lx + ly * ly + lz * lz;
        row_distance[x] = Select(distance_sq > 1e-30F, distance_sq, 1e-30F);
        row_cosine[x] = nx * lx + ny * ly + nz * lz;
      }
      // Eigen's packet sqrt: std::sqrt in a loop does not vectorise (errno).
      Eigen::Map<Eigen::ArrayXf> distance(row_distance, width);
      distance = distance.sqrt();
      for (int x = 0; x < width; ++x) {
        const auto xf = static_cast<float>(x);
        const bool mine = row_plane[x] == plane_index;
        const float z_nearest = row_z[x];
        const float z = Select(mine, z_nearest, 1.0F);
        const float cosine = row_cosine[x] / row_distance[x];
        const float factor = ambient + light_intensity * Select(cosine > 0.0F, cosine, 0.0F);
        const std::uint32_t odd = FloorParity(z * (e1_row + e1_step * xf)) ^ FloorParity(z * (e2_row + e2_step * xf));
        const float factor_before = row_factor[x];
        const std::uint32_t odd_before = row_odd[x];
        row_factor[x] = Select(mine, factor, factor_before);
        const std::uint32_t mine_mask = 0U - static_cast<std::uint32_t>(mine);
        row_odd[x] = (odd & mine_mask) | (odd_before & ~mine_mask);
      }
    }
    for (int x = 0; x < width; ++x) {
      const std::size_t i = row_start + static_cast<std::size_t>(x);
      const int k = planes.empty() ? -1 : row_plane[x];
      if (k >= 0) {
        const PlaneSetup& p = planes[static_cast<std::size_t>(k)];
        const Eigen::Vector3f& albedo = row_odd[x] != 0 ? p.albedo_b : p.albedo_a;
        const float factor = row_factor[x];
        const auto channel = [factor](float a) {
          return static_cast<std::uint8_t>(std::min(255.0F, a * factor) + 0.5F);
        };
        view.depth_m[i] = row_z[x];
        view.normals_camera[i] = p.n_facing_camera;
        view.labels[i] = p.plane->label;
        view.color.pixels[i] = Rgb8{channel(albedo.x()), channel(albedo.y()), channel(albedo.z())};
      } else if (depth[x] == 0.0F) {
        view.normals_camera[i].setZero();
        view.labels[i] = -1;
        view.color.pixels[i] = Rgb8{0, 0, 0};
      }
    }
  }
}

}  // namespace

void Render(const CameraIntrinsics& intrinsics, const std::vector<SceneObject>& objects,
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
  // Only depth is cleared; the finishing pass writes every pixel nothing was drawn on.
  view.depth_m.assign(n_pixels, 0.0F);
  view.normals_camera.resize(n_pixels);
  view.labels.resize(n_pixels);
  view.color.width = width;
  view.color.height = height;
  view.color.pixels.resize(n_pixels);

  Shading shading;
  shading.light_camera = Eigen::Vector3f(params.light_x_m, params.light_y_m, params.light_z_m);
  shading.ambient = params.ambient;
  shading.light_intensity = params.light_intensity;

  thread_local ObjectScratch scratch;
  Rasteriser rasteriser(intrinsics, shading, view);
  for (const SceneObject& object : objects) RenderObject(intrinsics, object, params.near_m, scratch, rasteriser);

  thread_local std::vector<PlaneSetup> plane_setups;
  thread_local RowScratch row_scratch;
  plane_setups.clear();
  for (const GroundPlane& plane : planes) plane_setups.push_back(SetUpPlane(plane));
  FinishPass(intrinsics, plane_setups, params.near_m, shading, view, row_scratch);
}

}  // namespace touchtrack
