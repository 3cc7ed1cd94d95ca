// Parameter settings given on the command line (core/params.h): "name=value" for one
// stage, or "stage.name=value" routed to the stage of that name.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/core/params.h"

namespace touchtrack::app {

struct Setting {
  std::string_view key;  // "name" or "stage.name"
  std::string_view value;
};

// Splits "key=value"; throws Error naming `flag` when there is no '=' or no key.
inline Setting SplitSetting(const std::string& setting, std::string_view flag) {
  const std::size_t equals = setting.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw Error(std::string(flag) + ": '" + setting + "' is not a setting; expected name=value");
  }
  const std::string_view text(setting);
  return {text.substr(0, equals), text.substr(equals + 1)};
}

// Applies each "name=value" to `params`; unknown names and bad values are Errors (SetParam).
template <typename Params>
void ApplyParamSettings(Params& params, const std::vector<std::string>& settings, std::string_view flag) {
  for (const std::string& setting : settings) {
    const Setting s = SplitSetting(setting, flag);
    SetParam(params, s.key, s.value, flag);
  }
}

// Applies each "stage.name=value" to the one of `params...` whose kStage is `stage`.
template <typename... Params>
void ApplyStageSettings(const std::vector<std::string>& settings, std::string_view flag, Params&... params) {
  for (const std::string& setting : settings) {
    const Setting s = SplitSetting(setting, flag);
    const std::size_t dot = s.key.rfind('.');
    const std::string_view stage = dot == std::string_view::npos ? std::string_view() : s.key.substr(0, dot);
    const std::string_view name = dot == std::string_view::npos ? s.key : s.key.substr(dot + 1);
    bool applied = false;
    ((!applied && stage == Params::kStage ? (SetParam(params, name, s.value, flag), applied = true) : false), ...);
    if (!applied) {
      std::string known;
      ((known += (known.empty() ? "" : ", ") + std::string(Params::kStage)), ...);
      throw Error(std::string(flag) + ": '" + std::string(s.key) + "' names no stage of this command; expected " +
                  "stage.name with a stage of " + known);
    }
  }
}

}  // namespace touchtrack::app
