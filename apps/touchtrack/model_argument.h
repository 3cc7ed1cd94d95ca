// The --model argument of the commands that find or score an object: "mug" or "duck" (the
// built-in procedural models at their default sizes) or a model file (PLY, STL, OBJ).
#pragma once

#include <optional>
#include <string>

#include "touchtrack/core/mesh.h"

namespace touchtrack::app {

struct ModelArgument {
  Mesh mesh;         // model frame, metres
  std::string name;  // "mug", "duck" or the file's stem, for messages and cache files
  std::optional<Rgb8> color;  // the object's solid colour where known (the built-in ones: their simulated colour)
};

// Throws Error (naming the file and what is wrong) for a file that cannot be loaded.
[[nodiscard]] ModelArgument LoadModelArgument(const std::string& model);

}  // namespace touchtrack::app
