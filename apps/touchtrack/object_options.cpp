#include "touchtrack/object_options.h"

#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

#include "touchtrack/core/error.h"
#include "touchtrack/scene/output_space.h"

namespace touchtrack::app {
namespace {

std::filesystem::path DefaultCacheDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') return std::filesystem::path(xdg) / "touchtrack";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::filesystem::path(home) / ".cache" / "touchtrack";
  }
  return {};
}

}  // namespace

PlaneChoice ParsePlane(const std::string& text) {
  PlaneChoice choice;
  if (text == "auto") return choice;
  if (text == "none") {
    choice.kind = PlaneChoice::Kind::kNone;
    return choice;
  }
  std::vector<int> numbers;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const long value = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || end == nullptr || *end != '\0' || value < 0 || value > 100000) {
      numbers.clear();
      break;
    }
    numbers.push_back(static_cast<int>(value));
  }
  if (numbers.size() != 6) {
    throw Error("--plane: '" + text + "' is not a plane; expected auto, none or three pixels x1,y1,x2,y2,x3,y3");
  }
  choice.kind = PlaneChoice::Kind::kPixels;
  for (std::size_t i = 0; i < 3; ++i) choice.pixels[i] = Eigen::Vector2i(numbers[2 * i], numbers[2 * i + 1]);
  return choice;
}

void AddCacheOptions(CLI::App& command, CacheOptions& options) {
  CLI::Option* dir =
      command.add_option("--cache", options.dir, "folder of prepared-model caches (default: $XDG_CACHE_HOME/touchtrack)");
  command.add_flag("--no-cache", options.none, "prepare the model afresh, read and write no cache")->excludes(dir);
}

PreparedModel PrepareModel(const ModelArgument& model, const PrepareParams& params, const CacheOptions& cache) {
  if (cache.none) return Prepare(model.mesh, params);
  const bool default_dir = cache.dir.empty();
  const std::filesystem::path dir = default_dir ? DefaultCacheDir() : std::filesystem::path(cache.dir);
  if (dir.empty()) return Prepare(model.mesh, params);
  char name[64];
  std::snprintf(name, sizeof name, "-%016" PRIx64 ".ttmodel", ModelFingerprint(model.mesh, params));
  try {
    std::filesystem::create_directories(dir);
    PrepareCachedResult cached = PrepareCached(model.mesh, params, dir / (model.name + name));
    if (!cached.note.empty()) std::fprintf(stderr, "touchtrack: model cache: %s\n", cached.note.c_str());
    return std::move(cached.model);
  } catch (const std::filesystem::filesystem_error& e) {
    if (!default_dir) throw FileError(dir, std::string("cannot be used as the model cache: ") + e.code().message());
    std::fprintf(stderr, "touchtrack: model cache not used (%s)\n", e.what());
  } catch (const Error& e) {
    if (!default_dir) throw;
    std::fprintf(stderr, "touchtrack: model cache not used (%s)\n", e.what());
  }
  return Prepare(model.mesh, params);
}

int TrailingNumber(const std::string& name, int fallback) {
  // The digits at the end, after '_' or alone: "obj_000005" → 5, "000001" → 1. (By hand:
  // std::regex trips GCC 12's -Wmaybe-uninitialized under the sanitizers.)
  std::size_t start = name.size();
  while (start > 0 && std::isdigit(static_cast<unsigned char>(name[start - 1])) != 0) --start;
  const std::size_t n_digits = name.size() - start;
  if (n_digits == 0 || n_digits > 9 || (start > 0 && name[start - 1] != '_')) return fallback;
  return std::stoi(name.substr(start));
}

nlohmann::json PoseJson(const Pose& camera_T_model, OutputFrame space) {
  const OutputPose pose = CameraPoseToOutput(camera_T_model, space);
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation.push_back(pose.rotation(r, c));
  }
  return {{"translation_mm", {pose.translation_mm.x(), pose.translation_mm.y(), pose.translation_mm.z()}},
          {"rotation", rotation}};
}

std::string BopResultLine(int scene_id, std::int64_t im_id, int obj_id, float score, const Pose& camera_T_model,
                          double time_s) {
  const OutputPose pose = CameraPoseToOutput(camera_T_model, OutputFrame::kOpenCv);
  char line[512];
  int n = std::snprintf(line, sizeof line, "%d,%" PRId64 ",%d,%.6f,", scene_id, im_id, obj_id, static_cast<double>(score));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%s%.9f", r + c == 0 ? "" : " ",
                         static_cast<double>(pose.rotation(r, c)));
    }
  }
  std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.6f %.6f %.6f,%.6f\n",
                static_cast<double>(pose.translation_mm.x()), static_cast<double>(pose.translation_mm.y()),
                static_cast<double>(pose.translation_mm.z()), time_s);
  return line;
}

}  // namespace touchtrack::app
