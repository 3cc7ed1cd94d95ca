// The subcommands of the touchtrack binary; each registers itself on the CLI11 app.
#pragma once

#include <CLI/CLI.hpp>

namespace touchtrack::app {

// `touchtrack info FILE`: what a model or a sequence holds, and what is wrong with it.
void AddInfoCommand(CLI::App& app);
// `touchtrack params [stage]`: every parameter with its default, range and meaning.
void AddParamsCommand(CLI::App& app);

// `touchtrack generate SHAPE -o FILE`: a procedural model as PLY.
void AddGenerateCommand(CLI::App& app);

// `touchtrack simulate SCENARIO -o DIR`: a simulated sequence with ground truth (BOP).
void AddSimulateCommand(CLI::App& app);

// `touchtrack eval --estimate E --truth T [--align PAIRS]`: tracking error (thesis chapter 4).
void AddEvalCommand(CLI::App& app);

// `touchtrack detect --model M --input SRC`: the object's pose in depth frames (initial pose).
void AddDetectCommand(CLI::App& app);

// `touchtrack track --model M --input SRC`: poses, states and quality per frame (JSON lines).
void AddTrackCommand(CLI::App& app);

// `touchtrack record --input URI -o DIR`: a live source recorded as a BOP scene folder.
void AddRecordCommand(CLI::App& app);

// `touchtrack demo`: the mug on the thesis' track, simulated, tracked and scored.
void AddDemoCommand(CLI::App& app);

// `touchtrack zones --model M --zones Z [--preview out.png]`: a zone file on a model, counted and drawn.
void AddZonesCommand(CLI::App& app);

// `touchtrack eval-touch --events E --truth T`: touch detection against touch ground truth (thesis chapter 5).
void AddEvalTouchCommand(CLI::App& app);

// `touchtrack view DIR`: the web viewer on a recording (replayed) or on eval results (plots).
void AddViewCommand(CLI::App& app);

}  // namespace touchtrack::app
