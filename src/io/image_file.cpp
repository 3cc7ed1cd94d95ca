#include "touchtrack/io/image_file.h"

#include "io/image_codec.h"

namespace touchtrack {

void SaveColorPng(const std::filesystem::path& file, const ColorImage& image) { WriteColorPng(file, image); }

}  // namespace touchtrack
