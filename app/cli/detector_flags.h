#pragma once
// The detector's flags of `lchf detect` (and of any command that detects): --preset, then one
// flag per option of lchf/detector_option_table.h.
#include <CLI/CLI.hpp>

#include "lchf/detector.h"

namespace lchf::cli {

// Binds the flags to `options`. --preset is defined first: CLI11 runs the callbacks in the
// order the options are defined, so a preset sets its values first and any flag given beside
// it wins.
void addDetectorFlags(CLI::App* cmd, detector::DetectorOptions* options);

}  // namespace lchf::cli
