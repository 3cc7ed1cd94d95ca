// `touchtrack generate mug|duck -o FILE [--set name=value]...`: writes a procedural model as a
// PLY in millimetres. The built-in data/models/mug.ply is this command's output with the
// defaults (a test checks that it still is).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "touchtrack/commands.h"
#include "touchtrack/core/error.h"
#include "touchtrack/io/model_loader.h"
#include "touchtrack/param_settings.h"
#include "touchtrack/sim/procedural_duck.h"
#include "touchtrack/sim/procedural_mug.h"

namespace touchtrack::app {

void AddGenerateCommand(CLI::App& app) {
  struct Options {
    std::string shape;
    std::string output;
    std::vector<std::string> settings;
  };
  auto options = std::make_shared<Options>();
  CLI::App* generate = app.add_subcommand("generate", "Write a procedural model (PLY, mm)");
  generate->add_option("SHAPE", options->shape, "the shape: mug or duck")->required();
  generate->add_option("-o,--output", options->output, "the PLY file to write")->required();
  generate->add_option("--set", options->settings, "a parameter of the shape, name=value (see touchtrack params sim)");
  generate->callback([options] {
    Mesh mesh;
    if (options->shape == "mug") {
      MugParams params;
      ApplyParamSettings(params, options->settings, "--set");
      mesh = MakeMug(params);
    } else if (options->shape == "duck") {
      DuckParams params;
      ApplyParamSettings(params, options->settings, "--set");
      mesh = MakeDuck(params);
    } else {
      throw Error("generate: '" + options->shape + "' is not a shape; expected mug or duck");
    }
    SaveModelPly(mesh, options->output);
    std::cout << "wrote " << options->output << ": " << mesh.n_vertices() << " vertices, " << mesh.n_faces()
              << " faces\n";
  });
}

}  // namespace touchtrack::app
