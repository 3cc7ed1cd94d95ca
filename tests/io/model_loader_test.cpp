// LoadModel / SaveModelPly: every format and property type on files built byte by byte
// here, the unit, normal and colour rules, exact error messages, and the shared real
// models against their models_info.json.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_paths.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"

namespace touchtrack {
namespace {

using testing::ScratchDir;
using testing::SharedDataDir;

// --- Building files --------------------------------------------------------------------

std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

template <typename T>
std::string Raw(T value, bool big_endian) {
  auto raw = std::bit_cast<std::array<char, sizeof(T)>>(value);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw.begin(), raw.end());
  return std::string(raw.data(), raw.size());
}

// `value` stored as the PLY scalar type `type` (either spelling).
std::string BinaryScalar(std::string_view type, double value, bool big_endian) {
  if (type == "char" || type == "int8") return Raw(static_cast<std::int8_t>(value), big_endian);
  if (type == "uchar" || type == "uint8") return Raw(static_cast<std::uint8_t>(value), big_endian);
  if (type == "short" || type == "int16") return Raw(static_cast<std::int16_t>(value), big_endian);
  if (type == "ushort" || type == "uint16") return Raw(static_cast<std::uint16_t>(value), big_endian);
  if (type == "int" || type == "int32") return Raw(static_cast<std::int32_t>(value), big_endian);
  if (type == "uint" || type == "uint32") return Raw(static_cast<std::uint32_t>(value), big_endian);
  if (type == "float" || type == "float32") return Raw(static_cast<float>(value), big_endian);
  if (type == "double" || type == "float64") return Raw(value, big_endian);
  ADD_FAILURE() << "unknown type " << type;
  return {};
}

constexpr std::array<std::string_view, 16> kAllTypeNames = {
    "char", "uchar", "short", "ushort", "int", "uint", "float", "double",
    "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
constexpr std::array<std::string_view, 12> kIntegerTypeNames = {
    "char", "uchar", "short", "ushort", "int", "uint", "int8", "uint8", "int16", "uint16", "int32", "uint32"};

// A cube from 0 to `side` (file units): 8 shared corners, 6 quads counter-clockwise seen
// from outside, and their fan triangulation.
std::vector<Eigen::Vector3f> CubeCorners(float side) {
  std::vector<Eigen::Vector3f> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back(side * static_cast<float>(i & 1), side * static_cast<float>((i >> 1) & 1),
                         side * static_cast<float>((i >> 2) & 1));
  }
  return corners;
}
const std::vector<std::array<int, 4>> kCubeQuads = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                    {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
std::vector<Eigen::Vector3i> CubeTriangles(bool inverted) {
  std::vector<Eigen::Vector3i> triangles;
  for (const auto& q : kCubeQuads) {
    triangles.emplace_back(q[0], q[1], q[2]);
    triangles.emplace_back(q[0], q[2], q[3]);
  }
  if (inverted) {
    for (Eigen::Vector3i& t : triangles) std::swap(t[1], t[2]);
  }
  return triangles;
}

// ASCII PLY of a cube with quads; `comment` lines go into the header.
std::string AsciiCubePly(float side, const std::string& comments = "") {
  std::string ply = "ply\nformat ascii 1.0\n" + comments + "element vertex 8\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3f& c : CubeCorners(side)) {
    ply += std::to_string(c.x()) + " " + std::to_string(c.y()) + " " + std::to_string(c.z()) + "\n";
  }
  for (const auto& q : kCubeQuads) {
    ply += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " +
           std::to_string(q[3]) + "\n";
  }
  return ply;
}

// A closed UV sphere of radius `radius` around `centre`, counter-clockwise seen from outside.
Mesh UvSphere(float radius, const Eigen::Vector3f& centre, int n_stacks = 8, int n_slices = 12) {
  Mesh sphere;
  sphere.vertices.push_back(centre + Eigen::Vector3f(0.0F, 0.0F, radius));
  for (int i = 1; i < n_stacks; ++i) {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(i) / static_cast<float>(n_stacks);
    for (int j = 0; j < n_slices; ++j) {
      const float phi = 2.0F * std::numbers::pi_v<float> * static_cast<float>(j) / static_cast<float>(n_slices);
      sphere.vertices.push_back(centre + radius * Eigen::Vector3f(std::sin(theta) * std::cos(phi),
                                                                  std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  sphere.vertices.push_back(centre - Eigen::Vector3f(0.0F, 0.0F, radius));
  const int bottom = static_cast<int>(sphere.vertices.size()) - 1;
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * n_slices + (j % n_slices); };
  for (int j = 0; j < n_slices; ++j) {
    sphere.faces.emplace_back(0, ring(1, j), ring(1, j + 1));
    for (int i = 1; i + 1 < n_stacks; ++i) {
      sphere.faces.emplace_back(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      sphere.faces.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
    sphere.faces.emplace_back(bottom, ring(n_stacks - 1, j + 1), ring(n_stacks - 1, j));
  }
  return sphere;
}

// Binary little-endian PLY of float x y z and int faces, in file units.
std::string BinaryMeshPly(const Mesh& mesh, const std::string& comments = "") {
  std::string ply = "ply\nformat binary_little_endian 1.0\n" + comments + "element vertex " +
                    std::to_string(mesh.n_vertices()) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (mesh.HasFaces()) ply += "element face " + std::to_string(mesh.n_faces()) + "\nproperty list uchar int vertex_indices\n";
  ply += "end_header\n";
  for (const Eigen::Vector3f& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) ply += Raw(v[k], false);
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    ply += '\3';
    for (int k = 0; k < 3; ++k) ply += Raw(static_cast<std::int32_t>(f[k]), false);
  }
  return ply;
}

std::string BinaryStl(const std::vector<std::array<Eigen::Vector3f, 4>>& facets) {  // normal, 3 corners
  std::string stl = "solid but binary: many writers start their header like this";
  stl.resize(80, ' ');
  stl += Raw(static_cast<std::uint32_t>(facets.size()), false);
  for (const auto& facet : facets) {
    for (const Eigen::Vector3f& v : facet) {
      for (int k = 0; k < 3; ++k) stl += Raw(v[k], false);
    }
    stl += std::string(2, '\0');
  }
  return stl;
}

std::vector<std::array<Eigen::Vector3f, 4>> CubeFacets(float side, bool with_normals) {
  const std::vector<Eigen::Vector3f> corners = CubeCorners(side);
  std::vector<std::array<Eigen::Vector3f, 4>> facets;
  for (const Eigen::Vector3i& t : CubeTriangles(false)) {
    const Eigen::Vector3f& a = corners[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f& b = corners[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3f& c = corners[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3f normal = with_normals ? Eigen::Vector3f((b - a).cross(c - a).normalized()) : Eigen::Vector3f::Zero();
    facets.push_back({normal, a, b, c});
  }
  return facets;
}

// --- Checking models -----------------------------------------------------------------

Eigen::Vector3f Centroid(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (const Eigen::Vector3f& p : points) sum += p;
  return sum / static_cast<float>(points.size());
}

// Every normal is unit and points away from the centroid, and so does every face's
// winding normal (for convex shapes, this is "outwards").
void ExpectOutward(const Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  const Eigen::Vector3f centroid = Centroid(mesh.vertices);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    EXPECT_NEAR(mesh.normals[i].norm(), 1.0F, 1e-5F) << "vertex " << i;
    EXPECT_GT(mesh.normals[i].dot(mesh.vertices[i] - centroid), 0.0F) << "vertex " << i;
  }
  for (std::size_t f = 0; f < mesh.n_faces(); ++f) {
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(mesh.faces[f][2])];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3.0F - centroid), 0.0F) << "face " << f;
  }
}

std::string ErrorOf(const std::filesystem::path& path, const ModelLoadOptions& options = {}) {
  try {
    (void)LoadModel(path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// --- PLY ------------------------------------------------------------------------------

TEST(ModelLoaderTest, AsciiPlyWithQuadsIsFanTriangulated) {
  const auto path = WriteFile(ScratchDir("ascii_ply") / "cube.ply", AsciiCubePly(50.0F, "comment units: mm\n"));
  const LoadedModel model = LoadModel(path);
  EXPECT_EQ(model.format, "PLY ascii");
  EXPECT_EQ(model.path, path);
  EXPECT_EQ(model.n_file_vertices, 8U);
  EXPECT_EQ(model.n_file_faces, 6U);
  EXPECT_EQ(model.mesh.n_faces(), 12U);
  EXPECT_EQ(model.file_unit, LengthUnit::kMillimetre);
  EXPECT_EQ(model.unit_reason, "a 'units: mm' comment");
  EXPECT_EQ(model.normal_source, NormalSource::kFaces);
  EXPECT_TRUE(model.mesh.vertices[7].isApprox(Eigen::Vector3f(0.05F, 0.05F, 0.05F)));
  ExpectOutward(model.mesh);
  // Vertex 7 is on both triangles of each of its three sides: its normal is the diagonal.
  EXPECT_TRUE(model.mesh.normals[7].isApprox(Eigen::Vector3f::Ones().normalized(), 1e-5F));
  EXPECT_EQ(model.warnings, std::vector<std::string>{"no vertex colours: give the object's colour with --color"});
}

// Every scalar type (and its sized alias) as coordinates, both byte orders, with an unknown
// element before the vertices and unknown scalar and list properties among them.
TEST(ModelLoaderTest, BinaryPlyOfEveryScalarTypeAndByteOrder) {
  const std::filesystem::path dir = ScratchDir("binary_ply_types");
  const std::vector<Eigen::Vector3f> corners = CubeCorners(100.0F);  // 0..100 fits every type
  const std::vector<Eigen::Vector3i> triangles = CubeTriangles(false);
  std::size_t n_checked = 0;
  for (const bool big_endian : {false, true}) {
    for (std::size_t t = 0; t < kAllTypeNames.size(); ++t) {
      const std::string_view type = kAllTypeNames[t];
      const std::string_view count_type = kIntegerTypeNames[t % kIntegerTypeNames.size()];
      const std::string_view index_type = kIntegerTypeNames[(t + 5) % kIntegerTypeNames.size()];
      SCOPED_TRACE(std::string(big_endian ? "big" : "little") + " endian, coordinates " + std::string(type) +
                   ", list " + std::string(count_type) + " " + std::string(index_type));
      std::string ply = "ply\nformat " + std::string(big_endian ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\ncomment made by a test\nobj_info nothing\n"
                        "element material 2\nproperty double shininess\nproperty list uchar ushort flags\n"
                        "element vertex 8\nproperty " + std::string(type) + " x\nproperty float confidence\n"
                        "property " + std::string(type) + " y\nproperty list ushort double extra\nproperty " +
                        std::string(type) + " z\n"
                        "element face 12\nproperty uchar flags\nproperty list " + std::string(count_type) + " " +
                        std::string(index_type) + " vertex_indices\nproperty list uint8 float texcoord\nend_header\n";
      for (int m = 0; m < 2; ++m) {
        ply += BinaryScalar("double", 0.5, big_endian) + BinaryScalar("uchar", 2, big_endian) +
               BinaryScalar("ushort", 7, big_endian) + BinaryScalar("ushort", 9, big_endian);
      }
      for (const Eigen::Vector3f& c : corners) {
        ply += BinaryScalar(type, c.x(), big_endian) + BinaryScalar("float", 0.25, big_endian) +
               BinaryScalar(type, c.y(), big_endian) + BinaryScalar("ushort", 1, big_endian) +
               BinaryScalar("double", -3.0, big_endian) + BinaryScalar(type, c.z(), big_endian);
      }
      for (const Eigen::Vector3i& f : triangles) {
        ply += BinaryScalar("uchar", 1, big_endian) + BinaryScalar(count_type, 3, big_endian);
        for (int k = 0; k < 3; ++k) ply += BinaryScalar(index_type, f[k], big_endian);
        ply += BinaryScalar("uint8", 2, big_endian) + BinaryScalar("float", 0.5, big_endian) +
               BinaryScalar("float", 0.5, big_endian);
      }
      const auto path = WriteFile(dir / ("cube_" + std::to_string(big_endian) + "_" + std::string(type) + ".ply"), ply);
      const LoadedModel model = LoadModel(path);
      EXPECT_EQ(model.format, big_endian ? "PLY binary_big_endian" : "PLY binary_little_endian");
      EXPECT_EQ(model.unit_reason, "inferred: 100 units wide");
      ASSERT_EQ(model.mesh.n_vertices(), 8U);
      for (std::size_t i = 0; i < 8; ++i) EXPECT_TRUE(model.mesh.vertices[i].isApprox(corners[i] * 0.001F)) << i;
      EXPECT_EQ(model.mesh.faces, triangles);
      ExpectOutward(model.mesh);
      ++n_checked;
    }
  }
  EXPECT_EQ(n_checked, 32U);
}

TEST(ModelLoaderTest, PlyNormalsAndColoursOfEveryKind) {
  const std::filesystem::path dir = ScratchDir("ply_normals_colours");
  const std::vector<Eigen::Vector3f> corners = CubeCorners(60.0F);
  const Eigen::Vector3f centre(30.0F, 30.0F, 30.0F);
  for (const std::string color_type : {"uchar", "float"}) {
    SCOPED_TRACE("colours as " + color_type);
    std::string ply = "ply\nformat binary_big_endian 1.0\nelement vertex 8\n"
                      "property float x\nproperty float y\nproperty float z\n"
                      "property double nx\nproperty double ny\nproperty double nz\n"
                      "property " + color_type + " red\nproperty " + color_type + " green\nproperty " + color_type +
                      " blue\nproperty " + color_type + " alpha\n"
                      "element face 12\nproperty list uchar uint vertex_index\nend_header\n";
    for (std::size_t i = 0; i < 8; ++i) {
      for (int k = 0; k < 3; ++k) ply += BinaryScalar("float", corners[i][k], true);
      // Not unit length: the loader renormalises.
      for (int k = 0; k < 3; ++k) ply += BinaryScalar("double", 3.0 * (corners[i][k] - centre[k]), true);
      const double scale = color_type == "uchar" ? 1.0 : 1.0 / 255.0;
      const std::array<double, 4> rgba = {i < 4 ? 200.0 : 100.0, 50.0, static_cast<double>(i), 255.0};
      for (const double c : rgba) ply += BinaryScalar(color_type, c * scale, true);
    }
    for (const Eigen::Vector3i& f : CubeTriangles(false)) {
      ply += BinaryScalar("uchar", 3, true);
      for (int k = 0; k < 3; ++k) ply += BinaryScalar("uint", f[k], true);
    }
    const LoadedModel model = LoadModel(WriteFile(dir / ("cube_" + color_type + ".ply"), ply));
    EXPECT_EQ(model.normal_source, NormalSource::kFile);
    EXPECT_EQ(model.color_source, ColorSource::kVertexColors);
    EXPECT_EQ(model.solid_color, (Rgb8{150, 50, 4}));  // mean of 0..7 is 3.5, rounded up
    ASSERT_TRUE(model.mesh.HasColors());
    EXPECT_EQ(model.mesh.colors[5], (Rgb8{100, 50, 5}));
    EXPECT_TRUE(model.mesh.normals[0].isApprox(-Eigen::Vector3f::Ones().normalized(), 1e-6F));
    ExpectOutward(model.mesh);
    EXPECT_TRUE(model.warnings.empty()) << model.warnings.front();
  }
}

TEST(ModelLoaderTest, BadFileNormalsAreRecomputedAndInwardOnesFlipped) {
  const std::filesystem::path dir = ScratchDir("ply_bad_normals");
  const std::vector<Eigen::Vector3f> corners = CubeCorners(60.0F);
  const auto cube_with_normals = [&](const std::vector<Eigen::Vector3f>& normals) {
    std::string ply = "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\n"
                      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (std::size_t i = 0; i < 8; ++i) {
      ply += std::to_string(corners[i].x()) + " " + std::to_string(corners[i].y()) + " " + std::to_string(corners[i].z());
      for (int k = 0; k < 3; ++k) {
        ply += ' ';
        ply += std::isnan(normals[i][k]) ? std::string("nan") : std::to_string(normals[i][k]);
      }
      ply += "\n";
    }
    for (const auto& q : kCubeQuads) ply += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) + " " + std::to_string(q[3]) + "\n";
    return ply;
  };
  std::vector<Eigen::Vector3f> outward;
  for (const Eigen::Vector3f& c : corners) outward.push_back((c - Eigen::Vector3f(30.0F, 30.0F, 30.0F)).normalized());

  std::vector<Eigen::Vector3f> broken = outward;
  broken[2] = Eigen::Vector3f::Zero();
  broken[6] = Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0.0F, 1.0F);
  const LoadedModel repaired = LoadModel(WriteFile(dir / "broken.ply", cube_with_normals(broken)));
  EXPECT_EQ(repaired.normal_source, NormalSource::kFile);
  EXPECT_EQ(repaired.warnings[0], "2 of 8 file normals are zero or not finite; recomputed those from the faces");
  ExpectOutward(repaired.mesh);
  EXPECT_GT(repaired.mesh.normals[2].dot(outward[2]), 0.9F);  // area-weighted, so not quite the diagonal

  std::vector<Eigen::Vector3f> inward;
  for (const Eigen::Vector3f& n : outward) inward.push_back(-n);
  const LoadedModel flipped = LoadModel(WriteFile(dir / "inward.ply", cube_with_normals(inward)));
  EXPECT_EQ(flipped.normal_source, NormalSource::kFile);
  EXPECT_EQ(flipped.warnings[0], "the file's normals pointed inwards (against the outward face winding); flipped them");
  ExpectOutward(flipped.mesh);

  const LoadedModel all_zero = LoadModel(WriteFile(dir / "zero.ply", cube_with_normals(std::vector<Eigen::Vector3f>(8, Eigen::Vector3f::Zero()))));
  EXPECT_EQ(all_zero.normal_source, NormalSource::kFaces);
  EXPECT_EQ(all_zero.warnings[0], "all 8 file normals are zero or not finite; recomputed them from the faces");
  ExpectOutward(all_zero.mesh);
}

TEST(ModelLoaderTest, InvertedWindingOfClosedMeshesIsFlipped) {
  const std::filesystem::path dir = ScratchDir("inverted_winding");
  Mesh cube;
  cube.vertices = CubeCorners(80.0F);
  cube.faces = CubeTriangles(true);
  const LoadedModel model = LoadModel(WriteFile(dir / "cube.ply", BinaryMeshPly(cube)));
  EXPECT_EQ(model.warnings[0], "the faces were wound inwards (negative signed volume); flipped the faces and normals");
  EXPECT_EQ(model.mesh.faces, CubeTriangles(false));
  ExpectOutward(model.mesh);

  Mesh sphere = UvSphere(40.0F, {300.0F, -200.0F, 100.0F});
  const LoadedModel outward = LoadModel(WriteFile(dir / "sphere.ply", BinaryMeshPly(sphere)));
  EXPECT_EQ(outward.warnings, std::vector<std::string>{"no vertex colours: give the object's colour with --color"});
  ExpectOutward(outward.mesh);
  for (Eigen::Vector3i& f : sphere.faces) std::swap(f[0], f[1]);
  const LoadedModel inverted = LoadModel(WriteFile(dir / "sphere_inverted.ply", BinaryMeshPly(sphere)));
  EXPECT_EQ(inverted.warnings[0], "the faces were wound inwards (negative signed volume); flipped the faces and normals");
  ExpectOutward(inverted.mesh);
}

TEST(ModelLoaderTest, OpenMeshWindingIsLeftAlone) {
  Mesh open;
  open.vertices = CubeCorners(80.0F);
  open.faces = CubeTriangles(true);
  open.faces.resize(10);  // one side missing: no inside to judge by
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("open_winding") / "open.ply", BinaryMeshPly(open)));
  EXPECT_EQ(model.mesh.faces, open.faces);
  EXPECT_EQ(model.normal_source, NormalSource::kFaces);
}

TEST(ModelLoaderTest, PointOnlyScanWithoutNormalsGetsOutwardPcaNormals) {
  Mesh scan;
  const int n_points = 600;
  const float golden = std::numbers::pi_v<float> * (3.0F - std::sqrt(5.0F));
  for (int k = 0; k < n_points; ++k) {
    const float z = 1.0F - 2.0F * (static_cast<float>(k) + 0.5F) / static_cast<float>(n_points);
    const float r = std::sqrt(1.0F - z * z);
    scan.vertices.push_back(60.0F * Eigen::Vector3f(r * std::cos(golden * static_cast<float>(k)),
                                                     r * std::sin(golden * static_cast<float>(k)), z));
  }
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("point_scan_pca") / "scan.ply", BinaryMeshPly(scan)));
  EXPECT_EQ(model.normal_source, NormalSource::kPca);
  EXPECT_EQ(model.mesh.n_faces(), 0U);
  EXPECT_EQ(model.mesh.n_vertices(), 600U);
  EXPECT_EQ(model.unit_reason, "inferred: 120 units wide");
  ExpectOutward(model.mesh);
}

TEST(ModelLoaderTest, PointOnlyScanKeepsItsNormalsAndColours) {
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  const std::array<Eigen::Vector3f, 4> points = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.1F, 0, 0),
                                                 Eigen::Vector3f(0, 0.1F, 0), Eigen::Vector3f(0.1F, 0.1F, 0)};
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) ply += Raw(points[i][k], false);
    for (const float n : {0.0F, 0.0F, -2.0F}) ply += Raw(n, false);
    ply += std::string{static_cast<char>(10 * i), static_cast<char>(20), static_cast<char>(255)};
  }
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("point_scan_file") / "scan.ply", ply));
  EXPECT_EQ(model.unit_reason, "inferred: 0.1 units wide");
  EXPECT_EQ(model.file_unit, LengthUnit::kMetre);
  EXPECT_EQ(model.normal_source, NormalSource::kFile);
  EXPECT_EQ(model.color_source, ColorSource::kVertexColors);
  EXPECT_EQ(model.solid_color, (Rgb8{15, 20, 255}));
  for (const Eigen::Vector3f& n : model.mesh.normals) EXPECT_EQ(n, Eigen::Vector3f(0.0F, 0.0F, -1.0F));
}

