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
  if (model == "mug") return {MakeMug(), "mug"};
  if (model == "duck") return {MakeDuck(), "duck"};
  // Geometry only: a solid colour stands in for the file's, so no colour is asked for.
  ModelLoadOptions options;
  options.solid_color = Rgb8{128, 128, 128};
  LoadedModel loaded = LoadModel(model, options);
  for (const std::string& warning : loaded.warnings) std::fprintf(stderr, "touchtrack: %s: %s\n", model.c_str(), warning.c_str());
  return {std::move(loaded.mesh), std::filesystem::path(model).stem().string()};
}

}  // namespace touchtrack::app
