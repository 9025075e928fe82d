#include "lchf/detector_option_table.h"

#include "lchf/detector_presets.h"

// Each row names only the fields it sets; the rest keep OptionSpec's defaults (GCC warns for
// every omitted field of a designated initialiser, and gives those without an initialiser of
// their own, the vectors, one would crash GCC 12: "internal compiler error in nothrow_spec_p").
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace lchf::detector {

// Limits: what the detector handles, not what is sensible (the presets and docs/detector.md say
// that); a real with no natural upper end gets one far beyond any use, so the studio's fields
// have a range. Order: each stage's rows in the order of the studio's form and of the CLI's
// help; the stages in the order they run.
const std::vector<OptionSpec<DescentOptions>>& descentOptionTable() {
  using O = DescentOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "stride_px", .flag = "stride", .label = "Stride (px)",
       .help = "Patch centres every n pixels (only pixels with valid depth)", .field = &O::stride_px, .low = 1,
       .high = 64},
      {.member = "in_plane_search", .flag = "in-plane-search", .label = "In-plane search",
       .help = "Also match the templates turned by 360/n degrees about the viewing ray: finds objects at in-plane "
               "rotations the training views do not show, at a multiple of the time (1: the paper's detector)",
       .field = &O::in_plane_search, .choices = {1, 2, 4, 8},
       .choice_names = {"off (the paper)", "2 turns of 180 deg", "4 turns of 90 deg", "8 turns of 45 deg"}},
      {.member = "trees", .flag = "trees", .label = "Trees",
       .help = "Only the forest's first n trees go down and vote: less work, noisier votes (0: every tree)",
       .field = &O::trees, .low = 0, .high = 1000, .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<LatentClassOptions>>& latentClassOptionTable() {
  using O = LatentClassOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "iterations", .flag = "iterations", .label = "Iterations",
       .help = "Latent-class iterations before the final vote (Algorithm 1); 0: a plain Hough forest",
       .field = &O::iterations, .low = 0, .high = 20},
      {.member = "trees_per_iteration", .flag = "trees-per-iteration", .label = "Trees per iteration",
       .help = "Trees voting per iteration: 0 splits the forest into two halves that alternate (co-training); "
               "k draws k trees at random (bagging)",
       .field = &O::trees_per_iteration, .low = 0, .high = 1000},
      {.member = "foreground_update_rate", .flag = "update-rate", .label = "Update rate",
       .help = "Damping of the latent-class update: p_fg moves this far towards the round's foreground fraction "
               "(1: the paper's Eq. 9)",
       .field = &O::foreground_update_rate, .low = 0, .high = 1, .low_open = true, .step = 0.05, .decimals = 2},
      {.member = "foreground_radius", .flag = "foreground-radius", .label = "Foreground radius",
       .help = "Consensus patches within this fraction of the diameter of a hypothesis' centre label foreground "
               "(Eq. 8)",
       .field = &O::foreground_radius, .low = 0, .high = 5, .low_open = true, .step = 0.1, .decimals = 2,
       .advanced = true},
      {.member = "background_prior", .flag = "background-prior", .label = "Background priors",
       .help = "Start the leaves from the forest's background and colour priors (learnt at training from generic "
               "background frames) instead of the paper's p_fg = 1",
       .field = &O::background_prior},
      {.member = "verify_iterations", .flag = "verify-iterations", .label = "Verify every iteration",
       .help = "With verification: verify in every iteration, so only verified hypotheses label foreground "
               "(several times slower)",
       .field = &O::verify_iterations},
  };
  return table;
}

