// Where tests find their data (paths injected by CMake) and how they skip without it.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace touchtrack::testing {

inline std::filesystem::path RepoDataDir() { return TOUCHTRACK_DATA_DIR; }
inline std::filesystem::path SharedDataDir() { return TOUCHTRACK_SHARED_DATA_DIR; }

// A fresh empty folder under the build tree for one test's files.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(TOUCHTRACK_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace touchtrack::testing

// Skips the test, naming the missing path, when shared real data is absent.
#define TOUCHTRACK_REQUIRE_PATH(path)                                                              \
  do {                                                                                             \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "real data absent: " << (path).string();  \
  } while (false)
