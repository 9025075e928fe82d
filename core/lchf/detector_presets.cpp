#include "lchf/detector_presets.h"

#include <stdexcept>

namespace lchf::detector {

std::vector<std::string> detectorPresetNames() { return {"accurate", "fast", "paper"}; }

namespace {

// The defaults without the searches beyond the votes: one camera roll, 10 peaks, no pose
// search, no turns, no explaining away, no iterations.
DetectorOptions withoutSearches() {
  DetectorOptions o;
  o.latent.iterations = 0;
  o.descent.in_plane_search = 1;
  o.localisation.max_hypotheses = 10;
  o.search.pose_search = 0;
  o.explain_away.explain_away_passes = 0;
  o.turns.axis_turns = 0;
  o.turns.quarter_turns = false;
  return o;
}

}  // namespace

DetectorOptions detectorPreset(const std::string& name) {
  if (name == "accurate") return {};  // the defaults are the best measured configuration
  if (name == "fast") {
    // The rotation verification and the pose search stay: without the pose search, objects at
    // any rotation on real backgrounds are hardly found at all (docs/detector.md, pose_search).
    DetectorOptions o = withoutSearches();
    o.search.pose_search = DetectorOptions{}.search.pose_search;
    // Two turns of the templates (0 and 180 degrees): on the real-like tuning set the fast
    // preset's mean F1 0.467 -> 0.627 for 1.15x the CPU time (4 turns 0.666 at 1.5x, 8 0.683);
    // on the real-like benchmark 0.600 -> 0.724 (docs/detector.md, Presets).
    o.descent.in_plane_search = 2;
    // 20 rolls of the pose search's coarse pass instead of 24, and one search for the peaks
    // within 0.2 of the diameter of a stronger one (session 19): mean F1 on the real-like
    // benchmark 0.724 -> 0.738, tuning set 0.688 -> 0.679, bin-picking set 0.333 -> 0.389, valid
    // false detections on the real clutter frames 2 -> 1, for about 0.9x the time
    // (docs/detector.md, Presets).
    o.search.pose_search_rolls = 20;
    o.search.merge_peaks_within = 0.2;
    // 8 of the forest's 10 trees (session 19): benchmark 0.738 -> 0.737, tuning set 0.679 ->
    // 0.696, bin-picking set 0.389 -> 0.358, real clutter 1 -> 2 valid false detections (the
    // preset's count before the session), for 0.84x the CPU time.
    o.descent.trees = 8;
    return o;
  }
  if (name == "paper") {
    DetectorOptions o = withoutSearches();
    o.verification.verify_rotations = 0;  // the single rotation mode of the votes
    o.verification.silhouette_scoring = false;  // (needs the verification anyway)
    o.latent.background_prior = false;  // every leaf at p_fg = 1
    o.latent.foreground_update_rate = 1.0;  // Eq. 9 undamped
    o.latent.iterations = 10;
    return o;
  }
  throw std::invalid_argument("preset must be accurate, fast or paper, not '" + name + "'");
}

std::string detectorPresetSummary(const std::string& name) {
  if (name == "accurate") {
    return "the default: every stage beyond the paper (priors, in-plane search, pose search, verification, turns, "
           "silhouette scoring, explaining away); the best measured on real-like data";
  }
  if (name == "fast") {
    return "8 trees, two turns of the templates (0 and 180 degrees), 10 peaks (those close together searched once), pose search "
           "(20 rolls), rotation verification and silhouette scoring; no turns about near-symmetries, explaining away or "
           "iterations: about a fifth of the accurate preset's time";
  }
  if (name == "paper") return "the paper's own pipeline: votes only, p_fg = 1, Eq. 9 undamped, 10 iterations";
  throw std::invalid_argument("preset must be accurate, fast or paper, not '" + name + "'");
}

}  // namespace lchf::detector
