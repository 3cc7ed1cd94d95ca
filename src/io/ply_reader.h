// Reading PLY files: ASCII and binary (little- and big-endian), any scalar property type,
// vertex positions with optional normals and colours, faces as index lists (polygons are
// fan-triangulated), unknown elements and properties skipped. A PLY without faces is a
// point-only scan.
#pragma once

#include <filesystem>
#include <string_view>

#include "io/model_file_contents.h"

namespace touchtrack {

// `bytes` is the whole file. Throws Error naming `path` for anything malformed.
[[nodiscard]] ModelFileContents ReadPly(const std::filesystem::path& path, std::string_view bytes);

}  // namespace touchtrack
