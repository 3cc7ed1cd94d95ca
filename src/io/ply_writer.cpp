// SaveModelPly: binary little-endian PLY in millimetres, which LoadModel reads back exactly
// (up to float round-off of the metre <-> millimetre scaling).
#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"

namespace touchtrack {
namespace {

constexpr float kMillimetresPerMetre = 1000.0F;

template <typename T>
void AppendLittleEndian(std::vector<char>& out, T value) {
  auto raw = std::bit_cast<std::array<char, sizeof(T)>>(value);
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  out.insert(out.end(), raw.begin(), raw.end());
}

}  // namespace

void SaveModelPly(const Mesh& mesh_m, const std::filesystem::path& path) {
  assert(mesh_m.normals.empty() || mesh_m.normals.size() == mesh_m.vertices.size());
  assert(mesh_m.colors.empty() || mesh_m.colors.size() == mesh_m.vertices.size());
  const bool has_normals = mesh_m.HasNormals();
  const bool has_colors = mesh_m.HasColors();

  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by touchtrack\ncomment units: mm\n";
  header += "element vertex " + std::to_string(mesh_m.n_vertices()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (has_normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  if (has_colors) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (mesh_m.HasFaces()) {
    header += "element face " + std::to_string(mesh_m.n_faces()) + "\nproperty list uchar int vertex_indices\n";
  }
  header += "end_header\n";

  std::vector<char> body;
  body.reserve(mesh_m.n_vertices() * 27 + mesh_m.n_faces() * 13);
  for (std::size_t i = 0; i < mesh_m.n_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) AppendLittleEndian(body, mesh_m.vertices[i][k] * kMillimetresPerMetre);
    if (has_normals) {
      for (int k = 0; k < 3; ++k) AppendLittleEndian(body, mesh_m.normals[i][k]);
    }
    if (has_colors) {
      body.push_back(static_cast<char>(mesh_m.colors[i].r));
      body.push_back(static_cast<char>(mesh_m.colors[i].g));
      body.push_back(static_cast<char>(mesh_m.colors[i].b));
    }
  }
  for (const Eigen::Vector3i& face : mesh_m.faces) {
    body.push_back(3);
    for (int k = 0; k < 3; ++k) AppendLittleEndian<std::int32_t>(body, face[k]);
  }

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw FileError(path, std::string("cannot be written (") + std::strerror(errno) + "); expected a writable path");
  }
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) {
    throw FileError(path, std::string("writing failed (") + std::strerror(errno) + "); expected a writable path");
  }
}

}  // namespace touchtrack
