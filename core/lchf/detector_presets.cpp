#include "lchf/detector_presets.h"

#include <stdexcept>

namespace lchf::detector {

std::vector<std::string> detectorPresetNames() { return {"accurate", "fast", "paper"}; }

DetectorOptions detectorPreset(const std::string& name) {
  DetectorOptions o;  // accurate: the defaults are the best measured configuration
  if (name == "accurate") return o;
  if (name == "fast") {
    o.iterations = 0;
    o.in_plane_search = 1;
    o.max_hypotheses = 10;
    o.pose_search = 0;
    o.explain_away_passes = 0;
    o.axis_turns = 0;
    o.quarter_turns = false;
    return o;
  }
  if (name == "paper") {
    o.iterations = 10;
    o.in_plane_search = 1;
    o.max_hypotheses = 10;
    o.verify_rotations = 0;
    o.pose_search = 0;
    o.axis_turns = 0;
    o.quarter_turns = false;
    o.explain_away_passes = 0;
    o.background_prior = false;
    o.foreground_update_rate = 1.0;
    return o;
  }
  throw std::invalid_argument("preset must be accurate, fast or paper, not '" + name + "'");
}

std::string detectorPresetSummary(const std::string& name) {
  if (name == "accurate") {
    return "the default: every stage beyond the paper (priors, in-plane search, pose search, verification, turns, "
           "explaining away); the best measured on real-like data";
  }
  if (name == "fast") return "votes and rotation verification only, no iterations: for stepping through frames live";
  if (name == "paper") return "the paper's own pipeline: votes only, p_fg = 1, Eq. 9 undamped, 10 iterations";
  throw std::invalid_argument("preset must be accurate, fast or paper, not '" + name + "'");
}

}  // namespace lchf::detector
