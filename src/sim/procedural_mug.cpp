// The procedural mug: a surface of revolution (outer bottom, outer wall, rim, inner wall,
// inner floor) and a handle tube along half an ellipse in the xz-plane, on +x.
#include "touchtrack/sim/procedural_mug.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "sim/shape_checks.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

class MeshBuilder {
 public:
  explicit MeshBuilder(Rgb8 color) : color_(color) {}

  int AddVertex(const Eigen::Vector3f& p_model, const Eigen::Vector3f& n_model) {
    mesh_.vertices.push_back(p_model);
    mesh_.normals.push_back(n_model.normalized());
    mesh_.colors.push_back(color_);
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }

  // Adds the triangle wound counter-clockwise seen from the side its vertex normals face.
  void AddTriangle(int a, int b, int c) {
    const auto at = [this](int i) -> const Eigen::Vector3f& { return mesh_.vertices[static_cast<std::size_t>(i)]; };
    const auto normal = [this](int i) -> const Eigen::Vector3f& { return mesh_.normals[static_cast<std::size_t>(i)]; };
    const Eigen::Vector3f geometric = (at(b) - at(a)).cross(at(c) - at(a));
    const Eigen::Vector3f outward = normal(a) + normal(b) + normal(c);
    if (geometric.dot(outward) >= 0.0F) mesh_.faces.emplace_back(a, b, c);
    else mesh_.faces.emplace_back(a, c, b);
  }

  // Quad a-b-c-d (in order around it) as two triangles.
  void AddQuad(int a, int b, int c, int d) {
    AddTriangle(a, b, c);
    AddTriangle(a, c, d);
  }

  [[nodiscard]] const Mesh& Peek() const { return mesh_; }
  Mesh Take() { return std::move(mesh_); }

 private:
  Rgb8 color_;
  Mesh mesh_;
};

// Ring positions are computed in one place so that rings shared by two parts (at a
// crease, with different normals) have bit-identical positions.
struct Revolution {
  int n_segments;
  std::vector<float> cos_phi;
  std::vector<float> sin_phi;

  explicit Revolution(int n) : n_segments(n), cos_phi(static_cast<std::size_t>(n)), sin_phi(static_cast<std::size_t>(n)) {
    for (int j = 0; j < n; ++j) {
      const float phi = 2.0F * kPi * static_cast<float>(j) / static_cast<float>(n);
      cos_phi[static_cast<std::size_t>(j)] = std::cos(phi);
      sin_phi[static_cast<std::size_t>(j)] = std::sin(phi);
    }
  }
  [[nodiscard]] Eigen::Vector3f Point(int j, float radius_m, float z_m) const {
    return {radius_m * cos_phi[static_cast<std::size_t>(j)], radius_m * sin_phi[static_cast<std::size_t>(j)], z_m};
  }
  [[nodiscard]] Eigen::Vector3f Radial(int j) const {
    return {cos_phi[static_cast<std::size_t>(j)], sin_phi[static_cast<std::size_t>(j)], 0.0F};
  }
};

// A flat disc (normal ±z) of rings from the centre out to radius_m.
void AddDisc(MeshBuilder& builder, const Revolution& rev, float radius_m, float z_m, const Eigen::Vector3f& normal,
             int n_rings) {
  const int centre = builder.AddVertex({0.0F, 0.0F, z_m}, normal);
  std::vector<int> previous;
  for (int k = 1; k <= n_rings; ++k) {
    // The outermost ring uses radius_m itself, so it matches the wall's ring exactly.
    const float r = k == n_rings ? radius_m : radius_m * static_cast<float>(k) / static_cast<float>(n_rings);
    std::vector<int> ring(static_cast<std::size_t>(rev.n_segments));
    for (int j = 0; j < rev.n_segments; ++j) ring[static_cast<std::size_t>(j)] = builder.AddVertex(rev.Point(j, r, z_m), normal);
    for (int j = 0; j < rev.n_segments; ++j) {
      const auto j0 = static_cast<std::size_t>(j);
      const auto j1 = static_cast<std::size_t>((j + 1) % rev.n_segments);
      if (previous.empty()) builder.AddTriangle(centre, ring[j0], ring[j1]);
      else builder.AddQuad(previous[j0], ring[j0], ring[j1], previous[j1]);
    }
    previous = std::move(ring);
  }
}

