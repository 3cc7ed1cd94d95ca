// Writing pictures for people to look at (previews, contact sheets). Sequences are written
// by BopSceneWriter; this is for everything else.
#pragma once

#include <filesystem>

#include "touchtrack/core/image.h"

namespace touchtrack {

// Writes an 8-bit RGB PNG atomically (temporary file, then rename); throws Error naming the
// file when it cannot be written.
void SaveColorPng(const std::filesystem::path& file, const ColorImage& image);

}  // namespace touchtrack
