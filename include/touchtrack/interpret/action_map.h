// Actions from gestures: a mapping file (JSON, docs/formats.md "Action maps") names what a
// gesture on an object means to the program receiving it ("rotate clockwise on the mug →
// volume_up"):
//
//   {"format": "touchtrack-actions", "version": 1, "actions": [
//     {"gesture": "rotate", "direction": "clockwise", "object": "mug", "action": "volume_up"},
//     {"gesture": "touch_down", "zone": "zone 1", "action": "play"}]}
//
// A rule matches a gesture of its type and, where it says so, of its direction (rotate:
// clockwise or counter_clockwise, seen from the rotation axis' tip), object (model name) and
// zone (touch gestures: the zone's name). Every matching rule's action fires, in file order.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchtrack/interpret/gestures.h"

namespace touchtrack {

inline constexpr const char* kActionMapFormat = "touchtrack-actions";
inline constexpr int kActionMapVersion = 1;

struct ActionRule {
  GestureType gesture = GestureType::kRotate;
  std::optional<int> direction;     // rotate: +1 counter-clockwise, −1 clockwise
  std::optional<std::string> object;
  std::optional<std::string> zone;
  std::string action;
};

class ActionMap {
 public:
  ActionMap() = default;
  explicit ActionMap(std::vector<ActionRule> rules) : rules_(std::move(rules)) {}

  // Throws Error "<file>: actions[2]: direction: 'left' ...; expected clockwise or
  // counter_clockwise" for a missing or malformed field, an unknown format or a newer version.
  [[nodiscard]] static ActionMap Read(const std::filesystem::path& file);

  // The actions of `event` on object `object` (zone_name: the touched zone's, for touches).
  [[nodiscard]] std::vector<std::string> ActionsFor(const GestureEvent& event, std::string_view object,
                                                    std::string_view zone_name) const;

  [[nodiscard]] const std::vector<ActionRule>& rules() const { return rules_; }

 private:
  std::vector<ActionRule> rules_;
};

}  // namespace touchtrack
