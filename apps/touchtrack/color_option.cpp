#include "touchtrack/color_option.h"

#include <charconv>
#include <cstdio>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack::app {
namespace {

bool ParseComponent(std::string_view text, int base, std::uint8_t& out) {
  unsigned value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value, base);
  if (text.empty() || ec != std::errc{} || ptr != end || value > 255) return false;
  out = static_cast<std::uint8_t>(value);
  return true;
}

}  // namespace

Rgb8 ParseColor(std::string_view text, std::string_view flag) {
  Rgb8 color;
  bool ok = false;
  if (text.size() == 7 && text[0] == '#') {
    ok = ParseComponent(text.substr(1, 2), 16, color.r) && ParseComponent(text.substr(3, 2), 16, color.g) &&
         ParseComponent(text.substr(5, 2), 16, color.b);
  } else {
    std::vector<std::string_view> parts;
    std::size_t start = 0;
    for (std::size_t comma = text.find(','); ; comma = text.find(',', start)) {
      parts.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    ok = parts.size() == 3 && ParseComponent(parts[0], 10, color.r) && ParseComponent(parts[1], 10, color.g) &&
         ParseComponent(parts[2], 10, color.b);
  }
  if (!ok) {
    throw Error(std::string(flag) + ": '" + std::string(text) +
                "' is not a colour; expected R,G,B with components 0-255 (e.g. 20,40,120) or #rrggbb");
  }
  return color;
}

std::string FormatColor(const Rgb8& color) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", color.r, color.g, color.b);
  return text;
}

}  // namespace touchtrack::app
