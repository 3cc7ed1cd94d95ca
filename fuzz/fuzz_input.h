// Shared by the fuzz targets (docs/fuzzing.md): a scratch folder per process, writing the
// fuzzed bytes to a file there, and the one rule of every target: a touchtrack::Error is
// the expected outcome for bad input; anything else escaping (another exception type, a
// crash, a sanitizer report, a leak, a hang) is a bug.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "touchtrack/core/error.h"

namespace touchtrack::fuzz {

// Where the scratch folders go: memory (/dev/shm) where there is one. On a disk file system,
// rewriting a truncated file makes ext4 flush it on close (auto_da_alloc): ~4 ms an input.
inline std::filesystem::path ScratchRoot() {
  std::error_code error;
  if (std::filesystem::is_directory("/dev/shm", error)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

// <root>/touchtrack-fuzz-<target>-<pid>, made on first use and removed when the process exits.
class ScratchFolder {
 public:
  explicit ScratchFolder(std::string_view target)
      : path_(ScratchRoot() / ("touchtrack-fuzz-" + std::string(target) + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Replaces `file` (removed first: a new file, never a truncated one) with `bytes`.
inline void WriteBytes(const std::filesystem::path& file, std::string_view bytes) {
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("fuzz harness: cannot write " + file.string());
}

inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `read`; a touchtrack::Error (a clean rejection) is swallowed, anything else escapes.
template <typename Read>
void ExpectCleanOutcome(Read&& read) {
  try {
    read();
  } catch (const Error&) {
  }
}

}  // namespace touchtrack::fuzz
