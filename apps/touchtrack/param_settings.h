// Parameter settings given on the command line as name=value (core/params.h).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/core/params.h"

namespace touchtrack::app {

// Applies each "name=value" to `params`; throws Error naming `flag` for a setting without
// '=' and, through SetParam, for an unknown name or a bad value.
template <typename Params>
void ApplyParamSettings(Params& params, const std::vector<std::string>& settings, std::string_view flag) {
  for (const std::string& setting : settings) {
    const std::size_t equals = setting.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw Error(std::string(flag) + ": '" + setting + "' is not a setting; expected name=value");
    }
    SetParam(params, std::string_view(setting).substr(0, equals), std::string_view(setting).substr(equals + 1), flag);
  }
}

}  // namespace touchtrack::app
