// DiagnoseMesh: counts of what is wrong or unusual about a mesh, by the topology of its
// welded positions (vertices split at creases count as one).
//
// Everything is O(n log n): edges and face vertex sets are sorted, positions hashed.
// - A face is degenerate when an index repeats within it, or its area is zero up to float
//   round-off (its height is below 1e-6 of its longest edge).
// - Faces with a repeated index take no part in the edge counts (their "edges" are not
//   edges); zero-area faces with three distinct indices do.
// - Boundary loops (holes) are the connected components of the boundary edges; a vertex
//   where two loops touch joins them into one.
// - A mesh without faces (a point-only scan) has no unreferenced vertices: nothing could
//   refer to them.
#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "touchtrack/core/mesh.h"

namespace touchtrack {
namespace {

constexpr float kDegenerateRelativeHeight = 1e-6F;

bool HasZeroArea(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const float longest_sq = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  if (longest_sq == 0.0F) return true;
  // |cross| = longest edge × height opposite it.
  const float cross_norm = (b - a).cross(c - a).norm();
  return cross_norm <= kDegenerateRelativeHeight * longest_sq;
}

// Union-find over vertex indices, for counting boundary loops.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t Find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void Join(std::size_t a, std::size_t b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

MeshDiagnostics DiagnoseMesh(const Mesh& mesh) {
  MeshDiagnostics out;
  const std::size_t n_vertices = mesh.vertices.size();

  // Vertices at one position are one point of the surface: a mesh splits them at creases
  // so each side keeps its own normal. Topology (edges, holes, duplicate faces) is taken
  // over these welded positions; a vertex is a duplicate only when its normal and colour
  // equal those of the earlier vertex at its position too.
  const std::vector<std::uint32_t> welded = FirstIndexAtSamePosition(mesh.vertices);
  for (std::size_t i = 0; i < n_vertices; ++i) {
    const std::size_t first = welded[i];
    if (first == i) continue;
    const bool same_normal = !mesh.HasNormals() || mesh.normals[i] == mesh.normals[first];
    const bool same_colour = !mesh.HasColors() || mesh.colors[i] == mesh.colors[first];
    if (same_normal && same_colour) ++out.n_duplicate_vertices;
  }
  if (mesh.faces.empty()) return out;

  std::vector<bool> referenced(n_vertices, false);
  std::vector<std::array<int, 3>> vertex_sets;  // sorted, with the face index last for stability
  vertex_sets.reserve(mesh.faces.size());
  std::vector<std::uint64_t> edges;  // (low << 32) | high, one entry per face side
  edges.reserve(3 * mesh.faces.size());
  for (const Eigen::Vector3i& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      assert(face[k] >= 0 && static_cast<std::size_t>(face[k]) < n_vertices);
      referenced[static_cast<std::size_t>(face[k])] = true;
    }
    const bool repeated_index = face[0] == face[1] || face[1] == face[2] || face[2] == face[0];
    std::array<int, 3> sorted{};
    for (int k = 0; k < 3; ++k) sorted[k] = static_cast<int>(welded[static_cast<std::size_t>(face[k])]);
    std::sort(sorted.begin(), sorted.end());
    vertex_sets.push_back(sorted);
    const bool welded_repeat = sorted[0] == sorted[1] || sorted[1] == sorted[2];
    if (repeated_index ||
        HasZeroArea(mesh.vertices[static_cast<std::size_t>(face[0])], mesh.vertices[static_cast<std::size_t>(face[1])],
                    mesh.vertices[static_cast<std::size_t>(face[2])])) {
      ++out.n_degenerate_faces;
    }
    if (repeated_index || welded_repeat) continue;
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(welded[static_cast<std::size_t>(face[k])]);
      const auto b = static_cast<std::uint32_t>(welded[static_cast<std::size_t>(face[(k + 1) % 3])]);
      edges.push_back((static_cast<std::uint64_t>(std::min(a, b)) << 32U) | std::max(a, b));
    }
  }
  out.n_unreferenced_vertices = static_cast<std::size_t>(std::count(referenced.begin(), referenced.end(), false));

  // Duplicate faces: every face after the first with a given vertex set.
  std::sort(vertex_sets.begin(), vertex_sets.end());
  for (std::size_t i = 1; i < vertex_sets.size(); ++i) {
    if (vertex_sets[i] == vertex_sets[i - 1]) ++out.n_duplicate_faces;
  }

  // Edge use counts.
  std::sort(edges.begin(), edges.end());
  DisjointSets loops(n_vertices);
  std::vector<bool> on_boundary(n_vertices, false);
  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin + 1;
    while (end < edges.size() && edges[end] == edges[begin]) ++end;
    const std::size_t n_uses = end - begin;
    if (n_uses == 1) {
      ++out.n_boundary_edges;
      const auto low = static_cast<std::size_t>(edges[begin] >> 32U);
      const auto high = static_cast<std::size_t>(edges[begin] & 0xFFFFFFFFULL);
      loops.Join(low, high);
      on_boundary[low] = true;
      on_boundary[high] = true;
    } else if (n_uses > 2) {
      ++out.n_non_manifold_edges;
    }
    begin = end;
  }
  for (std::size_t i = 0; i < n_vertices; ++i) {
    if (on_boundary[i] && loops.Find(i) == i) ++out.n_holes;
  }
  return out;
}

}  // namespace touchtrack
