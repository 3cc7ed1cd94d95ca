// LoadModel: read the file with the reader for its extension, then settle what every
// model must have: metres, unit outward normals and a solid colour.
//
// Order of the steps, and the rules:
// 1. Vertices on no face of a mesh are dropped (with a warning): they have no face normal,
//    and they are usually left-overs of editing. Point-only scans keep every point.
// 2. At least 3 distinct positions must remain.
// 3. Units: the given one; else a "units: mm" / "units: m" comment; else inferred from the
//    largest side of the bounding box: objects held in a hand are 2 cm – 2 m, so a side of
//    10 units or more is millimetres (a 10-unit model is then 10 mm, twice below the range,
//    where as metres it would be five times above it), and less is metres. A result wider
//    than 3 m or smaller than 5 mm is warned about.
// 4. Winding: a closed mesh (no boundary edge once vertices at the same position are
//    joined) with a negative signed volume has its faces flipped. An open mesh has no
//    inside, so its winding is left as it is unless the file's normals say otherwise.
// 5. Normals: the file's, renormalised, turned to agree with the winding of a closed mesh
//    (or the winding of an open mesh turned to agree with them); a zero or non-finite file
//    normal is recomputed. Without file normals: area-weighted face normals, or PCA over
//    neighbours for a point-only scan. A vertex that still has none (it is only on
//    zero-area faces) gets a PCA normal.
// 6. Colour: the given one; else the mean of the vertex colours; else the OBJ materials'
//    texture or diffuse colour; else mid grey with a warning.
#include "touchtrack/io/model_loader.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <unordered_set>
#include <vector>

#include "io/model_file_contents.h"
#include "io/obj_reader.h"
#include "io/ply_reader.h"
#include "io/stl_reader.h"
#include "touchtrack/core/error.h"
#include "touchtrack/scene/normal_estimation.h"

namespace touchtrack {
namespace {

constexpr float kMillimetreMinSpan = 10.0F;    // largest side, in file units, from which numbers are mm
constexpr float kPlausibleMaxWidthM = 3.0F;    // wider than this is warned about
constexpr float kPlausibleMinWidthM = 0.005F;  // smaller than this is warned about
constexpr float kMetresPerMillimetre = 0.001F;
constexpr Rgb8 kDefaultColor{128, 128, 128};

// "104" for 104.43, "0.912" for 0.91234: whole numbers from 10 up, else 3 significant digits.
std::string NumberText(double value) {
  char buffer[64];
  if (std::abs(value) >= 10.0) {
    std::snprintf(buffer, sizeof buffer, "%.0f", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
  }
  return buffer;
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw FileError(path, "no such file; expected a model file (.ply, .stl or .obj)");
  }
  if (std::filesystem::is_directory(status)) {
    throw FileError(path, "is a folder; expected a model file (.ply, .stl or .obj)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw FileError(path, std::string("cannot be opened (") + std::strerror(errno) + "); expected a readable model file");
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    throw FileError(path, std::string("cannot be read (") + std::strerror(errno) + "); expected a readable model file");
  }
  return bytes;
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; });
  return extension;
}

void DropUnreferencedVertices(Mesh& mesh, std::vector<std::string>& warnings) {
  std::vector<int> new_index(mesh.vertices.size(), -1);
  for (const Eigen::Vector3i& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) new_index[static_cast<std::size_t>(face[k])] = 0;
  }
  int n_kept = 0;
  for (int& index : new_index) {
    if (index == 0) index = n_kept++;
  }
  const std::size_t n_dropped = mesh.vertices.size() - static_cast<std::size_t>(n_kept);
  if (n_dropped == 0) return;
  const auto keep = [&](auto& values) {
    if (values.empty()) return;
    std::size_t out = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (new_index[i] >= 0) values[out++] = values[i];
    }
    values.resize(out);
  };
  keep(mesh.vertices);
  keep(mesh.normals);
  keep(mesh.colors);
  keep(mesh.labels);
  for (Eigen::Vector3i& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) face[k] = new_index[static_cast<std::size_t>(face[k])];
  }
  warnings.push_back("dropped " + std::to_string(n_dropped) + " vertices that are on no face");
}

