#include "io/stl_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

constexpr std::size_t kBinaryHeaderBytes = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kBinaryFacetBytes = 50;   // normal, 3 corners (12 floats) + uint16 attribute

struct StlTriangle {
  Eigen::Vector3f normal;  // as stored; may be zero or garbage
  std::array<Eigen::Vector3f, 3> corners;
};

template <typename T>
T LoadLittleEndian(const char* p) {
  std::array<char, sizeof(T)> raw{};
  std::memcpy(raw.data(), p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw.begin(), raw.end());
  return std::bit_cast<T>(raw);
}

// Merges identical corners into shared vertices and turns facet normals into area-weighted
// vertex normals. A facet whose stored normal is usable but points against its winding is
// rewound to match the normal; when any facet lacks a usable normal, the vertex normals are
// left to LoadModel (area-weighted from the winding).
void BuildMesh(const std::vector<StlTriangle>& triangles, ModelFileContents& out) {
  Mesh& mesh = out.mesh;
  std::unordered_map<Eigen::Vector3f, int, ExactPositionHash> index_of;
  index_of.reserve(triangles.size());
  std::vector<Eigen::Vector3f> weighted_normals;
  std::size_t n_without_normal = 0;
  std::size_t n_rewound = 0;
  std::size_t n_collapsed = 0;
  for (const StlTriangle& triangle : triangles) {
    Eigen::Vector3i face;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f position = triangle.corners[static_cast<std::size_t>(k)] + Eigen::Vector3f::Zero();  // -0 -> +0
      const auto [it, inserted] = index_of.emplace(position, static_cast<int>(mesh.vertices.size()));
      if (inserted) {
        mesh.vertices.push_back(position);
        weighted_normals.emplace_back(Eigen::Vector3f::Zero());
      }
      face[k] = it->second;
    }
    if (face[0] == face[1] || face[1] == face[2] || face[2] == face[0]) {
      ++n_collapsed;
      continue;
    }
    const Eigen::Vector3f& a = mesh.vertices[static_cast<std::size_t>(face[0])];
    const Eigen::Vector3f& b = mesh.vertices[static_cast<std::size_t>(face[1])];
    const Eigen::Vector3f& c = mesh.vertices[static_cast<std::size_t>(face[2])];
    const Eigen::Vector3f twice_area_normal = (b - a).cross(c - a);
    const float stored_length = triangle.normal.norm();
    Eigen::Vector3f contribution = twice_area_normal;
    if (std::isfinite(stored_length) && stored_length > 0.0F) {
      const Eigen::Vector3f unit_normal = triangle.normal / stored_length;
      if (twice_area_normal.dot(unit_normal) < 0.0F) {
        std::swap(face[1], face[2]);
        ++n_rewound;
      }
      contribution = twice_area_normal.norm() * unit_normal;
    } else {
      ++n_without_normal;
    }
    for (int k = 0; k < 3; ++k) weighted_normals[static_cast<std::size_t>(face[k])] += contribution;
    mesh.faces.push_back(face);
  }
  if (n_collapsed > 0) {
    out.warnings.push_back(std::to_string(n_collapsed) + " facets with repeated corners were dropped");
  }
  if (n_rewound > 0) {
    out.warnings.push_back(std::to_string(n_rewound) + " of " + std::to_string(triangles.size()) +
                           " facets were wound against their stored normal; rewound them to match it");
  }
  if (n_without_normal == 0 && !mesh.faces.empty()) {
    for (Eigen::Vector3f& n : weighted_normals) {
      const float length = n.norm();
      n = length > 0.0F ? Eigen::Vector3f(n / length) : Eigen::Vector3f::Zero();
    }
    mesh.normals = std::move(weighted_normals);
  }
}

bool StartsWithSolid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) ++i;
  return bytes.substr(i, 5) == "solid";
}

std::vector<StlTriangle> ReadBinaryTriangles(const std::filesystem::path& path, std::string_view bytes,
                                             std::size_t n_triangles) {
  std::vector<StlTriangle> triangles;
  triangles.reserve(n_triangles);
  for (std::size_t i = 0; i < n_triangles; ++i) {
    const char* p = bytes.data() + kBinaryHeaderBytes + i * kBinaryFacetBytes;
    std::array<float, 12> values{};
    for (std::size_t k = 0; k < values.size(); ++k) values[k] = LoadLittleEndian<float>(p + 4 * k);
    StlTriangle triangle;
    triangle.normal = {values[0], values[1], values[2]};
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t k = 0; k < 3; ++k) {
        const float v = values[3 + 3 * c + k];
        if (!std::isfinite(v)) throw FileError(path, NonFiniteCoordinateProblem("facet", i, v));
        triangle.corners[c][static_cast<int>(k)] = v;
      }
    }
    triangles.push_back(triangle);
  }
  return triangles;
}

// Whitespace-separated words of an ASCII STL, with line numbers.
class StlWords {
 public:
  explicit StlWords(std::string_view text) : text_(text) {}

