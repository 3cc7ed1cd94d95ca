// OpenSequence: which reader a folder needs, decided from the files it holds.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/sequence_readers.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/sequence.h"

namespace touchtrack {
namespace sequence_detail {

nlohmann::json ReadJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw FileError(file, "cannot open the file for reading");
  if (in.peek() == std::ifstream::traits_type::eof()) throw FileError(file, "invalid JSON: the file is empty");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    // what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..." (or
    // "[json.exception.out_of_range.406] number overflow parsing '1e999'").
    std::string what = error.what();
    const std::size_t end_of_id = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && end_of_id != std::string::npos) what.erase(0, end_of_id + 2);
    throw FileError(file, "invalid JSON: " + what);
  }
}

void CheckDepthIsMeasured(const std::filesystem::path& file, const DepthImage& depth, bool& warned_no_depth) {
  if (depth.pixels.empty()) return;
  const auto [lowest, highest] = std::minmax_element(depth.pixels.begin(), depth.pixels.end());
  if (*lowest == 65535) {
    throw FrameReadError(file, "every pixel is 65535, the largest value: not a depth measurement "
                               "(a saturated or wrongly converted image?)");
  }
  if (*highest == 0 && !warned_no_depth) {
    warned_no_depth = true;
    std::string line = "touchtrack: warning: ";
    line.append(file.string()).append(": no depth measurement in the frame (every pixel is 0); it is processed as an "
                                      "empty view (later such frames are not reported)\n");
    std::fputs(line.c_str(), stderr);
  }
}

}  // namespace sequence_detail

namespace {

constexpr const char* kNotASequence =
    "not a sequence folder; expected a BOP scene (scene_camera.json, depth/) or a TUM folder (rgb.txt, depth.txt)";
// Splits of a BOP dataset root that may hold the scene.
constexpr std::array<const char*, 3> kBopSplits = {"test", "val", "train"};

bool IsFile(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error);
}

bool IsBopScene(const std::filesystem::path& folder) { return IsFile(folder / "scene_camera.json"); }

bool IsTumFolder(const std::filesystem::path& folder) {
  return IsFile(folder / "rgb.txt") && IsFile(folder / "depth.txt");
}

// Scene folders (with scene_camera.json) under test/, val/ and train/, as "split/scene".
std::vector<std::filesystem::path> BopScenesUnderRoot(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> scenes;
  for (const char* split : kBopSplits) {
    std::error_code error;
    if (!std::filesystem::is_directory(root / split, error)) continue;
    std::vector<std::filesystem::path> in_split;
    for (const auto& entry : std::filesystem::directory_iterator(root / split, error)) {
      if (entry.is_directory(error) && IsBopScene(entry.path())) {
        in_split.push_back(std::filesystem::path(split) / entry.path().filename());
      }
    }
    std::sort(in_split.begin(), in_split.end());
    scenes.insert(scenes.end(), in_split.begin(), in_split.end());
  }
  return scenes;
}

// The BOP scene `folder` is, or the one scene of the dataset it is the root of; nullopt if
// neither. Throws for a dataset of several scenes.
std::optional<std::filesystem::path> BopSceneIn(const std::filesystem::path& folder) {
  if (IsBopScene(folder)) return folder;
  const std::vector<std::filesystem::path> scenes = BopScenesUnderRoot(folder);
  if (scenes.size() == 1) return folder / scenes.front();
  if (scenes.size() > 1) {
    std::string listed;
    for (const auto& scene : scenes) listed += (listed.empty() ? "" : ", ") + scene.generic_string();
    throw FileError(folder, "BOP dataset with " + std::to_string(scenes.size()) + " scenes (" + listed +
                                "); expected one: open a scene folder itself");
  }
  return std::nullopt;
}

}  // namespace

FrameReadError::FrameReadError(const std::filesystem::path& file, const std::string& reason)
    : Error(FileError(file, reason).what()), file_(file.string()), reason_(reason) {}

SkippedFrame MakeSkippedFrame(const SequenceReader& reader, std::size_t position, const FrameReadError& error) {
  SkippedFrame skipped;
  skipped.position = position;
  const std::vector<std::int64_t>& ids = reader.info().frame_ids;
  skipped.frame_id = position < ids.size() ? ids[position] : static_cast<std::int64_t>(position);
  skipped.timestamp_s = reader.TimestampS(position);
  skipped.file = error.file();
  skipped.reason = error.reason();
  return skipped;
}

std::string SkippedFrameJsonLine(const SkippedFrame& skipped) {
  nlohmann::ordered_json line;
  line["type"] = "frame_skipped";
  line["frame"] = skipped.frame_id;
  line["timestamp_s"] = skipped.timestamp_s;
  line["file"] = skipped.file;
  line["reason"] = skipped.reason;
  return line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void WarnSkippedFrame(const SkippedFrame& skipped) {
  std::string line = "touchtrack: warning: ";
  line.append(skipped.file).append(": ").append(skipped.reason);
  line.append("; skipped frame ").append(std::to_string(skipped.frame_id)).append("\n");
  std::fputs(line.c_str(), stderr);
}

Error NoReadableFrameError(const std::filesystem::path& sequence, const std::vector<SkippedFrame>& skipped) {
  std::string what = "no frame could be read: all ";
  what.append(std::to_string(skipped.size())).append(" were skipped");
  if (!skipped.empty()) what.append(" (the first: ").append(skipped.front().file).append(": ").append(skipped.front().reason).append(")");
  return FileError(sequence, what);
}

std::optional<RgbdFrame> SequenceReader::Next() {
  while (next_position_ < size()) {
    const std::size_t position = next_position_++;
    try {
      RgbdFrame frame = ReadFrame(position);
      ++n_returned_;
      return frame;
    } catch (const FrameReadError& error) {
      skipped_.push_back(MakeSkippedFrame(*this, position, error));
      WarnSkippedFrame(skipped_.back());
    }
  }
  if (n_returned_ == 0 && !skipped_.empty()) throw NoReadableFrameError(info().path, skipped_);
  return std::nullopt;
}

std::string_view SequenceFormatName(SequenceFormat format) {
  switch (format) {
    case SequenceFormat::kBop: return "BOP";
    case SequenceFormat::kTum: return "TUM";
    case SequenceFormat::kSimulated: return "simulated";
  }
  return "unknown";
}

std::unique_ptr<SequenceReader> OpenSequence(const std::filesystem::path& folder) {
  std::error_code error;
  if (!std::filesystem::exists(folder, error)) {
    throw FileError(folder, "no such folder; expected a BOP scene or a TUM folder");
  }
  if (!std::filesystem::is_directory(folder, error)) {
    throw FileError(folder, "not a folder; expected a BOP scene or a TUM folder");
  }
  if (IsBopScene(folder)) return sequence_detail::OpenBopScene(folder);
  if (IsTumFolder(folder)) return sequence_detail::OpenTumFolder(folder);
  if (const std::optional<std::filesystem::path> scene = BopSceneIn(folder)) return sequence_detail::OpenBopScene(*scene);
  throw FileError(folder, kNotASequence);
}

SequenceGroundTruth ReadBopGroundTruth(const std::filesystem::path& folder) {
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error)) throw FileError(folder, "no such folder; expected a BOP scene");
  if (const std::optional<std::filesystem::path> scene = BopSceneIn(folder)) {
    return sequence_detail::ReadBopSceneGroundTruth(*scene);
  }
  throw FileError(folder, "not a BOP scene; expected a scene folder (scene_camera.json, scene_gt.json) or a dataset of one");
}

}  // namespace touchtrack
