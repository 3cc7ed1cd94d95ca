// touchtrack: one binary, one subcommand per job. Errors follow the policy of
// core/error.h: one line "touchtrack: <what>", exit code 2 for bad input.
#include <cstdlib>
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "touchtrack/core/allocator.h"
#include "touchtrack/core/error.h"
#include "touchtrack/commands.h"

int main(int argc, char** argv) {
  touchtrack::KeepResidentSizeSteady();
  CLI::App app{"touchtrack: track everyday objects with a depth camera, and the touches on them"};
  app.set_version_flag("--version", "touchtrack 0.1.0");
  app.require_subcommand(1);
  touchtrack::app::AddInfoCommand(app);
  touchtrack::app::AddParamsCommand(app);
  touchtrack::app::AddGenerateCommand(app);
  touchtrack::app::AddSimulateCommand(app);
  touchtrack::app::AddDemoCommand(app);
  touchtrack::app::AddDetectCommand(app);
  touchtrack::app::AddTrackCommand(app);
  touchtrack::app::AddRecordCommand(app);
  touchtrack::app::AddEvalCommand(app);
  touchtrack::app::AddZonesCommand(app);
  touchtrack::app::AddEvalTouchCommand(app);
  touchtrack::app::AddViewCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "touchtrack: " << e.what() << " (see touchtrack --help)\n";
    return touchtrack::kExitBadInput;
  } catch (const touchtrack::Error& e) {
    std::cerr << "touchtrack: " << e.what() << "\n";
    return touchtrack::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "touchtrack: internal error: " << e.what() << "\n";
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