TEST(ModelLoaderTest, UnreferencedVerticesAreDropped) {
  Mesh cube;
  cube.vertices = CubeCorners(50.0F);
  cube.vertices.insert(cube.vertices.begin() + 3, Eigen::Vector3f(900.0F, 900.0F, 900.0F));
  cube.faces = CubeTriangles(false);
  for (Eigen::Vector3i& f : cube.faces) {
    for (int k = 0; k < 3; ++k) f[k] += f[k] >= 3 ? 1 : 0;
  }
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("unreferenced") / "cube.ply", BinaryMeshPly(cube)));
  EXPECT_EQ(model.warnings[0], "dropped 1 vertices that are on no face");
  EXPECT_EQ(model.n_file_vertices, 9U);
  EXPECT_EQ(model.mesh.n_vertices(), 8U);
  EXPECT_EQ(model.mesh.faces, CubeTriangles(false));
  EXPECT_EQ(model.unit_reason, "inferred: 50 units wide");  // the stray point does not count
  ExpectOutward(model.mesh);
}

// --- Units ----------------------------------------------------------------------------

TEST(ModelLoaderTest, UnitsAreGivenCommentedOrInferredAndImplausibleSizesWarned) {
  const std::filesystem::path dir = ScratchDir("units");
  const auto warnings_without_colour = [](const LoadedModel& model) {
    std::vector<std::string> w = model.warnings;
    std::erase(w, "no vertex colours: give the object's colour with --color");
    return w;
  };

  const LoadedModel mm = LoadModel(WriteFile(dir / "mm.ply", AsciiCubePly(104.4F)));
  EXPECT_EQ(mm.file_unit, LengthUnit::kMillimetre);
  EXPECT_EQ(mm.unit_reason, "inferred: 104 units wide");
  EXPECT_NEAR(BoundingBox(mm.mesh.vertices).Size().x(), 0.1044F, 1e-6F);
  EXPECT_TRUE(warnings_without_colour(mm).empty());

  const LoadedModel small_mm = LoadModel(WriteFile(dir / "small_mm.ply", AsciiCubePly(10.0F)));
  EXPECT_EQ(small_mm.file_unit, LengthUnit::kMillimetre);  // 10 units: the threshold itself is mm
  EXPECT_EQ(small_mm.unit_reason, "inferred: 10 units wide");

  const LoadedModel metres = LoadModel(WriteFile(dir / "m.ply", AsciiCubePly(0.25F)));
  EXPECT_EQ(metres.file_unit, LengthUnit::kMetre);
  EXPECT_EQ(metres.unit_reason, "inferred: 0.25 units wide");
  EXPECT_NEAR(BoundingBox(metres.mesh.vertices).Size().x(), 0.25F, 1e-6F);

  const LoadedModel large_m = LoadModel(WriteFile(dir / "nine.ply", AsciiCubePly(9.0F)));
  EXPECT_EQ(large_m.file_unit, LengthUnit::kMetre);
  EXPECT_EQ(warnings_without_colour(large_m), std::vector<std::string>{"the model is 9 m wide: are its units mm?"});

  const LoadedModel commented = LoadModel(WriteFile(dir / "commented.ply", AsciiCubePly(85.0F, "comment units: m\n")));
  EXPECT_EQ(commented.file_unit, LengthUnit::kMetre);
  EXPECT_EQ(commented.unit_reason, "a 'units: m' comment");
  EXPECT_EQ(warnings_without_colour(commented), std::vector<std::string>{"the model is 85 m wide: are its units mm?"});

  ModelLoadOptions given_mm;
  given_mm.unit = LengthUnit::kMillimetre;
  const LoadedModel tiny = LoadModel(WriteFile(dir / "tiny.ply", AsciiCubePly(0.9F, "comment units: m\n")), given_mm);
  EXPECT_EQ(tiny.file_unit, LengthUnit::kMillimetre);
  EXPECT_EQ(tiny.unit_reason, "given");
  EXPECT_EQ(warnings_without_colour(tiny), std::vector<std::string>{"the model is 0.9 mm wide: are its units m?"});

  const LoadedModel tiny_m = LoadModel(WriteFile(dir / "tiny_m.ply", AsciiCubePly(0.004F)));
  EXPECT_EQ(warnings_without_colour(tiny_m),
            std::vector<std::string>{"the model is 4 mm wide: expected an object held in a hand (2 cm - 2 m)"});
}

