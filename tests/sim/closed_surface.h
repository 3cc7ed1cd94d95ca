// The tests' own oracle for closed surfaces (independent of core's DiagnoseMesh): vertices
// welded by exact position, directed edge counts, the enclosed signed volume.
#pragma once

#include <array>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "touchtrack/core/mesh.h"

namespace touchtrack::testing {

// For each vertex, an id shared by every vertex at exactly its position.
inline std::vector<int> WeldedIds(const Mesh& mesh) {
  std::map<std::array<float, 3>, int> id_of;
  std::vector<int> ids;
  ids.reserve(mesh.vertices.size());
  for (const Eigen::Vector3f& p : mesh.vertices) {
    const auto [it, inserted] = id_of.emplace(std::array<float, 3>{p.x(), p.y(), p.z()}, static_cast<int>(id_of.size()));
    ids.push_back(it->second);
  }
  return ids;
}

struct WeldedEdges {
  std::map<std::pair<int, int>, int> directed;  // (from, to) welded ids -> uses
  int n_degenerate_faces = 0;                   // a face with a repeated welded id
  int n_not_once_each_way = 0;                  // undirected edges not used exactly once in each direction
  std::size_t n_vertices = 0;                   // distinct welded ids
  [[nodiscard]] std::size_t n_edges() const { return directed.size() / 2; }
};

// In a closed, consistently wound surface every edge is used once in each direction.
inline WeldedEdges CountWeldedEdges(const Mesh& mesh) {
  const std::vector<int> ids = WeldedIds(mesh);
  WeldedEdges out;
  out.n_vertices = std::set<int>(ids.begin(), ids.end()).size();
  for (const Eigen::Vector3i& f : mesh.faces) {
    std::array<int, 3> welded{};
    for (int k = 0; k < 3; ++k) welded[static_cast<std::size_t>(k)] = ids[static_cast<std::size_t>(f[k])];
    if (welded[0] == welded[1] || welded[1] == welded[2] || welded[2] == welded[0]) {
      ++out.n_degenerate_faces;
      continue;
    }
    for (std::size_t e = 0; e < 3; ++e) ++out.directed[{welded[e], welded[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : out.directed) {
    const auto reverse = out.directed.find({edge.second, edge.first});
    const int n_reverse = reverse == out.directed.end() ? 0 : reverse->second;
    if (count != 1 || n_reverse != 1) ++out.n_not_once_each_way;
  }
  return out;
}

// Volume enclosed by the faces (signed tetrahedra from the origin): positive when outward.
inline double SignedVolume(const Mesh& mesh) {
  double volume = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(f[0])].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(f[1])].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(f[2])].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

}  // namespace touchtrack::testing
