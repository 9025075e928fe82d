// `lchf models`: writes the bundled objects as a BOP models/ folder (PLY + models_info.json),
// e.g. to train on them, annotate with them, or refresh resources/models.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "synth/bundled_objects.h"

namespace lchf::cli {
namespace {

struct ModelsOptions {
  std::string out;
  std::vector<int> ids;  // empty: all
};

int runModels(const ModelsOptions& o) {
  std::vector<synth::BundledObject> chosen;
  for (synth::BundledObject& b : synth::bundledObjects()) {
    if (o.ids.empty() || std::find(o.ids.begin(), o.ids.end(), b.obj_id) != o.ids.end()) chosen.push_back(std::move(b));
  }
  if (chosen.empty()) {
    std::fprintf(stderr, "error: none of the given ids is a bundled object (1 to 6)\n");
    return 2;
  }
  synth::writeModelsFolder(o.out, chosen);
  for (const auto& b : chosen) {
    std::printf("obj %d %-15s %6zu faces, diameter %.1f mm%s\n", b.obj_id, b.name.c_str(), b.model.faces.size(),
                b.info.diameter, b.info.isSymmetric() ? ", symmetric" : "");
  }
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace

std::function<int()> addModelsCommand(CLI::App& app) {
  auto o = std::make_shared<ModelsOptions>();
  CLI::App* cmd = app.add_subcommand("models", "Write the bundled objects as a BOP models/ folder");
  cmd->add_option("--out", o->out, "folder to write (e.g. DATASET/models)")->required();
  cmd->add_option("--objects", o->ids, "bundled ids (default: all)");
  return [cmd, o]() { return cmd->parsed() ? runModels(*o) : -1; };
}

}  // namespace lchf::cli
