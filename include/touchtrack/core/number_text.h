// A number as a person reads it in a message ("0.4", "4", "1e-05"), where std::to_string
// gives "0.400000": the stream's default, six significant digits.
#pragma once

#include <sstream>
#include <string>

namespace touchtrack {

inline std::string NumberText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace touchtrack
