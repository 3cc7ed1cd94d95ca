#include "touchtrack/model_argument.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "touchtrack/io/model_loader.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack::app {

ModelArgument LoadModelArgument(const std::string& model) {
  const auto rgb = [](int r, int g, int b) {
    return Rgb8{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)};
  };
  if (model == "mug") {
    const MugParams mug;
    return {MakeMug(mug), "mug", rgb(mug.color_r, mug.color_g, mug.color_b)};
  }
  if (model == "duck") {
    const DuckParams duck;
    return {MakeDuck(duck), "duck", rgb(duck.color_r, duck.color_g, duck.color_b)};
  }
  // Geometry only: a solid colour stands in for the file's, so no colour is asked for.
  ModelLoadOptions options;
  options.solid_color = Rgb8{128, 128, 128};
  LoadedModel loaded = LoadModel(model, options);
  for (const std::string& warning : loaded.warnings) std::fprintf(stderr, "touchtrack: %s: %s\n", model.c_str(), warning.c_str());
  return {std::move(loaded.mesh), std::filesystem::path(model).stem().string(), std::nullopt};
}

}  // namespace touchtrack::app
