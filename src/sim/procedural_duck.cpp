// The procedural duck: a smooth union of four implicit parts (body, head, beak, tail),
// cut flat at z = 0 and meshed as one star-shaped UV sphere seen from a centre inside the
// body: along each ray of the sphere the vertex sits at the surface's outermost crossing.
#include "touchtrack/sim/procedural_duck.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/shape_checks.h"
#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr Rgb8 kEyeColor{30, 25, 20};

// An ellipsoid with semi-axes `semi` along the axes of `frame` (columns) around `centre`.
struct Ellipsoid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d semi = Eigen::Vector3d::Ones();

  // Approximate signed distance (exact on the surface and for spheres; Quilez' bound-like
  // estimate k0 (k0 - 1) / k1 elsewhere).
  [[nodiscard]] double Distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = frame.transpose() * (p - centre);
    const double k0 = q.cwiseQuotient(semi).norm();
    const double k1 = q.cwiseQuotient(semi.cwiseProduct(semi)).norm();
    if (k1 < 1e-12) return -semi.minCoeff();
    return k0 * (k0 - 1.0) / k1;
  }

  // Half the extent of the ellipsoid along each model axis.
  [[nodiscard]] Eigen::Vector3d HalfExtent() const {
    Eigen::Vector3d half;
    for (int axis = 0; axis < 3; ++axis) half[axis] = frame.row(axis).transpose().cwiseProduct(semi).norm();
    return half;
  }
};

// Polynomial smooth minimum with blend radius k (plain min for k = 0).
double SmoothMin(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

struct DuckShape {
  Ellipsoid body;
  Ellipsoid head;
  Ellipsoid beak;
  Ellipsoid tail;
  double blend_m = 0.0;
  std::array<Eigen::Vector3d, 2> eyes;

  // Negative inside the (uncut) duck.
  [[nodiscard]] double Distance(const Eigen::Vector3d& p) const {
    double d = SmoothMin(body.Distance(p), head.Distance(p), blend_m);
    d = SmoothMin(d, beak.Distance(p), 0.5 * blend_m);
    return SmoothMin(d, tail.Distance(p), 0.5 * blend_m);
  }
  [[nodiscard]] bool IsBeak(const Eigen::Vector3d& p) const {
    const double beak_d = beak.Distance(p);
    return beak_d < body.Distance(p) && beak_d < head.Distance(p) && beak_d < tail.Distance(p);
  }
};

std::string Text(double value) { return sim_detail::NumberText(value); }
void Check(bool ok, const std::string& what) { sim_detail::Require(ok, DuckParams::kStage, what); }
void CheckPositive(float value, const char* name) { sim_detail::RequirePositiveLength(value, DuckParams::kStage, name); }

Rgb8 ColorOf(int r, int g, int b) {
  return {static_cast<std::uint8_t>(std::clamp(r, 0, 255)), static_cast<std::uint8_t>(std::clamp(g, 0, 255)),
          static_cast<std::uint8_t>(std::clamp(b, 0, 255))};
}

DuckShape ShapeOf(const DuckParams& params) {
  DuckShape shape;
  const double body_semi_z = 0.5 * (static_cast<double>(params.body_height_m) + params.bottom_cut_m);
  shape.body.centre = Eigen::Vector3d(0.0, 0.0, params.body_height_m - body_semi_z);
  shape.body.semi = Eigen::Vector3d(0.5 * params.body_length_m, 0.5 * params.body_width_m, body_semi_z);

  const double head_r = params.head_radius_m;
  shape.head.centre = Eigen::Vector3d(params.head_forward_m, 0.0, params.head_centre_height_m);
  shape.head.semi = Eigen::Vector3d::Constant(head_r);

  // The beak's root is inside the head's front, its tip beak_length_m beyond it.
  const double beak_l = params.beak_length_m;
  shape.beak.centre = shape.head.centre + Eigen::Vector3d(head_r + 0.4 * beak_l, 0.0, -0.25 * head_r);
  shape.beak.semi = Eigen::Vector3d(0.6 * beak_l, 0.5 * params.beak_width_m, 0.5 * params.beak_thickness_m);

  // The tail's root is just under the body's surface on its back, at 80 % of the half
  // length; the tail points backwards and up.
  const double half_l = 0.5 * params.body_length_m;
  const double root_x = -0.8 * half_l;
  const double surface_fraction = std::sqrt(1.0 - 0.64);  // body's top at root_x, as a fraction of the semi-axis
  const Eigen::Vector3d root(root_x, 0.0, shape.body.centre.z() + (surface_fraction - 0.15) * body_semi_z);
  const double angle = static_cast<double>(params.tail_angle_deg) * kPi / 180.0;
  const Eigen::Vector3d along(-std::cos(angle), 0.0, std::sin(angle));
  const Eigen::Vector3d across(std::sin(angle), 0.0, std::cos(angle));  // in the xz-plane, perpendicular to along
  shape.tail.frame.col(0) = along;
  shape.tail.frame.col(1) = Eigen::Vector3d::UnitY();
  shape.tail.frame.col(2) = across;
  shape.tail.centre = root + 0.5 * static_cast<double>(params.tail_length_m) * along;
  shape.tail.semi = Eigen::Vector3d(0.5 * params.tail_length_m, 0.5 * params.tail_width_m, 0.5 * params.tail_thickness_m);

  shape.blend_m = params.blend_radius_m;
  // Eyes on the head's sphere, 50° to either side of forward and 20° up.
  const double azimuth = 50.0 * kPi / 180.0;
  const double elevation = 20.0 * kPi / 180.0;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth), sign * std::cos(elevation) * std::sin(azimuth),
                                    std::sin(elevation));
    shape.eyes[static_cast<std::size_t>(side)] = shape.head.centre + head_r * direction;
  }
  return shape;
}

