// A triangle mesh or a point-only scan (no faces) of an object, in its model frame, metres.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross(), used with mesh vertices everywhere

#include "touchtrack/core/image.h"

namespace touchtrack {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;  // model frame, metres
  std::vector<Eigen::Vector3f> normals;   // per vertex, unit, outward; empty or same length as vertices
  std::vector<Rgb8> colors;               // per vertex; empty or same length as vertices
  std::vector<Eigen::Vector3i> faces;     // triangles, counter-clockwise seen from outside; may be empty
  std::vector<std::int32_t> labels;       // per vertex, a PLY file's integer `zone` or `label` property (zone
                                          // files name zones by it); empty or same length as vertices

  [[nodiscard]] std::size_t n_vertices() const { return vertices.size(); }
  [[nodiscard]] std::size_t n_faces() const { return faces.size(); }
  [[nodiscard]] bool HasFaces() const { return !faces.empty(); }
  [[nodiscard]] bool HasNormals() const { return !normals.empty(); }
  [[nodiscard]] bool HasColors() const { return !colors.empty(); }
  [[nodiscard]] bool HasLabels() const { return !labels.empty(); }
};

struct AxisAlignedBox {
  Eigen::Vector3f min = Eigen::Vector3f::Zero();
  Eigen::Vector3f max = Eigen::Vector3f::Zero();
  [[nodiscard]] Eigen::Vector3f Size() const { return max - min; }
  [[nodiscard]] Eigen::Vector3f Center() const { return 0.5F * (min + max); }
};

// Bounding box of the vertices (zero box for an empty mesh).
[[nodiscard]] AxisAlignedBox BoundingBox(const std::vector<Eigen::Vector3f>& points);

// Largest distance between two points: exact up to 4096 points, else the exact diameter of
// the points extreme along 1024 directions (within 0.1 % of the true value).
[[nodiscard]] float Diameter(const std::vector<Eigen::Vector3f>& points);

// Hash of an exact position, for unordered containers keyed by position (with ==, so -0 and
// +0 are one position and hash alike).
struct ExactPositionHash {
  [[nodiscard]] std::size_t operator()(const Eigen::Vector3f& p) const;
};

// For each point, the index of the first point at exactly its position: the points a mesh
// splits at creases (so that each side keeps its normal) map to one surface point.
[[nodiscard]] std::vector<std::uint32_t> FirstIndexAtSamePosition(const std::vector<Eigen::Vector3f>& points);

// Per-vertex normals as the area-weighted sum of the adjacent faces' normals, unit length;
// a vertex on no face (or only on zero-area faces) gets a zero vector.
[[nodiscard]] std::vector<Eigen::Vector3f> AreaWeightedVertexNormals(const Mesh& mesh);

// What is wrong or unusual about a mesh, for `touchtrack info`.
struct MeshDiagnostics {
  std::size_t n_degenerate_faces = 0;    // zero area, or an index repeated within the face
  // Topology is that of the welded positions: vertices at one position (a mesh splits them
  // at creases so each side keeps its normal) are one surface point.
  std::size_t n_duplicate_faces = 0;     // same (welded) vertex set as an earlier face
  std::size_t n_duplicate_vertices = 0;  // same position, normal and colour as an earlier vertex: redundant
  std::size_t n_unreferenced_vertices = 0;
  std::size_t n_boundary_edges = 0;      // edges used by one face only: holes (0 = closed surface)
  std::size_t n_non_manifold_edges = 0;  // edges used by more than two faces
  std::size_t n_holes = 0;               // boundary loops
};
[[nodiscard]] MeshDiagnostics DiagnoseMesh(const Mesh& mesh);

}  // namespace touchtrack
