// Reading Wavefront OBJ files through Assimp (the one file that includes it):
// aiProcess_Triangulate | aiProcess_JoinIdenticalVertices, all meshes of the scene merged.
// Vertex colours are kept; otherwise the materials' diffuse textures (their mean colour)
// or diffuse colours, weighted by surface area, give ModelFileContents::texture_color.
#pragma once

#include <filesystem>
#include <string_view>

#include "io/model_file_contents.h"

namespace touchtrack {

// `bytes` is the whole file (for counting its own vertices and faces); Assimp reads `path`
// so that material libraries and textures beside it are found. Throws Error naming `path`.
[[nodiscard]] ModelFileContents ReadObj(const std::filesystem::path& path, std::string_view bytes);

}  // namespace touchtrack
