// The sequence readers behind OpenSequence (private to io).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "touchtrack/io/sequence.h"

namespace touchtrack::sequence_detail {

// A BOP scene folder (scene_camera.json, depth/, optional rgb/, scene_gt.json, frames.json).
[[nodiscard]] std::unique_ptr<SequenceReader> OpenBopScene(const std::filesystem::path& scene_folder);

// Its JSON files only, images neither read nor required.
[[nodiscard]] SequenceGroundTruth ReadBopSceneGroundTruth(const std::filesystem::path& scene_folder);

// A TUM RGB-D folder (rgb.txt, depth.txt, optional groundtruth.txt and camera.json).
[[nodiscard]] std::unique_ptr<SequenceReader> OpenTumFolder(const std::filesystem::path& folder);

// Parses a JSON file. Throws "<file>: cannot open the file for reading" or
// "<file>: invalid JSON: parse error at line L, column C: <nlohmann's explanation>"
// ("<file>: invalid JSON: the file is empty" for an empty file).
[[nodiscard]] nlohmann::json ReadJsonFile(const std::filesystem::path& file);

// A camera.json: {"fx", "fy", "cx", "cy", "width", "height"} in pixels. Throws Error naming
// the file and the field.
[[nodiscard]] CameraIntrinsics ReadCameraJson(const std::filesystem::path& file);

// Runs `read` (decoding one image of a frame): an Error it throws becomes a FrameReadError
// of `file` with the same message, so that streaming skips the frame.
template <class Read>
auto ReadFrameImage(const std::filesystem::path& file, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const FrameReadError&) {
    throw;
  } catch (const Error& error) {
    std::string reason = error.what();
    const std::string prefix = file.string() + ": ";
    if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
    throw FrameReadError(file, reason);
  }
}

// Depth that cannot be a measurement: every pixel 65535 is a FrameReadError; every pixel 0
// (no measurement: a covered lens, nothing in range) is returned, with one warning line on
// stderr the first time for this reader (`warned_no_depth`).
void CheckDepthIsMeasured(const std::filesystem::path& file, const DepthImage& depth, bool& warned_no_depth);

}  // namespace touchtrack::sequence_detail
