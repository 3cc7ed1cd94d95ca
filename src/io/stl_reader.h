// Reading STL files, ASCII and binary. Binary is recognised by its size (84 + 50 × n bytes
// for the n triangles its header counts), not by a "solid" prefix, which many binary
// writers put in their header too. Identical vertices are merged, and the facet normals
// become area-weighted vertex normals.
#pragma once

#include <filesystem>
#include <string_view>

#include "io/model_file_contents.h"

namespace touchtrack {

// `bytes` is the whole file. Throws Error naming `path` for anything malformed.
[[nodiscard]] ModelFileContents ReadStl(const std::filesystem::path& path, std::string_view bytes);

}  // namespace touchtrack