std::size_t CountDistinctPositions(const std::vector<Eigen::Vector3f>& points) {
  std::unordered_set<Eigen::Vector3f, ExactPositionHash> distinct;
  distinct.reserve(points.size());
  for (const Eigen::Vector3f& p : points) {
    distinct.insert(p);
    if (distinct.size() >= 3) break;
  }
  return distinct.size();
}

double SignedVolume(const Mesh& mesh) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& v : mesh.vertices) centroid += v.cast<double>();
  centroid /= static_cast<double>(mesh.vertices.size());
  double six_volume = 0.0;
  for (const Eigen::Vector3i& face : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(face[0])].cast<double>() - centroid;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(face[1])].cast<double>() - centroid;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(face[2])].cast<double>() - centroid;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6.0;
}

void FlipFaces(Mesh& mesh) {
  for (Eigen::Vector3i& face : mesh.faces) std::swap(face[1], face[2]);
}

std::vector<Eigen::Vector3f> PcaNormals(const std::vector<Eigen::Vector3f>& points, PcaNormalParams params) {
  params.n_neighbours = std::clamp(params.n_neighbours, 3, static_cast<int>(std::min<std::size_t>(points.size(), 256)));
  return EstimateNormalsPca(points, params);
}

bool IsUsableNormal(const Eigen::Vector3f& n) {
  const float length = n.norm();
  return std::isfinite(length) && length > 1e-12F;
}

void SettleUnits(Mesh& mesh, const ModelFileContents& contents, const ModelLoadOptions& options, LoadedModel& model) {
  const float largest_side = BoundingBox(mesh.vertices).Size().maxCoeff();
  if (options.unit != LengthUnit::kAuto) {
    model.file_unit = options.unit;
    model.unit_reason = "given";
  } else if (contents.unit_in_comment) {
    model.file_unit = *contents.unit_in_comment;
    model.unit_reason = "a 'units: " + std::string(LengthUnitName(model.file_unit)) + "' comment";
  } else {
    model.file_unit = largest_side >= kMillimetreMinSpan ? LengthUnit::kMillimetre : LengthUnit::kMetre;
    model.unit_reason = "inferred: " + NumberText(largest_side) + " units wide";
  }
  const float metres_per_unit = model.file_unit == LengthUnit::kMillimetre ? kMetresPerMillimetre : 1.0F;
  if (metres_per_unit != 1.0F) {
    for (Eigen::Vector3f& v : mesh.vertices) v *= metres_per_unit;
  }
  const float width_m = largest_side * metres_per_unit;
  if (width_m > kPlausibleMaxWidthM) {
    model.warnings.push_back("the model is " + NumberText(width_m) + " m wide: " +
                             (model.file_unit == LengthUnit::kMetre ? "are its units mm?"
                                                                    : "expected an object held in a hand (2 cm - 2 m)"));
  } else if (width_m < kPlausibleMinWidthM) {
    model.warnings.push_back("the model is " + NumberText(width_m * 1000.0F) + " mm wide: " +
                             (model.file_unit == LengthUnit::kMillimetre ? "are its units m?"
                                                                         : "expected an object held in a hand (2 cm - 2 m)"));
  }
}

