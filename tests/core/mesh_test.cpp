// DiagnoseMesh against counts worked out by hand on small meshes.
#include <gtest/gtest.h>

#include "touchtrack/core/mesh.h"

namespace touchtrack {
namespace {

Mesh Tetrahedron() {
  Mesh tetra;
  tetra.vertices = {{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {0.0F, 0.0F, 1.0F}};
  tetra.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};  // counter-clockwise seen from outside
  return tetra;
}

// Unit cube, 8 shared vertices, 12 triangles.
Mesh Cube() {
  Mesh cube;
  for (int i = 0; i < 8; ++i) {
    cube.vertices.emplace_back(static_cast<float>(i & 1), static_cast<float>((i >> 1) & 1), static_cast<float>((i >> 2) & 1));
  }
  cube.faces = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return cube;
}

TEST(DiagnoseMeshTest, ClosedTetrahedronHasNothingWrong) {
  const MeshDiagnostics d = DiagnoseMesh(Tetrahedron());
  EXPECT_EQ(d.n_degenerate_faces, 0U);
  EXPECT_EQ(d.n_duplicate_faces, 0U);
  EXPECT_EQ(d.n_duplicate_vertices, 0U);
  EXPECT_EQ(d.n_unreferenced_vertices, 0U);
  EXPECT_EQ(d.n_boundary_edges, 0U);
  EXPECT_EQ(d.n_non_manifold_edges, 0U);
  EXPECT_EQ(d.n_holes, 0U);
}

TEST(DiagnoseMeshTest, TetrahedronMissingAFaceHasOneHoleOfThreeEdges) {
  Mesh open = Tetrahedron();
  open.faces.pop_back();
  const MeshDiagnostics d = DiagnoseMesh(open);
  EXPECT_EQ(d.n_boundary_edges, 3U);
  EXPECT_EQ(d.n_holes, 1U);
  EXPECT_EQ(d.n_non_manifold_edges, 0U);
  EXPECT_EQ(d.n_unreferenced_vertices, 0U);
}

TEST(DiagnoseMeshTest, CubeMissingTwoOppositeSidesHasTwoHoles) {
  Mesh tube = Cube();
  tube.faces.erase(tube.faces.begin(), tube.faces.begin() + 4);  // the z = 0 and z = 1 sides
  const MeshDiagnostics d = DiagnoseMesh(tube);
  EXPECT_EQ(d.n_boundary_edges, 8U);
  EXPECT_EQ(d.n_holes, 2U);
  EXPECT_EQ(DiagnoseMesh(Cube()).n_holes, 0U);
}

TEST(DiagnoseMeshTest, DuplicatedFaceIsCountedAndMakesItsEdgesNonManifold) {
  Mesh doubled = Tetrahedron();
  doubled.faces.emplace_back(2, 1, 0);  // face 0 again, wound the other way: same vertex set
  const MeshDiagnostics d = DiagnoseMesh(doubled);
  EXPECT_EQ(d.n_duplicate_faces, 1U);
  EXPECT_EQ(d.n_non_manifold_edges, 3U);
  EXPECT_EQ(d.n_boundary_edges, 0U);
  EXPECT_EQ(d.n_degenerate_faces, 0U);
}

TEST(DiagnoseMeshTest, DegenerateFacesAreRepeatedIndicesOrZeroArea) {
  Mesh mesh = Tetrahedron();
  mesh.vertices.emplace_back(2.0F, 0.0F, 0.0F);  // 4: on the line through 0 and 1
  mesh.faces.emplace_back(0, 1, 4);              // collinear: zero area
  mesh.faces.emplace_back(1, 1, 2);              // repeated index
  const MeshDiagnostics d = DiagnoseMesh(mesh);
  EXPECT_EQ(d.n_degenerate_faces, 2U);
  EXPECT_EQ(d.n_duplicate_faces, 0U);
  // The collinear face is a face for the edge counts: edge 0-1 has three faces, 1-4 and 0-4 one.
  EXPECT_EQ(d.n_non_manifold_edges, 1U);
  EXPECT_EQ(d.n_boundary_edges, 2U);
  EXPECT_EQ(d.n_holes, 1U);
}

TEST(DiagnoseMeshTest, DuplicateAndUnreferencedVertices) {
  Mesh mesh = Tetrahedron();
  mesh.vertices.emplace_back(1.0F, 0.0F, 0.0F);   // 4: same position as 1, on no face
  mesh.vertices.emplace_back(-0.0F, 0.0F, 0.0F);  // 5: -0 is the position of vertex 0
  mesh.vertices.emplace_back(5.0F, 5.0F, 5.0F);   // 6: on no face
  const MeshDiagnostics d = DiagnoseMesh(mesh);
  EXPECT_EQ(d.n_duplicate_vertices, 2U);
  EXPECT_EQ(d.n_unreferenced_vertices, 3U);
  EXPECT_EQ(d.n_holes, 0U);
}

TEST(DiagnoseMeshTest, PointOnlyScanHasNoUnreferencedVertices) {
  Mesh scan;
  scan.vertices = {{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}};
  const MeshDiagnostics d = DiagnoseMesh(scan);
  EXPECT_EQ(d.n_unreferenced_vertices, 0U);
  EXPECT_EQ(d.n_duplicate_vertices, 1U);
  EXPECT_EQ(d.n_boundary_edges, 0U);
}

TEST(DiagnoseMeshTest, VerticesSplitAtOnePositionAreOneSurfacePoint) {
  // Two triangles sharing an edge by position but not by index: welded, they are one quad
  // with one boundary loop of four edges.
  Mesh split;
  split.vertices = {{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F},
                    {1.0F, 0.0F, 0.0F}, {0.0F, 1.0F, 0.0F}, {1.0F, 1.0F, 0.0F}};
  split.faces = {{0, 1, 2}, {3, 5, 4}};
  MeshDiagnostics d = DiagnoseMesh(split);
  EXPECT_EQ(d.n_duplicate_vertices, 2U) << "without normals the copies are redundant";
  EXPECT_EQ(d.n_boundary_edges, 4U);
  EXPECT_EQ(d.n_holes, 1U);

  // Split at a crease, each copy with its own normal: not a duplicate, still one surface.
  split.normals = {Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitZ(), Eigen::Vector3f::UnitZ(),
                   Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitX()};
  d = DiagnoseMesh(split);
  EXPECT_EQ(d.n_duplicate_vertices, 0U);
  EXPECT_EQ(d.n_boundary_edges, 4U);
  EXPECT_EQ(d.n_holes, 1U);
}

}  // namespace
}  // namespace touchtrack
