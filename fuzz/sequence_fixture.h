// Small valid sequence folders for the sequence fuzz targets: each input replaces one file of
// the folder, the reader reads the whole sequence, and the file is put back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_input.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack::fuzz {

inline std::string ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Opens `folder` and reads everything of every frame.
inline void ReadWholeSequence(const std::filesystem::path& folder) {
  const std::unique_ptr<SequenceReader> reader = OpenSequence(folder);
  for (std::size_t i = 0; i < reader->size(); ++i) {
    (void)reader->TimestampS(i);
    (void)reader->ObjectGroundTruth(i);
    (void)reader->CameraGroundTruth(i);
    (void)reader->ReadFrame(i);
  }
}

// The files of `folder` that inputs may replace; the first byte of an input picks one, the rest is its content.
class FuzzedFolder {
 public:
  FuzzedFolder(std::filesystem::path folder, std::vector<std::string> names) : folder_(std::move(folder)) {
    for (std::string& name : names) {
      const std::filesystem::path file = folder_ / name;
      originals_.push_back({std::move(name), std::filesystem::exists(file) ? std::optional(ReadBytes(file)) : std::nullopt});
    }
  }

  void Run(std::string_view input) const {
    if (input.empty()) return;
    const Original& original = originals_[static_cast<unsigned char>(input.front()) % originals_.size()];
    const std::filesystem::path file = folder_ / original.name;
    WriteBytes(file, input.substr(1));
    ExpectCleanOutcome([&] { ReadWholeSequence(folder_); });
    if (original.bytes) {
      WriteBytes(file, *original.bytes);
    } else {
      std::filesystem::remove(file);
    }
  }

 private:
  struct Original {
    std::string name;
    std::optional<std::string> bytes;  // nullopt: the file is not in the valid folder
  };
  std::filesystem::path folder_;
  std::vector<Original> originals_;
};

}  // namespace touchtrack::fuzz
