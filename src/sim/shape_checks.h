// Checks of procedural shapes' parameters, shared by the mug, the duck and the hand: each
// failure is one Error "<stage>: <what was wrong>; expected ...".
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <string_view>

#include "touchtrack/core/error.h"
#include "touchtrack/core/number_text.h"

namespace touchtrack::sim_detail {

using touchtrack::NumberText;  // core/number_text.h

// Throws Error "<stage>: <what>" unless `ok`.
inline void Require(bool ok, std::string_view stage, const std::string& what) {
  if (ok) return;
  std::string message(stage);
  message += ": ";
  message += what;
  throw Error(message);
}

// Throws unless `value` is a finite positive length.
inline void RequirePositiveLength(float value, std::string_view stage, const char* name) {
  std::string what = name;
  what += " is ";
  what += NumberText(value);
  what += "; expected a positive length";
  Require(std::isfinite(value) && value > 0.0F, stage, what);
}

}  // namespace touchtrack::sim_detail
