#include "touchtrack/interpret/action_map.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "touchtrack/core/error.h"

namespace touchtrack {
namespace {

using nlohmann::json;

// The string at `key` of `rule`, when present; an Error naming the field when it is not a string.
std::optional<std::string> OptionalString(const std::filesystem::path& file, const std::string& where, const json& rule,
                                          const char* key) {
  const auto found = rule.find(key);
  if (found == rule.end()) return std::nullopt;
  if (!found->is_string() || found->get<std::string>().empty()) {
    throw FileError(file, where + ": " + key + ": expected a non-empty string");
  }
  return found->get<std::string>();
}

ActionRule ParseRule(const std::filesystem::path& file, const std::string& where, const json& rule) {
  if (!rule.is_object()) throw FileError(file, where + ": expected an object {\"gesture\", \"action\", ...}");
  for (const auto& [key, value] : rule.items()) {
    if (key != "gesture" && key != "direction" && key != "object" && key != "zone" && key != "action") {
      throw FileError(file, where + ": '" + key + "' is not a rule field; expected gesture, direction, object, zone or action");
    }
  }
  ActionRule out;
  const std::optional<std::string> gesture = OptionalString(file, where, rule, "gesture");
  if (!gesture) throw FileError(file, where + ": gesture: missing; expected a gesture name such as rotate or touch_down");
  try {
    out.gesture = ParseGestureType(*gesture, "gesture");
  } catch (const Error& e) {
    throw FileError(file, where + ": " + e.what());
  }
  if (const std::optional<std::string> direction = OptionalString(file, where, rule, "direction")) {
    if (out.gesture != GestureType::kRotate) throw FileError(file, where + ": direction: only rotate has one");
    if (*direction == "clockwise") {
      out.direction = -1;
    } else if (*direction == "counter_clockwise") {
      out.direction = 1;
    } else {
      throw FileError(file, where + ": direction: '" + *direction + "' is not a direction; expected clockwise or counter_clockwise");
    }
  }
  out.object = OptionalString(file, where, rule, "object");
  out.zone = OptionalString(file, where, rule, "zone");
  const bool touch = out.gesture == GestureType::kTouchDown || out.gesture == GestureType::kTouchHold ||
                     out.gesture == GestureType::kTouchUp;
  if (out.zone && !touch) throw FileError(file, where + ": zone: only touch_down, touch_hold and touch_up have one");
  const std::optional<std::string> action = OptionalString(file, where, rule, "action");
  if (!action) throw FileError(file, where + ": action: missing; expected the action's name");
  out.action = *action;
  return out;
}

}  // namespace

ActionMap ActionMap::Read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  json root;
  try {
    root = json::parse(text.str());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number past double (1e400)
    throw FileError(file, std::string("is not JSON: ") + e.what());
  }
  if (!root.is_object()) throw FileError(file, "expected an object {\"format\", \"version\", \"actions\"}");
  const auto format = root.find("format");
  if (format == root.end() || !format->is_string() || format->get<std::string>() != kActionMapFormat) {
    throw FileError(file, std::string("format: expected \"") + kActionMapFormat + "\"");
  }
  const auto version = root.find("version");
  if (version == root.end() || !version->is_number_integer()) throw FileError(file, "version: expected a whole number");
  // As a whole 64-bit number: 4294967297 must not pass as 1 (get<int> would truncate it).
  const bool huge = version->is_number_unsigned() && version->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (huge || version->get<std::int64_t>() > kActionMapVersion || version->get<std::int64_t>() < 1) {
    throw FileError(file, "version: " + version->dump() + " is not supported; expected 1 to " +
                              std::to_string(kActionMapVersion));
  }
  const auto actions = root.find("actions");
  if (actions == root.end() || !actions->is_array()) throw FileError(file, "actions: expected an array of rules");
  std::vector<ActionRule> rules;
  for (std::size_t i = 0; i < actions->size(); ++i) {
    rules.push_back(ParseRule(file, "actions[" + std::to_string(i) + "]", (*actions)[i]));
  }
  return ActionMap(std::move(rules));
}

std::vector<std::string> ActionMap::ActionsFor(const GestureEvent& event, std::string_view object,
                                               std::string_view zone_name) const {
  std::vector<std::string> actions;
  for (const ActionRule& rule : rules_) {
    if (rule.gesture != event.type) continue;
    if (rule.direction && *rule.direction != event.direction) continue;
    if (rule.object && *rule.object != object) continue;
    if (rule.zone && *rule.zone != zone_name) continue;
    actions.push_back(rule.action);
  }
  return actions;
}

}  // namespace touchtrack
