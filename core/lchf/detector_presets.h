#pragma once
// Named detector configurations: what `lchf detect --preset` and the studio's preset menu set.
//   accurate  the default (DetectorOptions{}): the best configuration measured on real-like
//             data (docs/results/real-like), with every stage beyond the paper;
//   fast      the same detector with the costliest stages cut (the in-plane search, the turns,
//             explaining away), for stepping through frames in the studio;
//   paper     the paper's own pipeline: votes only (no verification, no pose search, no
//             turns, no explaining away), no priors (p_fg = 1), Eq. 9 undamped, 10 iterations.
#include <string>
#include <vector>

#include "lchf/detector.h"

namespace lchf::detector {

std::vector<std::string> detectorPresetNames();  // accurate (the default), fast, paper
// Throws std::invalid_argument naming the choices for an unknown name.
DetectorOptions detectorPreset(const std::string& name);
// One line per preset: what it is for (the CLI's --help and the studio's tooltips).
std::string detectorPresetSummary(const std::string& name);

}  // namespace lchf::detector
