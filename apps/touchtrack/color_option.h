// Colours on the command line: "R,G,B" with 0–255 components, or "#rrggbb".
#pragma once

#include <string>
#include <string_view>

#include "touchtrack/core/image.h"

namespace touchtrack::app {

// Throws Error naming `flag` when `text` is neither form.
[[nodiscard]] Rgb8 ParseColor(std::string_view text, std::string_view flag);
// "#rrggbb".
[[nodiscard]] std::string FormatColor(const Rgb8& color);

}  // namespace touchtrack::app