void CheckParams(const DuckParams& params) {
  CheckPositive(params.body_length_m, "body_length_m");
  CheckPositive(params.body_width_m, "body_width_m");
  CheckPositive(params.body_height_m, "body_height_m");
  CheckPositive(params.head_radius_m, "head_radius_m");
  CheckPositive(params.beak_length_m, "beak_length_m");
  CheckPositive(params.beak_width_m, "beak_width_m");
  CheckPositive(params.beak_thickness_m, "beak_thickness_m");
  CheckPositive(params.tail_length_m, "tail_length_m");
  CheckPositive(params.tail_width_m, "tail_width_m");
  CheckPositive(params.tail_thickness_m, "tail_thickness_m");
  Check(std::isfinite(params.bottom_cut_m) && params.bottom_cut_m >= 0.0F && params.bottom_cut_m < params.body_height_m,
        "bottom_cut_m " + Text(params.bottom_cut_m) + " is not in [0, body_height_m = " + Text(params.body_height_m) +
            "); expected a cut that leaves some body above the floor");
  Check(std::isfinite(params.tail_angle_deg) && params.tail_angle_deg >= 0.0F && params.tail_angle_deg <= 80.0F,
        "tail_angle_deg " + Text(params.tail_angle_deg) + " is not in [0, 80]");
  Check(std::isfinite(params.blend_radius_m) && params.blend_radius_m >= 0.0F,
        "blend_radius_m " + Text(params.blend_radius_m) + " is negative; expected 0 or more");
  Check(std::isfinite(params.eye_radius_m) && params.eye_radius_m >= 0.0F,
        "eye_radius_m " + Text(params.eye_radius_m) + " is negative; expected 0 or more");
  Check(std::isfinite(params.head_forward_m) && std::isfinite(params.head_centre_height_m),
        "the head's position is not finite");
  Check(params.n_segments >= 8, "n_segments " + Text(params.n_segments) + " is less than 8");
  Check(params.n_rings >= 4, "n_rings " + Text(params.n_rings) + " is less than 4");
  // The head must sit on the body (the star-shaped construction fills what the body's
  // centre cannot see, so a detached head would become a cone).
  const DuckShape shape = ShapeOf(params);
  Check(shape.body.Distance(shape.head.centre) < 0.5 * params.head_radius_m,
        "the head (centre at x " + Text(params.head_forward_m) + " m, z " + Text(params.head_centre_height_m) +
            " m, radius " + Text(params.head_radius_m) + " m) is not sunk into the body; expected its centre within " +
            "half a head radius of the body's surface");
}

// Largest distance from `centre` to any point of the duck's parts (with the blend).
double ReachFrom(const DuckShape& shape, const Eigen::Vector3d& centre) {
  double reach = 0.0;
  for (const Ellipsoid* part : {&shape.body, &shape.head, &shape.beak, &shape.tail}) {
    const Eigen::Vector3d half = part->HalfExtent();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d sign((corner & 1) != 0 ? 1.0 : -1.0, (corner & 2) != 0 ? 1.0 : -1.0,
                                 (corner & 4) != 0 ? 1.0 : -1.0);
      reach = std::max(reach, (part->centre + sign.cwiseProduct(half) - centre).norm());
    }
  }
  return reach + shape.blend_m + 1e-3;
}

}  // namespace