const std::vector<OptionSpec<LocalisationOptions>>& localisationOptionTable() {
  using O = LocalisationOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "max_hypotheses", .flag = "hypotheses", .label = "Hypotheses",
       .help = "Vote peaks kept per object (non-maximum suppression in the 2D vote map)",
       .field = &O::max_hypotheses, .low = 1, .high = 100},
      {.member = "min_score", .flag = "min-score", .label = "Min score",
       .help = "Vote score a hypothesis needs to be valid without verification and during the iterations (about "
               "the fraction of the object's patches agreeing on the pose)",
       .field = &O::min_score, .low = 0, .high = 10, .step = 0.01, .decimals = 3},
      {.member = "vote_sigma_px", .flag = "vote-sigma", .label = "Vote map sigma (px)",
       .help = "Gaussian smoothing of the 2D vote map before its peaks are taken (0: none)",
       .field = &O::vote_sigma_px, .low = 0, .high = 20, .step = 0.5, .decimals = 1, .advanced = true},
      {.member = "translation_bandwidth", .flag = "translation-bandwidth", .label = "Translation bandwidth",
       .help = "Bandwidth of the 3D mean shift of a peak's votes, as a fraction of the object's diameter",
       .field = &O::translation_bandwidth, .low = 0, .high = 1, .low_open = true, .step = 0.01, .decimals = 3,
       .advanced = true},
      {.member = "rotation_bandwidth_deg", .flag = "rotation-bandwidth", .label = "Rotation bandwidth (deg)",
       .help = "Kernel width of the rotation modes of a hypothesis' votes",
       .field = &O::rotation_bandwidth_deg, .low = 0, .high = 180, .low_open = true, .step = 1, .decimals = 1,
       .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<PoseSearchStageOptions>>& poseSearchStageOptionTable() {
  using O = PoseSearchStageOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "pose_search", .flag = "pose-search", .label = "Pose search",
       .help = "With verification: poses found by searching the depth and colour around each peak that join the "
               "verified candidates (0: the vote modes only)",
       .field = &O::pose_search, .low = 0, .high = 20},
      {.member = "pose_search_rolls", .flag = "pose-search-rolls", .label = "Pose search rolls",
       .help = "With the pose search: turns about the viewing ray its coarse pass tries per view (the refinement "
               "then turns in steps of 6 degrees and less)",
       .field = &O::pose_search_rolls, .low = 4, .high = 72, .advanced = true},
      {.member = "min_coarse_agreement", .flag = "min-coarse-agreement", .label = "Search refines from",
       .help = "With the pose search: a search whose coarse pass found no pose with this point score (-1 to 1) "
               "is not refined and adds no candidates (0 or less: every search refined)",
       .field = &O::min_coarse_agreement, .low = -1, .high = 1, .step = 0.01, .decimals = 2, .advanced = true},
      {.member = "merge_peaks_within", .flag = "merge-peaks-within", .label = "Merge peaks within",
       .help = "With verification: a peak whose centre lies within this fraction of the diameter of a stronger "
               "one's is verified with it (one pose search and one set of turns; 0: off)",
       .field = &O::merge_peaks_within, .low = 0, .high = 0.5, .step = 0.01, .decimals = 3, .advanced = true},
      {.member = "reuse_search_within", .flag = "reuse-search-within", .label = "Reuse pose search within",
       .help = "With explaining away: a later pass's peak within this fraction of the diameter of one searched "
               "before takes that search's poses (0: off)",
       .field = &O::reuse_search_within, .low = 0, .high = 0.5, .step = 0.01, .decimals = 3, .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<TurnOptions>>& turnOptionTable() {
  using O = TurnOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "axis_turns", .flag = "axis-turns", .label = "Turns about the axis",
       .help = "With verification: for an object that is nearly a surface of revolution (a cup), the chosen pose "
               "turned about its axis in n steps joins the candidates (0 or 1: off)",
       .field = &O::axis_turns, .low = 0, .high = 360},
      {.member = "quarter_turns", .flag = "quarter-turns", .label = "Quarter turns",
       .help = "With verification: the chosen pose's quarter, half and three-quarter turns about the model's "
               "principal axes join the candidates (a carton's square section repeats under a quarter turn)",
       .field = &O::quarter_turns, .advanced = true},
      {.member = "turn_min_depth_agreement", .flag = "turn-min-depth", .label = "Turns need depth agreement",
       .help = "With turns: the chosen pose is turned only at a peak where some candidate's depth agreement (the "
               "bound of its verification score) reaches this (0: at every peak)",
       .field = &O::turn_min_depth_agreement, .low = 0, .high = 1, .step = 0.05, .decimals = 2, .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<VerificationOptions>>& verificationOptionTable() {
  using O = VerificationOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "verify_rotations", .flag = "verify", .label = "Verified rotations",
       .help = "Rotation modes per hypothesis verified by rendering against the depth (0: the paper's single "
               "rotation mode, no rendering)",
       .field = &O::verify_rotations, .low = 0, .high = 20},
      {.member = "vote_candidates_rendered", .flag = "vote-candidates-rendered", .label = "Vote candidates rendered",
       .help = "With the pose search: of each peak's rotation modes and their half turns, only the best n by the "
               "search's point score are rendered (0: all)",
       .field = &O::vote_candidates_rendered, .low = 0, .high = 100, .advanced = true},
      {.member = "min_verification", .flag = "min-verification", .label = "Min verification",
       .help = "With verification: verification score a final hypothesis needs to be valid",
       .field = &O::min_verification, .low = 0, .high = 1, .step = 0.05, .decimals = 2},
      {.member = "min_vote_score", .flag = "min-vote-score", .label = "Min vote score",
       .help = "With verification: vote score a final hypothesis needs besides its verification score (the votes "
               "then only say that something is there)",
       .field = &O::min_vote_score, .low = 0, .high = 10, .step = 0.001, .decimals = 4, .advanced = true},
      {.member = "silhouette_scoring", .flag = "silhouette-scoring", .label = "Silhouette scoring",
       .help = "With verification: score hypotheses by how much their silhouette stands out of the measured depth "
               "and how much of them the depth confirms (rejects meshes fitted into real clutter)",
       .field = &O::silhouette_scoring},
      {.member = "min_silhouette_contrast", .flag = "min-silhouette-contrast", .label = "Min silhouette contrast",
       .help = "With silhouette scoring: share of the measured pixels just outside a valid hypothesis' silhouette "
               "that must lie behind it (0: any)",
       .field = &O::min_silhouette_contrast, .low = 0, .high = 1, .step = 0.05, .decimals = 2},
      {.member = "verify_tolerance_mm", .flag = "verify-tolerance", .label = "Verification tolerance (mm)",
       .help = "With verification: a rendered pixel agrees with the measured depth within this distance",
       .field = &O::verify_tolerance_mm, .low = 0, .high = 200, .low_open = true, .step = 1, .decimals = 1,
       .advanced = true},
      {.member = "render_cell", .flag = "render-cell", .label = "Render cell",
       .help = "With verification: the renders use the mesh with its vertices clustered in cells of this fraction "
               "of the diameter, when it has more than 5,000 (0: the full mesh)",
       .field = &O::render_cell, .low = 0, .high = 0.2, .step = 0.01, .decimals = 3, .advanced = true},
  };
  return table;
}

const std::vector<OptionSpec<ExplainAwayOptions>>& explainAwayOptionTable() {
  using O = ExplainAwayOptions;
  static const std::vector<OptionSpec<O>> table = {
      {.member = "explain_away_passes", .flag = "explain-away", .label = "Explaining away",
       .help = "With verification: passes in which the patches on pixels the valid hypotheses explain stop voting "
               "and the peaks of the remaining votes are verified too (instances side by side; 0: off)",
       .field = &O::explain_away_passes, .low = 0, .high = 10},
      {.member = "explained_overlap", .flag = "explained-overlap", .label = "Explained overlap",
       .help = "With explaining away: a new valid hypothesis is kept when at most this share of the pixels it "
               "explains were explained already",
       .field = &O::explained_overlap, .low = 0, .high = 1, .step = 0.05, .decimals = 2, .advanced = true},
  };
  return table;
}

namespace {
DescentOptions& descentOf(DetectorOptions& o) { return o.descent; }
LatentClassOptions& latentOf(DetectorOptions& o) { return o.latent; }
LocalisationOptions& localisationOf(DetectorOptions& o) { return o.localisation; }
PoseSearchStageOptions& searchOf(DetectorOptions& o) { return o.search; }
TurnOptions& turnsOf(DetectorOptions& o) { return o.turns; }
VerificationOptions& verificationOf(DetectorOptions& o) { return o.verification; }
ExplainAwayOptions& explainAwayOf(DetectorOptions& o) { return o.explain_away; }
}  // namespace

const std::vector<DetectorOptionSpec>& detectorOptionTable() {
  using O = DetectorOptions;
  static const std::vector<DetectorOptionSpec> table = [] {
    std::vector<DetectorOptionSpec> t;
    liftOptions(descentOptionTable(), "descent.", &descentOf, &t);
    liftOptions(latentClassOptionTable(), "latent.", &latentOf, &t);
    liftOptions(localisationOptionTable(), "localisation.", &localisationOf, &t);
    liftOptions(poseSearchStageOptionTable(), "search.", &searchOf, &t);
    liftOptions(turnOptionTable(), "turns.", &turnsOf, &t);
    liftOptions(verificationOptionTable(), "verification.", &verificationOf, &t);
    liftOptions(explainAwayOptionTable(), "explain_away.", &explainAwayOf, &t);
    // The members of DetectorOptions itself.
    t.insert(t.end(), {
        {.member = "icp_refine", .flag = "icp", .label = "ICP refinement",
         .help = "Refine the final hypotheses with ICP (PCL) on the scene points of their occlusion-aware masks",
         .field = &O::icp_refine},
        {.member = "seed", .flag = "seed", .label = "Seed", .help = "Random seed of the tree bagging",
         .field = &O::seed, .low = 0, .high = 2147483647},
    });
    return t;
  }();
  return table;
}

std::string describeOption(const DetectorOptionSpec& spec) {
  const DetectorOptions defaults;
  std::string text = spec.help + " (";
  if (const std::string limits = spec.limits(); !limits.empty()) text += limits + "; ";
  text += "default " + spec.format(spec.get(defaults));
  for (const std::string& name : detectorPresetNames()) {
    const double value = spec.get(detectorPreset(name));
    if (value != spec.get(defaults)) text += "; " + name + ": " + spec.format(value);
  }
  return text + ")";
}

std::string DescentOptions::validate() const { return validateByTable(descentOptionTable(), *this); }
std::string LatentClassOptions::validate() const { return validateByTable(latentClassOptionTable(), *this); }
std::string LocalisationOptions::validate() const { return validateByTable(localisationOptionTable(), *this); }
std::string PoseSearchStageOptions::validate() const { return validateByTable(poseSearchStageOptionTable(), *this); }
std::string TurnOptions::validate() const { return validateByTable(turnOptionTable(), *this); }
std::string VerificationOptions::validate() const { return validateByTable(verificationOptionTable(), *this); }
std::string ExplainAwayOptions::validate() const { return validateByTable(explainAwayOptionTable(), *this); }
std::string DetectorOptions::validate() const { return validateByTable(detectorOptionTable(), *this); }

}  // namespace lchf::detector
