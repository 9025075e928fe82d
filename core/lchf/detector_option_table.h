#pragma once
// Every DetectorOptions member a user sets, declared once as data (util/option_table.h):
// DetectorOptions::validate(), `lchf detect`'s flags and the studio's Detector form are made
// from this table. keep_trace is not in it: the studio always keeps the trace and the CLI keeps
// it when --trace is given.
#include <string>
#include <vector>

#include "lchf/detector.h"
#include "util/option_table.h"

namespace lchf::detector {

using DetectorOptionSpec = OptionSpec<DetectorOptions>;

// Each stage's own rows (their validate()), then the detector's: all of them lifted, as
// "<stage>.<member>", with the rows of DetectorOptions itself (icp_refine, seed).
const std::vector<OptionSpec<DescentOptions>>& descentOptionTable();
const std::vector<OptionSpec<LatentClassOptions>>& latentClassOptionTable();
const std::vector<OptionSpec<LocalisationOptions>>& localisationOptionTable();
const std::vector<OptionSpec<PoseSearchStageOptions>>& poseSearchStageOptionTable();
const std::vector<OptionSpec<TurnOptions>>& turnOptionTable();
const std::vector<OptionSpec<VerificationOptions>>& verificationOptionTable();
const std::vector<OptionSpec<ExplainAwayOptions>>& explainAwayOptionTable();
const std::vector<DetectorOptionSpec>& detectorOptionTable();

// The option's help with its limits, its default and the presets that set it otherwise, e.g.
// "Patch centres every n pixels ... (1 to 64; default 6)" or
// "... (1, 2, 4 or 8; default 8; fast: 1, paper: 1)".
std::string describeOption(const DetectorOptionSpec& spec);

}  // namespace lchf::detector