// A cylindrical wall of radius_m from z0_m to z1_m; normal_sign +1 faces away from the axis.
void AddWall(MeshBuilder& builder, const Revolution& rev, float radius_m, float z0_m, float z1_m, float normal_sign,
             int n_rings) {
  std::vector<int> previous;
  for (int k = 0; k <= n_rings; ++k) {
    const float z = k == n_rings ? z1_m : z0_m + (z1_m - z0_m) * static_cast<float>(k) / static_cast<float>(n_rings);
    std::vector<int> ring(static_cast<std::size_t>(rev.n_segments));
    for (int j = 0; j < rev.n_segments; ++j) {
      ring[static_cast<std::size_t>(j)] = builder.AddVertex(rev.Point(j, radius_m, z), normal_sign * rev.Radial(j));
    }
    if (!previous.empty()) {
      for (int j = 0; j < rev.n_segments; ++j) {
        const auto j0 = static_cast<std::size_t>(j);
        const auto j1 = static_cast<std::size_t>((j + 1) % rev.n_segments);
        builder.AddQuad(previous[j0], previous[j1], ring[j1], ring[j0]);
      }
    }
    previous = std::move(ring);
  }
}

// The flat annulus between inner_m and outer_m at z_m, facing +z.
void AddRim(MeshBuilder& builder, const Revolution& rev, float inner_m, float outer_m, float z_m) {
  const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  std::vector<int> inner(static_cast<std::size_t>(rev.n_segments));
  std::vector<int> outer(static_cast<std::size_t>(rev.n_segments));
  for (int j = 0; j < rev.n_segments; ++j) {
    inner[static_cast<std::size_t>(j)] = builder.AddVertex(rev.Point(j, inner_m, z_m), up);
    outer[static_cast<std::size_t>(j)] = builder.AddVertex(rev.Point(j, outer_m, z_m), up);
  }
  for (int j = 0; j < rev.n_segments; ++j) {
    const auto j0 = static_cast<std::size_t>(j);
    const auto j1 = static_cast<std::size_t>((j + 1) % rev.n_segments);
    builder.AddQuad(inner[j0], outer[j0], outer[j1], inner[j1]);
  }
}

// Rings needed for a length at roughly the given vertex spacing.
int RingsFor(float length_m, float spacing_m) {
  return std::max(1, static_cast<int>(std::ceil(length_m / spacing_m - 1e-3F)));
}

// The handle: a tube of radius r around the half ellipse
//   c(t) = (x0 + a cos t, 0, zc + b sin t), t in [-pi/2, pi/2],
// whose ends (tangent along x) are capped inside the wall at x = x0.
void AddHandle(MeshBuilder& builder, const MugParams& params, float x0_m, float a_m, float b_m) {
  const float r = params.handle_tube_radius_m;
  const float zc = params.handle_centre_height_m;
  const int n_along = params.n_handle_segments;
  const int n_around = params.n_tube_segments;
  const Eigen::Vector3f side = Eigen::Vector3f::UnitY();
  std::vector<std::vector<int>> rings;
  std::vector<Eigen::Vector3f> centres;
  std::vector<Eigen::Vector3f> tangents;
  for (int i = 0; i <= n_along; ++i) {
    const float t = -0.5F * kPi + kPi * static_cast<float>(i) / static_cast<float>(n_along);
    const Eigen::Vector3f centre(x0_m + a_m * std::cos(t), 0.0F, zc + b_m * std::sin(t));
    const Eigen::Vector3f tangent = Eigen::Vector3f(-a_m * std::sin(t), 0.0F, b_m * std::cos(t)).normalized();
    const Eigen::Vector3f in_plane = tangent.cross(side).normalized();  // perpendicular to the tangent, in xz
    std::vector<int> ring(static_cast<std::size_t>(n_around));
    for (int k = 0; k < n_around; ++k) {
      const float phi = 2.0F * kPi * static_cast<float>(k) / static_cast<float>(n_around);
      const Eigen::Vector3f n = std::cos(phi) * in_plane + std::sin(phi) * side;
      ring[static_cast<std::size_t>(k)] = builder.AddVertex(centre + r * n, n);
    }
    rings.push_back(std::move(ring));
    centres.push_back(centre);
    tangents.push_back(tangent);
  }
  for (int i = 0; i < n_along; ++i) {
    const std::vector<int>& lo = rings[static_cast<std::size_t>(i)];
    const std::vector<int>& hi = rings[static_cast<std::size_t>(i + 1)];
    for (int k = 0; k < n_around; ++k) {
      const auto k0 = static_cast<std::size_t>(k);
      const auto k1 = static_cast<std::size_t>((k + 1) % n_around);
      builder.AddQuad(lo[k0], lo[k1], hi[k1], hi[k0]);
    }
  }
  // Flat caps, their own vertices (a sharp crease), facing out of the tube's ends.
  for (const int end : {0, n_along}) {
    const Eigen::Vector3f outward = end == 0 ? Eigen::Vector3f(-tangents.front()) : tangents.back();
    const int centre = builder.AddVertex(centres[static_cast<std::size_t>(end)], outward);
    std::vector<int> cap(static_cast<std::size_t>(n_around));
    for (int k = 0; k < n_around; ++k) {
      const int tube_vertex = rings[static_cast<std::size_t>(end)][static_cast<std::size_t>(k)];
      const Eigen::Vector3f p = builder.Peek().vertices[static_cast<std::size_t>(tube_vertex)];  // a copy
      cap[static_cast<std::size_t>(k)] = builder.AddVertex(p, outward);
    }
    for (int k = 0; k < n_around; ++k) {
      builder.AddTriangle(centre, cap[static_cast<std::size_t>(k)], cap[static_cast<std::size_t>((k + 1) % n_around)]);
    }
  }
}

