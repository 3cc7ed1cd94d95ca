#include "touchtrack/sim/primitives.h"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "touchtrack/core/error.h"

namespace touchtrack {

Mesh MakeBox(const Eigen::Vector3f& size_m, Rgb8 color) {
  if (!(size_m.minCoeff() > 0.0F)) throw Error("box: every side must be positive (got a side ≤ 0)");
  const Eigen::Vector3f half = 0.5F * size_m;
  Mesh mesh;
  // Each face: its outward axis and sign; the four corners counter-clockwise seen from outside.
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {-1.0F, 1.0F}) {
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      normal[axis] = sign;
      const auto first = static_cast<int>(mesh.vertices.size());
      const std::array<std::array<float, 2>, 4> corners = {{{-1.0F, -1.0F}, {1.0F, -1.0F}, {1.0F, 1.0F}, {-1.0F, 1.0F}}};
      for (const auto& corner : corners) {
        Eigen::Vector3f p = Eigen::Vector3f::Zero();
        p[axis] = sign * half[axis];
        p[u] = corner[0] * half[u];
        p[v] = corner[1] * half[v] * sign;  // flipping v for the negative face keeps the winding outward
        p.z() += half.z();
        mesh.vertices.push_back(p);
        mesh.normals.push_back(normal);
        mesh.colors.push_back(color);
      }
      mesh.faces.emplace_back(first, first + 1, first + 2);
      mesh.faces.emplace_back(first, first + 2, first + 3);
    }
  }
  return mesh;
}

Mesh MakeCylinder(float radius_m, float height_m, Rgb8 color, int n_segments) {
  if (!(radius_m > 0.0F) || !(height_m > 0.0F)) throw Error("cylinder: radius and height must be positive");
  if (n_segments < 3) throw Error("cylinder: needs at least 3 segments, got " + std::to_string(n_segments));
  Mesh mesh;
  const auto add = [&mesh, color](const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    mesh.vertices.push_back(p);
    mesh.normals.push_back(n);
    mesh.colors.push_back(color);
    return static_cast<int>(mesh.vertices.size()) - 1;
  };
  const float step = 2.0F * std::numbers::pi_v<float> / static_cast<float>(n_segments);
  // Side ring: vertex 2i at the bottom, 2i + 1 at the top, normals radial.
  for (int i = 0; i < n_segments; ++i) {
    const float a = step * static_cast<float>(i);
    const Eigen::Vector3f radial(std::cos(a), std::sin(a), 0.0F);
    add(radius_m * radial, radial);
    add(radius_m * radial + Eigen::Vector3f(0.0F, 0.0F, height_m), radial);
  }
  for (int i = 0; i < n_segments; ++i) {
    const int j = (i + 1) % n_segments;
    mesh.faces.emplace_back(2 * i, 2 * j, 2 * j + 1);
    mesh.faces.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
  }
  // Caps: their own vertices, so that their normals are the axis.
  for (const bool top : {false, true}) {
    const float z = top ? height_m : 0.0F;
    const Eigen::Vector3f n(0.0F, 0.0F, top ? 1.0F : -1.0F);
    const int centre = add(Eigen::Vector3f(0.0F, 0.0F, z), n);
    const int first = centre + 1;
    for (int i = 0; i < n_segments; ++i) {
      const float a = step * static_cast<float>(i);
      add(Eigen::Vector3f(radius_m * std::cos(a), radius_m * std::sin(a), z), n);
    }
    for (int i = 0; i < n_segments; ++i) {
      const int j = (i + 1) % n_segments;
      if (top) mesh.faces.emplace_back(centre, first + i, first + j);
      else mesh.faces.emplace_back(centre, first + j, first + i);
    }
  }
  return mesh;
}

}  // namespace touchtrack