Mesh MakeDuck(const DuckParams& params) {
  CheckParams(params);
  const DuckShape shape = ShapeOf(params);
  // The centre the surface is star-shaped from: in the neck, inside both the body and the
  // head (so both are wholly seen from it) and just below the beak (so its underside is
  // seen too). If the head sits too high for that, a point in the body towards the head.
  Eigen::Vector3d centre(shape.head.centre.x(), 0.0, shape.beak.centre.z() - shape.beak.semi.z() - 1e-3);
  if (!(shape.body.Distance(centre) < 0.0 && shape.head.Distance(centre) < 0.0)) {
    centre = shape.body.centre + Eigen::Vector3d(0.15 * params.body_length_m, 0.0, 0.45 * shape.body.semi.z());
  }
  const double reach = ReachFrom(shape, centre);
  const double thinnest = std::min({static_cast<double>(params.beak_thickness_m), static_cast<double>(params.tail_thickness_m),
                                    static_cast<double>(params.head_radius_m)});
  const double step = std::min(1e-3, 0.25 * thinnest);

  const int n_segments = params.n_segments;
  const int n_rings = params.n_rings;
  Mesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(2 + (n_rings - 1) * n_segments));

  // The surface point along the unit ray `d` from the centre: the outermost crossing, the
  // floor where the ray reaches it inside the duck (then exactly z = 0).
  const auto surface_point = [&](const Eigen::Vector3d& d) -> Eigen::Vector3f {
    double t_hi = reach;
    bool floor_limited = false;
    if (d.z() < 0.0) {
      const double t_floor = centre.z() / -d.z();
      if (t_floor < t_hi) {
        t_hi = t_floor;
        floor_limited = true;
      }
    }
    const auto inside = [&](double t) { return shape.Distance(centre + t * d) <= 0.0; };
    if (floor_limited && inside(t_hi)) {
      const Eigen::Vector3d p = centre + t_hi * d;
      return {static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0F};
    }
    double t_out = t_hi;
    double t_in = t_hi - step;
    while (t_in > 0.0 && !inside(t_in)) {
      t_out = t_in;
      t_in -= step;
    }
    t_in = std::max(t_in, 0.0);  // the centre is inside the body
    for (int i = 0; i < 60; ++i) {
      const double t_mid = 0.5 * (t_in + t_out);
      if (inside(t_mid)) t_in = t_mid;
      else t_out = t_mid;
    }
    const Eigen::Vector3d p = centre + 0.5 * (t_in + t_out) * d;
    return {static_cast<float>(p.x()), static_cast<float>(p.y()), std::max(0.0F, static_cast<float>(p.z()))};
  };

  // Vertex 0: top pole; then rings 1 .. n_rings - 1 from the top down, each n_segments
  // counter-clockwise about +z; last: bottom pole.
  mesh.vertices.push_back(surface_point(Eigen::Vector3d::UnitZ()));
  for (int i = 1; i < n_rings; ++i) {
    const double theta = kPi * static_cast<double>(i) / static_cast<double>(n_rings);
    for (int j = 0; j < n_segments; ++j) {
      const double phi = 2.0 * kPi * static_cast<double>(j) / static_cast<double>(n_segments);
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      mesh.vertices.push_back(surface_point(d));
    }
  }
  mesh.vertices.push_back(surface_point(-Eigen::Vector3d::UnitZ()));
  const int top = 0;
  const int bottom = static_cast<int>(mesh.vertices.size()) - 1;
  const auto at = [n_segments](int ring, int j) { return 1 + (ring - 1) * n_segments + (j % n_segments); };

  // Counter-clockwise seen from outside: (down, then around) is outward for a ray surface.
  for (int j = 0; j < n_segments; ++j) mesh.faces.emplace_back(top, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < n_rings; ++i) {
    for (int j = 0; j < n_segments; ++j) {
      mesh.faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  for (int j = 0; j < n_segments; ++j) mesh.faces.emplace_back(at(n_rings - 1, j), bottom, at(n_rings - 1, j + 1));

  mesh.normals = AreaWeightedVertexNormals(mesh);

  const Rgb8 body_color = ColorOf(params.color_r, params.color_g, params.color_b);
  const Rgb8 beak_color = ColorOf(params.beak_color_r, params.beak_color_g, params.beak_color_b);
  const double eye_r = params.eye_radius_m;
  mesh.colors.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& p_model : mesh.vertices) {
    const Eigen::Vector3d p = p_model.cast<double>();
    if (shape.IsBeak(p)) mesh.colors.push_back(beak_color);
    else if ((p - shape.eyes[0]).norm() < eye_r || (p - shape.eyes[1]).norm() < eye_r) mesh.colors.push_back(kEyeColor);
    else mesh.colors.push_back(body_color);
  }
  return mesh;
}

}  // namespace touchtrack
