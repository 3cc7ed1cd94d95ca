// What a model reader (PLY, STL, OBJ) found in a file, before LoadModel settles units,
// normals, orientation and colour. Readers validate what only they can name (file line,
// vertex or face index as stored); LoadModel does the rest.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/image.h"
#include "touchtrack/core/mesh.h"
#include "touchtrack/io/model_loader.h"

namespace touchtrack {

struct ModelFileContents {
  // Positions in the file's own units, all finite; normals from the file (empty when it
  // has none; not yet checked or renormalised); colours; triangles with valid indices.
  Mesh mesh;
  std::string format;                       // "PLY ascii", "STL binary", "OBJ", ...
  std::size_t n_file_vertices = 0;
  std::size_t n_file_faces = 0;
  std::optional<LengthUnit> unit_in_comment;  // from a "units: mm" / "units: m" comment
  std::optional<Rgb8> texture_color;        // OBJ: average colour of its materials' textures or diffuse colours
  std::vector<std::string> warnings;
};

// "vertex 12 has a non-finite coordinate (nan); expected finite numbers".
inline std::string NonFiniteCoordinateProblem(std::string_view item, std::size_t index, float value) {
  const char* text = std::isnan(value) ? "nan" : (value > 0.0F ? "inf" : "-inf");
  return std::string(item) + " " + std::to_string(index) + " has a non-finite coordinate (" + text +
         "); expected finite numbers";
}

}  // namespace touchtrack