// Steps 4 and 5 of the file comment.
void SettleWindingAndNormals(Mesh& mesh, const ModelLoadOptions& options, LoadedModel& model) {
  const bool has_file_normals = mesh.HasNormals();
  bool is_closed = false;
  if (mesh.HasFaces()) {
    is_closed = DiagnoseMesh(mesh).n_boundary_edges == 0;  // over welded positions
    if (is_closed && SignedVolume(mesh) < 0.0) {
      FlipFaces(mesh);
      if (has_file_normals) {
        model.warnings.push_back("the faces were wound inwards (negative signed volume); flipped them");
      } else {
        model.warnings.push_back("the faces were wound inwards (negative signed volume); flipped the faces and normals");
      }
    }
  }

  if (has_file_normals) {
    model.normal_source = NormalSource::kFile;
    std::vector<std::size_t> bad;
    for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
      if (IsUsableNormal(mesh.normals[i])) {
        mesh.normals[i].normalize();
      } else {
        mesh.normals[i] = Eigen::Vector3f::Zero();
        bad.push_back(i);
      }
    }
    if (mesh.HasFaces()) {
      // Do the file's normals and the winding agree? Count vertices either way.
      const std::vector<Eigen::Vector3f> face_normals = AreaWeightedVertexNormals(mesh);
      std::size_t n_agree = 0;
      std::size_t n_disagree = 0;
      for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        const float dot = face_normals[i].dot(mesh.normals[i]);
        if (dot > 0.0F) ++n_agree;
        if (dot < 0.0F) ++n_disagree;
      }
      if (n_disagree > n_agree) {
        if (is_closed) {
          for (Eigen::Vector3f& n : mesh.normals) n = -n;
          model.warnings.push_back("the file's normals pointed inwards (against the outward face winding); flipped them");
        } else {
          FlipFaces(mesh);
          model.warnings.push_back("the face winding disagreed with the file's normals; flipped the faces to match them");
        }
      }
    }
    if (!bad.empty()) {
      const bool from_faces = mesh.HasFaces();
      const std::vector<Eigen::Vector3f> replacement =
          from_faces ? AreaWeightedVertexNormals(mesh) : PcaNormals(mesh.vertices, options.pca_normals);
      for (const std::size_t i : bad) mesh.normals[i] = replacement[i];
      const std::string how = from_faces ? "from the faces" : "by PCA over neighbours";
      if (bad.size() == mesh.normals.size()) {
        model.normal_source = from_faces ? NormalSource::kFaces : NormalSource::kPca;
        model.warnings.push_back("all " + std::to_string(bad.size()) + " file normals are zero or not finite; recomputed them " + how);
      } else {
        model.warnings.push_back(std::to_string(bad.size()) + " of " + std::to_string(mesh.normals.size()) +
                                 " file normals are zero or not finite; recomputed those " + how);
      }
    }
  } else if (mesh.HasFaces()) {
    model.normal_source = NormalSource::kFaces;
    mesh.normals = AreaWeightedVertexNormals(mesh);
  } else {
    model.normal_source = NormalSource::kPca;
    mesh.normals = PcaNormals(mesh.vertices, options.pca_normals);
  }

  // Whatever is still without a normal (only on zero-area faces, or a PCA failure).
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    if (!IsUsableNormal(mesh.normals[i])) missing.push_back(i);
  }
  if (!missing.empty() && model.normal_source != NormalSource::kPca) {
    const std::vector<Eigen::Vector3f> pca = PcaNormals(mesh.vertices, options.pca_normals);
    for (const std::size_t i : missing) mesh.normals[i] = pca[i];
    model.warnings.push_back(std::to_string(missing.size()) +
                             " vertices have no face normal (their faces have zero area or cancel out); gave them normals by PCA "
                             "over neighbours");
  }
  // Last resort, so that every normal is unit length: away from the box centre.
  const Eigen::Vector3f centre = BoundingBox(mesh.vertices).Center();
  for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
    Eigen::Vector3f& n = mesh.normals[i];
    if (IsUsableNormal(n)) {
      n.normalize();
    } else {
      const Eigen::Vector3f away = mesh.vertices[i] - centre;
      n = IsUsableNormal(away) ? Eigen::Vector3f(away.normalized()) : Eigen::Vector3f::UnitZ();
    }
  }
}

