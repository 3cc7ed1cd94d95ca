// Runs the real touchtrack binary from a test: what it prints and how it exits.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_paths.h"

namespace touchtrack::testing {

struct CommandRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every line of a JSON-lines file, parsed.
inline std::vector<nlohmann::json> JsonLines(const std::filesystem::path& file) {
  std::vector<nlohmann::json> records;
  std::stringstream stream(ReadFile(file));
  for (std::string line; std::getline(stream, line);) records.push_back(nlohmann::json::parse(line));
  return records;
}

// A path in single quotes for the shell.
inline std::string Quoted(const std::filesystem::path& path) {
  std::string quoted = "'";  // appended, not a + chain: GCC 12 warns falsely (-Wrestrict) on those
  quoted += path.string();
  quoted += "'";
  return quoted;
}

// Runs touchtrack with `arguments` (already shell-quoted where needed); its output goes
// through files in `dir`. `environment`: NAME=value assignments for it.
inline CommandRun RunTouchtrack(const std::string& arguments, const std::filesystem::path& dir,
                                const std::string& environment = "") {
  std::filesystem::create_directories(dir);
  const std::string command = environment + " '" + TOUCHTRACK_EXECUTABLE + "' " + arguments + " >'" +
                              (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadFile(dir / "out");
  run.err = ReadFile(dir / "err");
  return run;
}

}  // namespace touchtrack::testing