TEST(ModelLoaderTest, UnitAndSourceNames) {
  EXPECT_EQ(LengthUnitName(LengthUnit::kAuto), "auto");
  EXPECT_EQ(LengthUnitName(LengthUnit::kMillimetre), "mm");
  EXPECT_EQ(LengthUnitName(LengthUnit::kMetre), "m");
  for (const LengthUnit unit : {LengthUnit::kAuto, LengthUnit::kMillimetre, LengthUnit::kMetre}) {
    EXPECT_EQ(ParseLengthUnit(LengthUnitName(unit), "--units"), unit);
  }
  try {
    (void)ParseLengthUnit("cm", "--units");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--units: 'cm' is not a unit; expected auto, mm or m");
  }
  EXPECT_EQ(NormalSourceName(NormalSource::kFile), "file");
  EXPECT_EQ(NormalSourceName(NormalSource::kFaces), "faces (area-weighted)");
  EXPECT_EQ(NormalSourceName(NormalSource::kPca), "PCA over neighbours");
  EXPECT_EQ(ColorSourceName(ColorSource::kGiven), "given");
  EXPECT_EQ(ColorSourceName(ColorSource::kVertexColors), "vertex colours");
  EXPECT_EQ(ColorSourceName(ColorSource::kTexture), "texture");
  EXPECT_EQ(ColorSourceName(ColorSource::kNone), "none");
}

