// Line-oriented text files (TUM lists and trajectories, point-pair tables): whitespace-
// separated tokens, '#' comments and blank lines skipped. Private to io.
#pragma once

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "touchtrack/core/error.h"

namespace touchtrack::text_detail {

inline std::string LineField(int line) { return "line " + std::to_string(line); }

// A finite number spelled exactly by `token`.
inline bool ParseDouble(const std::string& token, double& value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc{} && ptr == end && std::isfinite(value);
}

// Calls on_line(tokens, line_number) for every line that is not empty or a '#' comment.
template <typename OnLine>
void ForEachDataLine(const std::filesystem::path& file, OnLine on_line) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "cannot open the file for reading");
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::istringstream tokens_in(text);
    std::vector<std::string> tokens;
    for (std::string token; tokens_in >> token;) tokens.push_back(token);
    if (tokens.empty() || tokens.front().front() == '#') continue;
    on_line(tokens, line);
  }
  if (in.bad()) throw FileError(file, "cannot read the file (I/O error)");
}

inline void CheckIncreasing(const std::filesystem::path& file, int line, const std::string& token, double timestamp_s,
                            const std::optional<double>& previous_s) {
  if (previous_s && !(timestamp_s > *previous_s)) {
    throw FieldError(file, LineField(line),
                     "timestamp " + token + " is not after the previous line's; expected increasing timestamps");
  }
}

}  // namespace touchtrack::text_detail
