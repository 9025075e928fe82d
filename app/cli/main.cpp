// lchf: the command-line face of the LCHF Studio core.
#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "commands.h"
#include "util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"lchf: Latent-Class Hough Forests for 6-DoF object detection in RGB-D images"};
  app.require_subcommand(1);
  std::vector<std::function<int()>> actions;
  actions.push_back(lchf::cli::addInfoCommand(app));
  actions.push_back(lchf::cli::addSynthCommand(app));
  actions.push_back(lchf::cli::addPreviewCommand(app));
  actions.push_back(lchf::cli::addTrainCommand(app));
  actions.push_back(lchf::cli::addDetectCommand(app));
  actions.push_back(lchf::cli::addEvalCommand(app));
  actions.push_back(lchf::cli::addModelsCommand(app));
  actions.push_back(lchf::cli::addBaselineCommand(app));
  actions.push_back(lchf::cli::addMergeCommand(app));
  actions.push_back(lchf::cli::addImportCommand(app));
  actions.push_back(lchf::cli::addTrackCommand(app));
  actions.push_back(lchf::cli::addProposeCommand(app));
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& action : actions) {
      if (action) {
        if (const int code = action(); code >= 0) return code;
      }
    }
  } catch (const lchf::DataError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