// --- Colour ---------------------------------------------------------------------------

TEST(ModelLoaderTest, GivenColourWinsAndMissingColourIsGrey) {
  const auto path = WriteFile(ScratchDir("colour") / "cube.ply", AsciiCubePly(50.0F));
  const LoadedModel none = LoadModel(path);
  EXPECT_EQ(none.color_source, ColorSource::kNone);
  EXPECT_EQ(none.solid_color, (Rgb8{128, 128, 128}));
  EXPECT_EQ(none.warnings, std::vector<std::string>{"no vertex colours: give the object's colour with --color"});
  ModelLoadOptions options;
  options.solid_color = Rgb8{12, 34, 56};
  const LoadedModel given = LoadModel(path, options);
  EXPECT_EQ(given.color_source, ColorSource::kGiven);
  EXPECT_EQ(given.solid_color, (Rgb8{12, 34, 56}));
  EXPECT_TRUE(given.warnings.empty());
}

// --- STL ------------------------------------------------------------------------------

TEST(ModelLoaderTest, BinaryStlIsRecognisedBySizeNotBySolid) {
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("stl_binary") / "cube.STL", BinaryStl(CubeFacets(40.0F, true))));
  EXPECT_EQ(model.format, "STL binary");
  EXPECT_EQ(model.n_file_faces, 12U);
  EXPECT_EQ(model.n_file_vertices, 36U);
  EXPECT_EQ(model.mesh.n_vertices(), 8U);  // identical corners merged
  EXPECT_EQ(model.mesh.n_faces(), 12U);
  EXPECT_EQ(model.normal_source, NormalSource::kFile);
  EXPECT_EQ(model.unit_reason, "inferred: 40 units wide");
  EXPECT_EQ(DiagnoseMesh(model.mesh).n_boundary_edges, 0U);
  ExpectOutward(model.mesh);
}

