// Numbers in our JSON files (private to io): floats written at their shortest decimal and
// lengths as millimetres that read back as the same float.
#pragma once

#include <array>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace touchtrack::json_numbers {

// The double whose shortest decimal form is the float's, so 0.1F is written as 0.1.
inline double FloatForJson(float value) {
  std::array<char, 32> text{};
  const auto [end, ec] = std::to_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{}) return static_cast<double>(value);
  *end = '\0';
  return std::strtod(text.data(), nullptr);
}

// Millimetres from metres at 9 significant digits (what a float holds): reads back (× 0.001,
// to float) as the same float.
inline double MillimetresForJson(float metres) {
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%.9g", FloatForJson(metres) * 1000.0);
  return std::strtod(text.data(), nullptr);
}

inline nlohmann::ordered_json MillimetreArray(const Eigen::Vector3f& p_m) {
  return nlohmann::ordered_json::array(
      {MillimetresForJson(p_m.x()), MillimetresForJson(p_m.y()), MillimetresForJson(p_m.z())});
}

}  // namespace touchtrack::json_numbers
