// The sequence readers behind OpenSequence (private to io).
#pragma once

#include <filesystem>
#include <memory>

#include <nlohmann/json_fwd.hpp>

#include "touchtrack/io/sequence.h"

namespace touchtrack::sequence_detail {

// A BOP scene folder (scene_camera.json, depth/, optional rgb/, scene_gt.json, frames.json).
[[nodiscard]] std::unique_ptr<SequenceReader> OpenBopScene(const std::filesystem::path& scene_folder);

// A TUM RGB-D folder (rgb.txt, depth.txt, optional groundtruth.txt and camera.json).
[[nodiscard]] std::unique_ptr<SequenceReader> OpenTumFolder(const std::filesystem::path& folder);

// Parses a JSON file. Throws "<file>: cannot open the file for reading" or
// "<file>: invalid JSON: parse error at line L, column C: <nlohmann's explanation>"
// ("<file>: invalid JSON: the file is empty" for an empty file).
[[nodiscard]] nlohmann::json ReadJsonFile(const std::filesystem::path& file);

// A camera.json: {"fx", "fy", "cx", "cy", "width", "height"} in pixels. Throws Error naming
// the file and the field.
[[nodiscard]] CameraIntrinsics ReadCameraJson(const std::filesystem::path& file);

}  // namespace touchtrack::sequence_detail