TEST(ModelLoaderTest, AsciiStlWithAndWithoutFacetNormals) {
  const std::filesystem::path dir = ScratchDir("stl_ascii");
  for (const bool with_normals : {true, false}) {
    std::string stl = "solid cube made by hand\n";
    for (const auto& facet : CubeFacets(40.0F, with_normals)) {
      stl += "  facet normal " + std::to_string(facet[0].x()) + " " + std::to_string(facet[0].y()) + " " +
             std::to_string(facet[0].z()) + "\n    outer loop\n";
      for (int c = 1; c < 4; ++c) {
        stl += "      vertex " + std::to_string(facet[static_cast<std::size_t>(c)].x()) + " " +
               std::to_string(facet[static_cast<std::size_t>(c)].y()) + " " +
               std::to_string(facet[static_cast<std::size_t>(c)].z()) + "\n";
      }
      stl += "    endloop\n  endfacet\n";
    }
    stl += "endsolid cube made by hand\n";
    const LoadedModel model = LoadModel(WriteFile(dir / (with_normals ? "normals.stl" : "zero.stl"), stl));
    EXPECT_EQ(model.format, "STL ascii");
    EXPECT_EQ(model.n_file_faces, 12U);
    EXPECT_EQ(model.mesh.n_vertices(), 8U);
    EXPECT_EQ(model.normal_source, with_normals ? NormalSource::kFile : NormalSource::kFaces);
    ExpectOutward(model.mesh);
  }
}

TEST(ModelLoaderTest, StlFacetsWoundAgainstTheirNormalAreRewound) {
  std::vector<std::array<Eigen::Vector3f, 4>> facets = CubeFacets(40.0F, true);
  std::swap(facets[3][1], facets[3][2]);
  const LoadedModel model = LoadModel(WriteFile(ScratchDir("stl_rewound") / "cube.stl", BinaryStl(facets)));
  EXPECT_EQ(model.warnings[0], "1 of 12 facets were wound against their stored normal; rewound them to match it");
  ExpectOutward(model.mesh);
}

// --- OBJ ------------------------------------------------------------------------------

std::string CubeObj(const std::string& preamble, bool vertex_colours) {
  std::string obj = preamble;
  for (const Eigen::Vector3f& c : CubeCorners(30.0F)) {
    obj += "v " + std::to_string(c.x()) + " " + std::to_string(c.y()) + " " + std::to_string(c.z()) +
           (vertex_colours ? " 0.2 0.4 0.6" : "") + "\n";
  }
  for (const auto& q : kCubeQuads) {
    obj += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + " " +
           std::to_string(q[3] + 1) + "\n";
  }
  return obj;
}

// A 2 × 2 24-bit BMP of one colour.
std::string SolidBmp(Rgb8 color) {
  std::string bmp = "BM" + Raw(std::uint32_t{54 + 16}, false) + Raw(std::uint32_t{0}, false) + Raw(std::uint32_t{54}, false);
  bmp += Raw(std::uint32_t{40}, false) + Raw(std::int32_t{2}, false) + Raw(std::int32_t{2}, false) +
         Raw(std::uint16_t{1}, false) + Raw(std::uint16_t{24}, false) + Raw(std::uint32_t{0}, false) +
         Raw(std::uint32_t{16}, false) + Raw(std::int32_t{2835}, false) + Raw(std::int32_t{2835}, false) +
         Raw(std::uint32_t{0}, false) + Raw(std::uint32_t{0}, false);
  for (int row = 0; row < 2; ++row) {
    for (int x = 0; x < 2; ++x) bmp += std::string{static_cast<char>(color.b), static_cast<char>(color.g), static_cast<char>(color.r)};
    bmp += std::string(2, '\0');  // rows pad to 4 bytes
  }
  return bmp;
}