  std::optional<std::string_view> Next() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void SkipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool SameWord(std::string_view word, std::string_view keyword) {
  return word.size() == keyword.size() &&
         std::equal(word.begin(), word.end(), keyword.begin(), [](char a, char b) {
           return (a >= 'A' && a <= 'Z' ? static_cast<char>(a - 'A' + 'a') : a) == b;
         });
}

std::vector<StlTriangle> ReadAsciiTriangles(const std::filesystem::path& path, std::string_view bytes,
                                            ModelFileContents& out) {
  StlWords words(bytes);
  std::vector<StlTriangle> triangles;
  std::size_t n_facets = 0;
  std::size_t n_small = 0;
  const auto at_line = [&](const std::string& what) { return FileError(path, "line " + std::to_string(words.line()) + ": " + what); };
  const auto in_facet_end = [&] {
    return FileError(path, "ends inside facet " + std::to_string(n_facets) + "; expected 'endfacet' and 'endsolid' (truncated file?)");
  };
  const auto expect = [&](std::string_view keyword) {
    const std::optional<std::string_view> word = words.Next();
    if (!word) throw in_facet_end();
    if (!SameWord(*word, keyword)) {
      throw at_line("'" + std::string(*word) + "' where '" + std::string(keyword) + "' was expected");
    }
  };
  const auto number = [&](std::string_view what) {
    const std::optional<std::string_view> word = words.Next();
    if (!word) throw in_facet_end();
    std::string_view digits = *word;
    if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
    float value = 0.0F;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ptr != digits.data() + digits.size() || (ec != std::errc{} && ec != std::errc::result_out_of_range)) {
      throw at_line("'" + std::string(*word) + "' is not a number; expected " + std::string(what));
    }
    if (ec == std::errc::result_out_of_range) value = std::numeric_limits<float>::infinity();
    return value;
  };

  bool in_solid = false;
  bool ended = false;
  while (const std::optional<std::string_view> word = words.Next()) {
    if (SameWord(*word, "solid") && !in_solid) {
      words.SkipLine();  // the solid's name
      in_solid = true;
      ended = false;
    } else if (SameWord(*word, "endsolid") && in_solid) {
      words.SkipLine();
      in_solid = false;
      ended = true;
    } else if (SameWord(*word, "facet") && in_solid) {
      expect("normal");
      StlTriangle triangle;
      for (int k = 0; k < 3; ++k) triangle.normal[k] = number("a facet normal component");
      expect("outer");
      expect("loop");
      std::vector<Eigen::Vector3f> corners;
      while (true) {
        const std::optional<std::string_view> corner_word = words.Next();
        if (!corner_word) throw in_facet_end();
        if (SameWord(*corner_word, "endloop")) break;
        if (!SameWord(*corner_word, "vertex")) {
          throw at_line("'" + std::string(*corner_word) + "' where 'vertex' or 'endloop' was expected");
        }
        Eigen::Vector3f corner;
        for (int k = 0; k < 3; ++k) {
          corner[k] = number("a vertex coordinate");
          if (!std::isfinite(corner[k])) throw FileError(path, NonFiniteCoordinateProblem("facet", n_facets, corner[k]));
        }
        corners.push_back(corner);
      }
      expect("endfacet");
      if (corners.size() < 3) ++n_small;
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
        triangle.corners = {corners[0], corners[k], corners[k + 1]};
        triangles.push_back(triangle);
      }
      ++n_facets;
    } else {
      throw at_line("'" + std::string(*word) + "' where " +
                    (in_solid ? "'facet' or 'endsolid'" : "'solid' or the end of the file") + " was expected");
    }
  }
  if (!ended) out.warnings.push_back("the ASCII STL has no final 'endsolid'; the file may be truncated");
  if (n_small > 0) out.warnings.push_back(std::to_string(n_small) + " facets with fewer than 3 vertices were skipped");
  out.n_file_faces = n_facets;
  return triangles;
}

}  // namespace

ModelFileContents ReadStl(const std::filesystem::path& path, std::string_view bytes) {
  ModelFileContents out;
  std::optional<std::uint64_t> n_binary_triangles;
  if (bytes.size() >= kBinaryHeaderBytes) n_binary_triangles = LoadLittleEndian<std::uint32_t>(bytes.data() + 80);
  const auto binary_bytes = [&] { return kBinaryHeaderBytes + kBinaryFacetBytes * *n_binary_triangles; };
  if (n_binary_triangles && bytes.size() == binary_bytes()) {
    out.format = "STL binary";
    const auto n_triangles = static_cast<std::size_t>(*n_binary_triangles);
    out.n_file_faces = n_triangles;
    out.n_file_vertices = 3 * n_triangles;
    BuildMesh(ReadBinaryTriangles(path, bytes, n_triangles), out);
    return out;
  }
  const bool is_text = bytes.find('\0') == std::string_view::npos;
  const std::string size_text = std::to_string(bytes.size()) + " bytes";
  if (StartsWithSolid(bytes) && is_text) {
    out.format = "STL ascii";
    const std::vector<StlTriangle> triangles = ReadAsciiTriangles(path, bytes, out);
    out.n_file_vertices = 3 * triangles.size();
    BuildMesh(triangles, out);
    return out;
  }
  if (!n_binary_triangles) {
    throw FileError(path, "is " + size_text + ", too short for a binary STL (84 bytes or more), and does not start "
                                              "with 'solid' (ASCII STL); expected an STL file");
  }
  const std::string binary_text = "not 84 + 50 * " + std::to_string(*n_binary_triangles) + " = " +
                                  std::to_string(binary_bytes()) + " for the " + std::to_string(*n_binary_triangles) +
                                  " triangles its header counts";
  if (StartsWithSolid(bytes)) {
    throw FileError(path, "starts with 'solid' but is not text, and is " + size_text + ", " + binary_text +
                              " (truncated binary STL?); expected an STL file");
  }
  throw FileError(path, "is " + size_text + ", " + binary_text +
                            ", and does not start with 'solid' (ASCII STL); expected an STL file");
}

}  // namespace touchtrack
