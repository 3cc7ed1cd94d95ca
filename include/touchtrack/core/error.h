// The one error policy of touchtrack (CONVENTIONS.md §10).
//
// - A bad file, flag, field or config value throws touchtrack::Error. Its message names
//   the file (or flag), the field or value, and what was expected, in one line, e.g.
//   "mug.ply: vertex 12 has a NaN coordinate; expected finite numbers".
//   main() catches it, prints "touchtrack: <message>" and exits with kExitBadInput (2).
// - A per-frame non-event (object not found, no finger) is an ordinary value with
//   valid == false, never an exception.
// - Programmer errors (broken invariants) are assertions.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace touchtrack {

// Exit code for bad input (files, flags, configs).
inline constexpr int kExitBadInput = 2;

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "<file>: <what>"; `what` says what is wrong and what was expected.
[[nodiscard]] Error FileError(const std::filesystem::path& file, std::string_view what);

// "<file>: <field>: <what>" for a field of a structured file (JSON key, PLY property, ...).
[[nodiscard]] Error FieldError(const std::filesystem::path& file, std::string_view field,
                               std::string_view what);

}  // namespace touchtrack