TEST(ModelLoaderTest, ObjThroughAssimpWithVertexMaterialOrTextureColour) {
  const std::filesystem::path dir = ScratchDir("obj");
  const LoadedModel plain = LoadModel(WriteFile(dir / "plain.obj", CubeObj("# a cube\n", false)));
  EXPECT_EQ(plain.format, "OBJ");
  EXPECT_EQ(plain.n_file_vertices, 8U);
  EXPECT_EQ(plain.n_file_faces, 6U);
  EXPECT_EQ(plain.mesh.n_faces(), 12U);
  EXPECT_EQ(plain.color_source, ColorSource::kNone);
  EXPECT_EQ(plain.normal_source, NormalSource::kFaces);
  EXPECT_EQ(plain.unit_reason, "inferred: 30 units wide");
  ExpectOutward(plain.mesh);

  const LoadedModel coloured = LoadModel(WriteFile(dir / "coloured.obj", CubeObj("", true)));
  EXPECT_EQ(coloured.color_source, ColorSource::kVertexColors);
  EXPECT_EQ(coloured.solid_color, (Rgb8{51, 102, 153}));

  WriteFile(dir / "red.mtl", "newmtl red\nKd 0.8 0.2 0.1\n");
  const LoadedModel material = LoadModel(WriteFile(dir / "material.obj", CubeObj("mtllib red.mtl\nusemtl red\n", false)));
  EXPECT_EQ(material.color_source, ColorSource::kTexture);
  EXPECT_EQ(material.solid_color, (Rgb8{204, 51, 26}));

  WriteFile(dir / "texture.bmp", SolidBmp({10, 200, 30}));
  WriteFile(dir / "textured.mtl", "newmtl textured\nKd 1 1 1\nmap_Kd texture.bmp\n");
  const LoadedModel textured =
      LoadModel(WriteFile(dir / "textured.obj", CubeObj("mtllib textured.mtl\nusemtl textured\n", false)));
  EXPECT_EQ(textured.color_source, ColorSource::kTexture);
  EXPECT_EQ(textured.solid_color, (Rgb8{10, 200, 30}));
}

// --- Saving ---------------------------------------------------------------------------

TEST(ModelLoaderTest, SavedPlyLoadsBackEqual) {
  Mesh mesh = UvSphere(0.05F, {0.01F, -0.02F, 0.3F});
  mesh.normals = AreaWeightedVertexNormals(mesh);
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    mesh.colors.push_back({static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(255 - i), 7});
  }
  const auto path = ScratchDir("save_ply") / "sphere.ply";
  SaveModelPly(mesh, path);
  const LoadedModel model = LoadModel(path);
  EXPECT_EQ(model.format, "PLY binary_little_endian");
  EXPECT_EQ(model.unit_reason, "a 'units: mm' comment");
  EXPECT_EQ(model.normal_source, NormalSource::kFile);
  EXPECT_EQ(model.color_source, ColorSource::kVertexColors);
  EXPECT_TRUE(model.warnings.empty());
  ASSERT_EQ(model.mesh.n_vertices(), mesh.n_vertices());
  for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
    EXPECT_LT((model.mesh.vertices[i] - mesh.vertices[i]).norm(), 1e-7F) << i;  // float round-off of m <-> mm
    EXPECT_LT((model.mesh.normals[i] - mesh.normals[i]).norm(), 1e-6F) << i;
    EXPECT_EQ(model.mesh.colors[i], mesh.colors[i]) << i;
  }
  EXPECT_EQ(model.mesh.faces, mesh.faces);

  Mesh points;
  points.vertices = {{0.0F, 0.0F, 0.0F}, {0.1F, 0.0F, 0.0F}, {0.0F, 0.1F, 0.0F}};
  points.normals = {{0.0F, 0.0F, 1.0F}, {0.0F, 0.0F, 1.0F}, {0.0F, 0.0F, 1.0F}};
  const auto points_path = path.parent_path() / "points.ply";
  SaveModelPly(points, points_path);
  const LoadedModel scan = LoadModel(points_path);
  EXPECT_EQ(scan.mesh.n_faces(), 0U);
  EXPECT_TRUE(scan.mesh.vertices[1].isApprox(points.vertices[1]));

  EXPECT_EQ([&] {
    try {
      SaveModelPly(points, path.parent_path() / "no_such_folder" / "x.ply");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }(), (path.parent_path() / "no_such_folder" / "x.ply").string() +
           ": cannot be written (No such file or directory); expected a writable path");
}

// --- Bad input: one exact line each -----------------------------------------------------

