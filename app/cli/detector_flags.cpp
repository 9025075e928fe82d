#include "detector_flags.h"

#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"
#include "option_flags.h"

namespace lchf::cli {

void addDetectorFlags(CLI::App* cmd, detector::DetectorOptions* options) {
  std::string presets_help = "a named configuration, set before the options below (which override it):";
  for (const std::string& name : detector::detectorPresetNames()) {
    presets_help += "\n  " + name + ": " + detector::detectorPresetSummary(name);
  }
  presets_help += "\nDefault: accurate, the best configuration measured on real-like data (docs/results.md).";
  cmd->add_option_function<std::string>(
         "--preset", [options](const std::string& name) { *options = detector::detectorPreset(name); }, presets_help)
      ->check(CLI::IsMember(detector::detectorPresetNames()));
  addOptionFlags<detector::DetectorOptions>(cmd, detector::detectorOptionTable(), options, detector::describeOption);
}

}  // namespace lchf::cli
