#include "touchtrack/sim/primitives.h"

#include <array>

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

}  // namespace touchtrack
