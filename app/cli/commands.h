#pragma once
// One function per `lchf` subcommand: each registers its options on the parent app and runs
// when selected. main.cpp only wires them up.
#include <CLI/CLI.hpp>
#include <functional>

namespace lchf::cli {

// Returns the action to run when the subcommand was chosen (exit code).
std::function<int()> addInfoCommand(CLI::App& app);
std::function<int()> addSynthCommand(CLI::App& app);
std::function<int()> addPreviewCommand(CLI::App& app);
std::function<int()> addTrainCommand(CLI::App& app);
std::function<int()> addDetectCommand(CLI::App& app);
std::function<int()> addEvalCommand(CLI::App& app);
std::function<int()> addModelsCommand(CLI::App& app);
std::function<int()> addBaselineCommand(CLI::App& app);
std::function<int()> addMergeCommand(CLI::App& app);
std::function<int()> addImportCommand(CLI::App& app);
std::function<int()> addTrackCommand(CLI::App& app);
std::function<int()> addProposeCommand(CLI::App& app);

}  // namespace lchf::cli