class ModelLoaderErrorTest : public ::testing::Test {
 protected:
  // One folder per test: ctest runs the tests in parallel processes, and a shared one was
  // emptied under a neighbour's feet.
  std::filesystem::path dir_ =
      ScratchDir(std::string("model_errors-") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::string ErrorFor(const std::string& name, const std::string& bytes) { return ErrorOf(WriteFile(dir_ / name, bytes)); }
  std::string P(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(ModelLoaderErrorTest, MissingEmptyAndUnknownFiles) {
  EXPECT_EQ(ErrorOf(dir_ / "absent.ply"), P("absent.ply") + ": no such file; expected a model file (.ply, .stl or .obj)");
  EXPECT_EQ(ErrorOf(dir_), dir_.string() + ": is a folder; expected a model file (.ply, .stl or .obj)");
  EXPECT_EQ(ErrorFor("empty.ply", ""), P("empty.ply") + ": the file is empty; expected a PLY model");
  EXPECT_EQ(ErrorFor("empty.stl", ""), P("empty.stl") + ": the file is empty; expected an STL model");
  EXPECT_EQ(ErrorFor("empty.obj", ""), P("empty.obj") + ": the file is empty; expected an OBJ model");
  EXPECT_EQ(ErrorFor("model.xyz", "1 2 3\n"), P("model.xyz") + ": unknown model format '.xyz'; expected .ply, .stl or .obj");
  EXPECT_EQ(ErrorFor("model", "ply\n"), P("model") + ": unknown model format ''; expected .ply, .stl or .obj");
}

TEST_F(ModelLoaderErrorTest, WrongMagic) {
  EXPECT_EQ(ErrorFor("off.ply", "OFF\n8 6 0\n"), P("off.ply") + ": does not start with 'ply'; expected a PLY file");
  EXPECT_EQ(ErrorFor("short.stl", "not an stl"),
            P("short.stl") + ": is 10 bytes, too short for a binary STL (84 bytes or more), and does not start with "
                             "'solid' (ASCII STL); expected an STL file");
  EXPECT_EQ(ErrorFor("junk.stl", std::string(100, 'x')),
            P("junk.stl") + ": is 100 bytes, not 84 + 50 * 2021161080 = 101058054084 for the 2021161080 triangles its "
                            "header counts, and does not start with 'solid' (ASCII STL); expected an STL file");
  std::string truncated = BinaryStl(CubeFacets(40.0F, true));
  truncated.resize(truncated.size() - 30);
  EXPECT_EQ(ErrorFor("truncated.stl", truncated),
            P("truncated.stl") + ": starts with 'solid' but is not text, and is 654 bytes, not 84 + 50 * 12 = 684 for "
                                 "the 12 triangles its header counts (truncated binary STL?); expected an STL file");
}

TEST_F(ModelLoaderErrorTest, TruncatedBodiesAndAbsurdCounts) {
  Mesh cube;
  cube.vertices = CubeCorners(50.0F);
  cube.faces = CubeTriangles(false);
  const std::string whole = BinaryMeshPly(cube);
  const std::size_t body_start = whole.find("end_header\n") + 11;
  EXPECT_EQ(ErrorFor("cut_vertices.ply", whole.substr(0, body_start + 5 * 12 + 7)),
            P("cut_vertices.ply") + ": body ends after 5 of 8 vertices; the header promised more (truncated file?)");
  EXPECT_EQ(ErrorFor("cut_faces.ply", whole.substr(0, whole.size() - 3)),
            P("cut_faces.ply") + ": body ends after 11 of 12 faces; the header promised more (truncated file?)");

  // Counts far beyond the body: found at the end of the body, not by allocating first
  // (the 252-byte body holds 21 vertices' worth of bytes).
  std::string absurd = whole;
  absurd.replace(absurd.find("element vertex 8"), 16, "element vertex 2000000000");
  EXPECT_EQ(ErrorFor("absurd_vertices.ply", absurd),
            P("absurd_vertices.ply") + ": body ends after 21 of 2000000000 vertices; the header promised more (truncated file?)");
  std::string absurd_faces = whole;
  absurd_faces.replace(absurd_faces.find("element face 12"), 15, "element face 4000000000");
  EXPECT_EQ(ErrorFor("absurd_faces.ply", absurd_faces),
            P("absurd_faces.ply") + ": body ends after 12 of 4000000000 faces; the header promised more (truncated file?)");
  std::string beyond_int = whole;
  beyond_int.replace(beyond_int.find("element vertex 8"), 16, "element vertex 4294967295");
  EXPECT_EQ(ErrorFor("beyond_int.ply", beyond_int),
            P("beyond_int.ply") + ": the header declares 4294967295 vertices; expected at most 2147483647");
  std::string huge_list = whole.substr(0, body_start + 8 * 12);
  huge_list += '\xff';  // a polygon of 255 corners, with 8 bytes after it
  huge_list += std::string(8, '\0');
  EXPECT_EQ(ErrorFor("huge_list.ply", huge_list),
            P("huge_list.ply") + ": body ends after 0 of 12 faces; the header promised more (truncated file?)");

  std::string ascii = AsciiCubePly(50.0F);
  ascii.resize(ascii.rfind("4 "));  // drop the last face
  EXPECT_EQ(ErrorFor("ascii_short.ply", ascii),
            P("ascii_short.ply") + ": body ends after 5 of 6 faces; the header promised more (truncated file?)");
}

TEST_F(ModelLoaderErrorTest, NonFiniteVertices) {
  std::string ascii = AsciiCubePly(50.0F);
  const std::size_t third_vertex = ascii.find("0.000000 50.000000 0.000000\n");
  ascii.replace(third_vertex, 8, "nan");
  EXPECT_EQ(ErrorFor("nan.ply", ascii), P("nan.ply") + ": vertex 2 has a non-finite coordinate (nan); expected finite numbers");

  Mesh cube;
  cube.vertices = CubeCorners(50.0F);
  cube.vertices[6].y() = -std::numeric_limits<float>::infinity();
  cube.faces = CubeTriangles(false);
  EXPECT_EQ(ErrorFor("inf.ply", BinaryMeshPly(cube)),
            P("inf.ply") + ": vertex 6 has a non-finite coordinate (-inf); expected finite numbers");
  std::string overflow = AsciiCubePly(50.0F);
  overflow.replace(overflow.find("50.000000 50.000000 50.000000"), 9, "1e39");
  EXPECT_EQ(ErrorFor("overflow.ply", overflow),
            P("overflow.ply") + ": vertex 7 has a non-finite coordinate (inf); expected finite numbers");

  std::vector<std::array<Eigen::Vector3f, 4>> facets = CubeFacets(40.0F, true);
  facets[4][2].z() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ErrorFor("nan.stl", BinaryStl(facets)),
            P("nan.stl") + ": facet 4 has a non-finite coordinate (nan); expected finite numbers");
}

TEST_F(ModelLoaderErrorTest, FacesPastTheVertexList) {
  std::string ascii = AsciiCubePly(50.0F);
  ascii.replace(ascii.find("4 0 2 3 1"), 9, "4 0 2 3 17");
  EXPECT_EQ(ErrorFor("past.ply", ascii), P("past.ply") + ": face 0 refers to vertex 17, but there are only 8 vertices");
  ascii = AsciiCubePly(50.0F);
  ascii.replace(ascii.find("4 2 6 7 3"), 9, "4 2 -1 7 3");
  EXPECT_EQ(ErrorFor("negative.ply", ascii), P("negative.ply") + ": face 3 refers to vertex -1; expected indices from 0 to 7");
}

TEST_F(ModelLoaderErrorTest, TooFewUsablePoints) {
  Mesh two;
  two.vertices = {{0.0F, 0.0F, 0.0F}, {1.0F, 0.0F, 0.0F}};
  EXPECT_EQ(ErrorFor("two.ply", BinaryMeshPly(two)),
            P("two.ply") + ": has too few usable points (2 distinct vertex positions); expected at least 3");
  Mesh same;
  same.vertices = {{1.0F, 2.0F, 3.0F}, {1.0F, 2.0F, 3.0F}, {1.0F, 2.0F, 3.0F}, {1.0F, 2.0F, 3.0F}};
  EXPECT_EQ(ErrorFor("same.ply", BinaryMeshPly(same)),
            P("same.ply") + ": has too few usable points (1 distinct vertex positions); expected at least 3");
  EXPECT_EQ(ErrorFor("empty_solid.stl", "solid nothing\nendsolid nothing\n"),
            P("empty_solid.stl") + ": has too few usable points (0 distinct vertex positions); expected at least 3");
  EXPECT_EQ(ErrorFor("nothing.obj", "# only a comment\n"),
            P("nothing.obj") + ": has too few usable points (0 distinct vertex positions); expected at least 3");
}

TEST_F(ModelLoaderErrorTest, MalformedAsciiNumbers) {
  std::string ascii = AsciiCubePly(50.0F);
  ascii.replace(ascii.find("50.000000 0.000000 0.000000"), 9, "5O.0");
  EXPECT_EQ(ErrorFor("letter.ply", ascii), P("letter.ply") + ": line 11: vertex 1 property x is '5O.0'; expected a float");
  ascii = AsciiCubePly(50.0F);
  ascii.replace(ascii.find("4 4 5 7 6"), 9, "4 4 5 x 6");
  EXPECT_EQ(ErrorFor("index.ply", ascii),
            P("index.ply") + ": line 19: face 1 property vertex_indices is 'x'; expected an int (a whole number from "
                             "-2147483648 to 2147483647)");
  ascii = AsciiCubePly(50.0F);
  ascii.replace(ascii.find("4 4 5 7 6"), 1, "300");
  EXPECT_EQ(ErrorFor("count.ply", ascii),
            P("count.ply") + ": line 19: face 1 property vertex_indices count is '300'; expected a uchar (a whole number "
                             "from 0 to 255)");
  EXPECT_EQ(ErrorFor("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n"),
            P("bad.stl") + ": line 4: 'zero' is not a number; expected a vertex coordinate");
  EXPECT_EQ(ErrorFor("cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"),
            P("cut.stl") + ": ends inside facet 0; expected 'endfacet' and 'endsolid' (truncated file?)");
  EXPECT_EQ(ErrorFor("word.stl", "solid x\nfacet normal 0 0 1\nouter lop\n"),
            P("word.stl") + ": line 3: 'lop' where 'loop' was expected");
}

TEST_F(ModelLoaderErrorTest, MalformedPlyHeaders) {
  const std::string rest = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(ErrorFor("middle.ply", "ply\nformat binary_middle_endian 1.0\n" + rest),
            P("middle.ply") + ": line 2: format 'binary_middle_endian 1.0' is not supported; expected ascii, "
                              "binary_little_endian or binary_big_endian 1.0");
  EXPECT_EQ(ErrorFor("version.ply", "ply\nformat ascii 2.0\n" + rest),
            P("version.ply") + ": line 2: format 'ascii 2.0' is not supported; expected ascii, binary_little_endian "
                               "or binary_big_endian 1.0");
  EXPECT_EQ(ErrorFor("no_format.ply", "ply\n" + rest),
            P("no_format.ply") + ": the header has no 'format' line; expected e.g. 'format binary_little_endian 1.0'");
  EXPECT_EQ(ErrorFor("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
            P("no_end.ply") + ": the header has no 'end_header' line; expected a PLY header");
  EXPECT_EQ(ErrorFor("type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n"),
            P("type.ply") + ": line 4: property x has type 'float128'; expected char, uchar, short, ushort, int, uint, "
                            "float, double or int8 .. float64");
  EXPECT_EQ(ErrorFor("no_z.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n"),
            P("no_z.ply") + ": element vertex has no property z; expected properties x, y and z");
  EXPECT_EQ(ErrorFor("no_vertex.ply", "ply\nformat ascii 1.0\nelement point 3\nproperty float x\nend_header\n"),
            P("no_vertex.ply") + ": the header declares no 'element vertex'; expected vertices with x, y, z");
  EXPECT_EQ(ErrorFor("keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\n"),
            P("keyword.ply") + ": line 3: unknown header keyword 'elemnt'; expected format, comment, element, property "
                               "or end_header");
  EXPECT_EQ(ErrorFor("float_index.ply", "ply\nformat ascii 1.0\n" + rest.substr(0, rest.find("end_header")) +
                                            "element face 1\nproperty list uchar float vertex_indices\nend_header\n"),
            P("float_index.ply") + ": line 8: face list vertex_indices has item type 'float'; expected an integer type");
}

// --- The shared real models -------------------------------------------------------------

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Bounding box and diameter against models_info.json (mm). `box_tolerance_mm` per model.
void ExpectMatchesInfo(const LoadedModel& model, const nlohmann::json& info, double box_tolerance_mm) {
  const AxisAlignedBox box = BoundingBox(model.mesh.vertices);
  const Eigen::Vector3d min_mm = 1000.0 * box.min.cast<double>();
  const Eigen::Vector3d size_mm = 1000.0 * box.Size().cast<double>();
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(min_mm[k], info.at(std::string("min_") + axes[k]).get<double>(), box_tolerance_mm) << axes[k];
    EXPECT_NEAR(size_mm[k], info.at(std::string("size_") + axes[k]).get<double>(), box_tolerance_mm) << axes[k];
  }
  const double diameter_mm = info.at("diameter").get<double>();
  EXPECT_NEAR(1000.0 * static_cast<double>(Diameter(model.mesh.vertices)), diameter_mm, 0.005 * diameter_mm);
  EXPECT_EQ(model.file_unit, LengthUnit::kMillimetre);
  for (const Eigen::Vector3f& n : model.mesh.normals) ASSERT_NEAR(n.norm(), 1.0F, 1e-5F);
}

// BOP computed LineMOD's models_info.json from the full-resolution models; these are the
// decimated "eval" models, whose recomputed box differs by up to the figure recorded in
// verification.json (0.05-0.10 mm, 0.86 mm for the eggbox). The tolerance is that figure
// plus 0.01 mm for float round-off.
TEST(ModelLoaderSharedDataTest, LineModModelsMatchTheirInfo) {
  const std::filesystem::path dir = SharedDataDir() / "models";
  TOUCHTRACK_REQUIRE_PATH(dir / "models_info.json");
  const nlohmann::json infos = ReadJson(dir / "models_info.json");
  const nlohmann::json verification = ReadJson(dir / "verification.json");
  std::size_t n_models = 0;
  for (const auto& [obj_id, info] : infos.items()) {
    const std::string name = info.at("name").get<std::string>();
    SCOPED_TRACE(name);
    const LoadedModel model = LoadModel(dir / info.at("file").get<std::string>());
    EXPECT_EQ(model.format, "PLY binary_little_endian");
    EXPECT_EQ(model.unit_reason.rfind("inferred: ", 0), 0U) << model.unit_reason;
    EXPECT_EQ(model.normal_source, NormalSource::kFaces);
    EXPECT_EQ(model.n_file_vertices, verification.at(name).at("vertices").get<std::size_t>());
    EXPECT_EQ(model.n_file_faces, verification.at(name).at("faces").get<std::size_t>());
    ExpectMatchesInfo(model, info, verification.at(name).at("recomputed_info_max_abs_diff_mm").get<double>() + 0.01);
    ++n_models;
  }
  EXPECT_EQ(n_models, 8U);
}

// These models_info.json were computed from the PLYs themselves: 0.01 mm.
TEST(ModelLoaderSharedDataTest, RealSequenceModelsMatchTheirInfo) {
  const std::filesystem::path real = SharedDataDir() / "real";
  TOUCHTRACK_REQUIRE_PATH(real);
  std::size_t n_models = 0;
  for (const char* sequence : {"pcl-milk", "m3t-realsense", "visp-castle"}) {
    const std::filesystem::path dir = real / sequence / "models";
    if (!std::filesystem::exists(dir / "models_info.json")) continue;
    const nlohmann::json infos = ReadJson(dir / "models_info.json");
    for (const auto& [obj_id, info] : infos.items()) {
      char file[32];
      std::snprintf(file, sizeof file, "obj_%06d.ply", std::stoi(obj_id));
      SCOPED_TRACE(std::string(sequence) + "/" + file);
      const LoadedModel model = LoadModel(dir / file);
      EXPECT_EQ(model.unit_reason, "a 'units: mm' comment");
      EXPECT_EQ(model.normal_source, NormalSource::kFile);
      ExpectMatchesInfo(model, info, 0.01);
      ++n_models;
    }
  }
  EXPECT_EQ(n_models, 4U);
}

TEST(ModelLoaderSharedDataTest, PclMilkIsAColouredPointScanWithFileNormals) {
  const std::filesystem::path path = SharedDataDir() / "real" / "pcl-milk" / "models" / "obj_000001.ply";
  TOUCHTRACK_REQUIRE_PATH(path);
  const LoadedModel model = LoadModel(path);
  EXPECT_EQ(model.mesh.n_vertices(), 13704U);
  EXPECT_EQ(model.mesh.n_faces(), 0U);
  EXPECT_EQ(model.normal_source, NormalSource::kFile);
  EXPECT_EQ(model.color_source, ColorSource::kVertexColors);
  EXPECT_TRUE(model.warnings.empty());
}

}  // namespace
}  // namespace touchtrack