void SettleColor(const Mesh& mesh, const ModelFileContents& contents, const ModelLoadOptions& options, LoadedModel& model) {
  if (options.solid_color) {
    model.solid_color = *options.solid_color;
    model.color_source = ColorSource::kGiven;
  } else if (mesh.HasColors()) {
    std::uint64_t sum[3] = {0, 0, 0};
    for (const Rgb8& c : mesh.colors) {
      sum[0] += c.r;
      sum[1] += c.g;
      sum[2] += c.b;
    }
    const std::uint64_t n = mesh.colors.size();
    const auto mean = [n](std::uint64_t total) { return static_cast<std::uint8_t>((total + n / 2) / n); };
    model.solid_color = {mean(sum[0]), mean(sum[1]), mean(sum[2])};
    model.color_source = ColorSource::kVertexColors;
  } else if (contents.texture_color) {
    model.solid_color = *contents.texture_color;
    model.color_source = ColorSource::kTexture;
  } else {
    model.solid_color = kDefaultColor;
    model.color_source = ColorSource::kNone;
    model.warnings.push_back("no vertex colours: give the object's colour with --color");
  }
}

}  // namespace

std::string_view LengthUnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kAuto: return "auto";
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kMetre: return "m";
  }
  return "auto";
}

LengthUnit ParseLengthUnit(std::string_view text, std::string_view flag) {
  for (const LengthUnit unit : {LengthUnit::kAuto, LengthUnit::kMillimetre, LengthUnit::kMetre}) {
    if (text == LengthUnitName(unit)) return unit;
  }
  throw Error(std::string(flag) + ": '" + std::string(text) + "' is not a unit; expected auto, mm or m");
}

std::string_view NormalSourceName(NormalSource source) {
  switch (source) {
    case NormalSource::kFile: return "file";
    case NormalSource::kFaces: return "faces (area-weighted)";
    case NormalSource::kPca: return "PCA over neighbours";
  }
  return "file";
}

std::string_view ColorSourceName(ColorSource source) {
  switch (source) {
    case ColorSource::kGiven: return "given";
    case ColorSource::kVertexColors: return "vertex colours";
    case ColorSource::kTexture: return "texture";
    case ColorSource::kNone: return "none";
  }
  return "none";
}

LoadedModel LoadModel(const std::filesystem::path& path, const ModelLoadOptions& options) {
  const std::string bytes = ReadWholeFile(path);
  const std::string extension = LowerExtension(path);
  const char* expected_model = extension == ".ply"   ? "a PLY model"
                               : extension == ".stl" ? "an STL model"
                               : extension == ".obj" ? "an OBJ model"
                                                     : nullptr;
  if (expected_model == nullptr) {
    throw FileError(path, "unknown model format '" + extension + "'; expected .ply, .stl or .obj");
  }
  if (bytes.empty()) throw FileError(path, std::string("the file is empty; expected ") + expected_model);

  ModelFileContents contents = extension == ".ply"   ? ReadPly(path, bytes)
                               : extension == ".stl" ? ReadStl(path, bytes)
                                                     : ReadObj(path, bytes);
  LoadedModel model;
  model.path = path;
  model.format = contents.format;
  model.n_file_vertices = contents.n_file_vertices;
  model.n_file_faces = contents.n_file_faces;
  model.warnings = std::move(contents.warnings);
  Mesh& mesh = contents.mesh;

  if (mesh.HasFaces()) DropUnreferencedVertices(mesh, model.warnings);
  const std::size_t n_usable = CountDistinctPositions(mesh.vertices);
  if (n_usable < 3) {
    throw FileError(path, "has too few usable points (" + std::to_string(n_usable) +
                              " distinct vertex positions); expected at least 3");
  }
  SettleUnits(mesh, contents, options, model);
  SettleWindingAndNormals(mesh, options, model);
  SettleColor(mesh, contents, options, model);
  model.mesh = std::move(mesh);
  return model;
}

}  // namespace touchtrack
