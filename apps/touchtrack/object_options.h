// Options shared by the commands that find and follow objects (detect, track, demo): the
// ground plane, the prepared-model cache, BOP ids and the BOP results format.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <Eigen/Core>

#include "touchtrack/core/pose.h"
#include "touchtrack/detect/object_model.h"
#include "touchtrack/model_argument.h"
#include "touchtrack/scene/output_space.h"

namespace touchtrack::app {

// --plane: fitted (auto), not used (none), or through three pixels x1,y1,x2,y2,x3,y3.
struct PlaneChoice {
  enum class Kind { kAuto, kNone, kPixels } kind = Kind::kAuto;
  std::array<Eigen::Vector2i, 3> pixels{};
};
// Throws Error naming --plane for anything else.
[[nodiscard]] PlaneChoice ParsePlane(const std::string& text);

// --cache DIR / --no-cache: where prepared models are kept.
struct CacheOptions {
  std::string dir;  // empty: $XDG_CACHE_HOME/touchtrack (or ~/.cache/touchtrack)
  bool none = false;
};
void AddCacheOptions(CLI::App& command, CacheOptions& options);

// The prepared model, from the cache when it holds this mesh and these parameters. A
// default cache folder that cannot be used is a warning; a given one is an Error.
[[nodiscard]] PreparedModel PrepareModel(const ModelArgument& model, const PrepareParams& params,
                                         const CacheOptions& cache);

// BOP ids from names: the number in "obj_000005" and in a scene folder "000001"; `fallback` otherwise.
[[nodiscard]] int TrailingNumber(const std::string& name, int fallback);

// The header and one line of the BOP challenge's results format: scene_id,im_id,obj_id,
// score,R,t,time (R row-major, t in mm, OpenCV camera frame, space-separated; time in
// seconds for the whole image).
inline constexpr const char* kBopResultsHeader = "scene_id,im_id,obj_id,score,R,t,time\n";
[[nodiscard]] std::string BopResultLine(int scene_id, std::int64_t im_id, int obj_id, float score,
                                        const Pose& camera_T_model, double time_s);

// A pose in `space` as JSON: translation_mm (x, y, z) and rotation (output_R_model, row-major).
[[nodiscard]] nlohmann::json PoseJson(const Pose& camera_T_model, OutputFrame space);

}  // namespace touchtrack::app