std::string Text(float value) { return sim_detail::NumberText(value); }
void Check(bool ok, const std::string& what) { sim_detail::Require(ok, MugParams::kStage, what); }

}  // namespace

Mesh MakeMug(const MugParams& params) {
  const float radius = 0.5F * params.outer_diameter_m;
  const float inner_radius = radius - params.wall_thickness_m;
  const float height = params.height_m;
  const float floor_z = params.bottom_thickness_m;
  const float r_tube = params.handle_tube_radius_m;
  Check(inner_radius > 0.0F, "wall_thickness_m " + Text(params.wall_thickness_m) +
                                 " is not less than the outer radius " + Text(radius) + "; expected a thinner wall");
  Check(floor_z < height, "bottom_thickness_m " + Text(floor_z) + " is not less than height_m " + Text(height) +
                              "; expected a thinner bottom");
  // The handle's ends sit in the middle of the wall; its outer surface reaches handle_reach_m
  // beyond the outer wall.
  const float x0 = radius - 0.5F * params.wall_thickness_m;
  const float a = params.handle_reach_m + 0.5F * params.wall_thickness_m - r_tube;
  const float b = 0.5F * params.handle_height_m;
  Check(a > r_tube, "handle_reach_m " + Text(params.handle_reach_m) + " leaves no room for a handle of tube radius " +
                        Text(r_tube) + "; expected a reach above twice the tube radius");
  Check(b > r_tube, "handle_height_m " + Text(params.handle_height_m) + " is less than the handle's tube diameter " +
                        Text(2.0F * r_tube) + "; expected a taller handle");
  Check(params.handle_centre_height_m - b - r_tube >= floor_z && params.handle_centre_height_m + b + r_tube <= height,
        "the handle (centre at " + Text(params.handle_centre_height_m) + " m, " + Text(params.handle_height_m) +
            " m tall) does not fit between the inner floor and the rim; expected it on the wall");

  const Rgb8 color{static_cast<std::uint8_t>(std::clamp(params.color_r, 0, 255)),
                   static_cast<std::uint8_t>(std::clamp(params.color_g, 0, 255)),
                   static_cast<std::uint8_t>(std::clamp(params.color_b, 0, 255))};
  MeshBuilder builder(color);
  const Revolution rev(params.n_segments);
  const float spacing = 2.0F * kPi * radius / static_cast<float>(params.n_segments);  // vertex spacing along the rim

  AddDisc(builder, rev, radius, 0.0F, -Eigen::Vector3f::UnitZ(), RingsFor(radius, spacing));
  AddWall(builder, rev, radius, 0.0F, height, 1.0F, RingsFor(height, spacing));
  AddRim(builder, rev, inner_radius, radius, height);
  AddWall(builder, rev, inner_radius, floor_z, height, -1.0F, RingsFor(height - floor_z, spacing));
  AddDisc(builder, rev, inner_radius, floor_z, Eigen::Vector3f::UnitZ(), RingsFor(inner_radius, spacing));
  AddHandle(builder, params, x0, a, b);
  return builder.Take();
}

}  // namespace touchtrack
