// Loading object models: PLY (ASCII and binary, with vertex colours and normals), STL
// (ASCII and binary), OBJ (through Assimp), and point-only scans (a PLY without faces).
// Every model comes out in its model frame, in metres, with outward unit normals.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/scene/normal_estimation.h"

namespace touchtrack {

enum class LengthUnit {
  kAuto,        // inferred from the model's size (objects held in a hand are 2 cm – 2 m)
  kMillimetre,
  kMetre,
};
// "auto", "mm" or "m"; Parse throws Error naming `flag` for anything else.
[[nodiscard]] std::string_view LengthUnitName(LengthUnit unit);
[[nodiscard]] LengthUnit ParseLengthUnit(std::string_view text, std::string_view flag);

enum class NormalSource { kFile, kFaces, kPca };
enum class ColorSource { kGiven, kVertexColors, kTexture, kNone };
[[nodiscard]] std::string_view NormalSourceName(NormalSource source);  // "file", "faces (area-weighted)", "PCA over neighbours"
[[nodiscard]] std::string_view ColorSourceName(ColorSource source);    // "given", "vertex colours", "texture", "none"

struct ModelLoadOptions {
  LengthUnit unit = LengthUnit::kAuto;  // what the file's numbers are; kAuto infers it from the size
  std::optional<Rgb8> solid_color;      // the object's colour; overrides the file's (§3.3.2)
  PcaNormalParams pca_normals;          // for point-only scans without normals
};

struct LoadedModel {
  Mesh mesh;                          // model frame, metres, unit outward normals always present
  std::filesystem::path path;
  std::string format;                 // "PLY binary_little_endian", "PLY ascii", "STL binary", "STL ascii", "OBJ"
  std::size_t n_file_vertices = 0;    // as stored in the file (Assimp may split or merge vertices)
  std::size_t n_file_faces = 0;
  LengthUnit file_unit = LengthUnit::kMillimetre;  // what the file's numbers were taken to be
  std::string unit_reason;            // e.g. "given", "a 'units: mm' comment", "inferred: 104 units wide"
  NormalSource normal_source = NormalSource::kFile;
  Rgb8 solid_color;                   // average of vertex or texture colours, or the given one
  ColorSource color_source = ColorSource::kNone;
  std::vector<std::string> warnings;  // one line each, e.g. "the model is 85 m wide: are its units mm?"
};

// Throws Error (naming the file and what was expected) for unreadable or malformed files:
// empty file, unknown format, truncated body, counts larger than the body, NaN or infinite
// coordinates, faces indexing past the vertex list, fewer than 3 usable points.
[[nodiscard]] LoadedModel LoadModel(const std::filesystem::path& path, const ModelLoadOptions& options = {});

// Writes a binary little-endian PLY (x y z nx ny nz [red green blue], faces) with
// coordinates in millimetres and a "units: mm" comment; used for generated models.
void SaveModelPly(const Mesh& mesh_m, const std::filesystem::path& path);

}  // namespace touchtrack
