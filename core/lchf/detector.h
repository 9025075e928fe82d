#pragma once
// Inference (LCHF Sec. 3.2, Algorithm 1): patches sampled on pixels with depth go down the
// forest once (their leaves are cached); then, per iteration, a subset of trees votes
// (weighted by the leaves' p_fg, Eq. 6-7), hypotheses are localised in three stages (2D vote
// peaks, mean shift in 3D translation, rotation mode given the translation), the consensus
// patches of valid hypotheses are back-projected to label pixels foreground or background
// (Eq. 8), and each leaf's p_fg becomes the fraction of foreground patches reaching it (Eq. 9).
// The iterations' state is returned as a trace for the studio's inspector.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "lchf/forest.h"
#include "lchf/modalities.h"
#include "model/object_model.h"
#include "util/progress.h"

namespace lchf::detector {

// The options of each stage of inference, in the order the stages run. Each stage's options
// are a struct of their own with their own validate() ("<member>: must be ..."); DetectorOptions
// holds them all and prefixes the stage ("verification.min_verification: must be ..."), as
// Ceres' Solver::Options does. Limits, flags and help of every member are declared once in
// lchf/detector_option_table.cpp (a table per stage, lifted into the detector's); the flags of
// `lchf detect` stay flat (--stride, --min-verification). The defaults are the `accurate`
// preset (lchf/detector_presets.h): the best configuration measured on real-like data
// (LINEMOD meshes on real RGB-D backgrounds at any rotation, docs/results.md); `paper` names
// the paper's own pipeline. docs/detector.md gives the reason and the measurement behind each
// default. "Beyond the paper" marks our departures from it.

// Stage 1: patches sampled on the frame and passed down every tree once (lchf/descent.h).
struct DescentOptions {
  int stride_px = 6;  // patch centres every n pixels (with valid depth)
  // Beyond the paper: in-plane rotation search. The forest is trained from views with one
  // camera roll, so an object turned about the viewing ray matches no template. With n > 1
  // every patch also goes down the forest with the templates turned by 360/n degrees (n = 2, 4
  // or 8: 8 x 45 degrees is exact for the quantised labels) and votes with the vote turned
  // alike; the leaves' p_fg are shared. Costs n times the descent and the votes. 1: the paper.
  int in_plane_search = 8;
  // Only the forest's first n trees go down and vote (0: every tree): less descent and vote
  // work for noisier votes. The fast preset's 8 of 10 (docs/detector.md, Presets).
  int trees = 0;
  std::string validate() const;
};

// Stage 2: the latent-class iterations (Algorithm 1): votes weighted by the leaves' p_fg,
// foreground labels (Eq. 8) and the p_fg update (Eq. 9).
struct LatentClassOptions {
  // Latent-class iterations before the final vote. 0 by default: with the searches below they
  // cost more time than they gained on real-like data.
  int iterations = 0;
  // Trees voting per iteration: 0 splits the forest into two halves that alternate and update
  // each other (co-training); k > 0 draws k trees at random (bagging).
  int trees_per_iteration = 0;
  // Beyond the paper: Eq. 9 damped, p_fg <- (1 - rate) p_fg + rate x (foreground fraction);
  // 1 is the paper's update. The full update lets one round's labels decide a leaf: a true
  // instance that shares leaves with clutter loses its votes and then its validity.
  double foreground_update_rate = 0.25;
  double foreground_radius = 1.0;  // consensus pixels within this x diameter of the centre (Eq. 8)
  // Beyond the paper: the leaves start from the forest's background priors instead of p_fg = 1,
  // and a patch whose centre's colour none of its leaf's training patches had votes with the
  // leaf's colour-mismatch prior instead (lchf/background_prior.h). No effect on a forest
  // trained without them.
  bool background_prior = true;
  // Beyond the paper: verify (and search poses) in every iteration, so the iterations'
  // foreground labels (Eq. 8) come from verified hypotheses only; a peak on a bin's wall is
  // otherwise "valid" by its votes and the iterations teach the forest that walls are objects.
  bool verify_iterations = false;
  std::string validate() const;
};

// Stage 3: hypotheses from the votes: 2D vote peaks, mean shift in 3D, rotation modes.
struct LocalisationOptions {
  // Vote peaks kept per object; with the in-plane search a peak's copies in neighbouring turns
  // share the budget.
  int max_hypotheses = 20;
  // A hypothesis is valid when its score reaches this. The score is the vote mass supporting the
  // pose divided by the number of patches the object's silhouette would hold at that distance
  // (so it does not depend on distance or stride); about the fraction of the object's patches
  // that agree on the pose.
  double min_score = 0.04;
  double vote_sigma_px = 2.0;            // smoothing of the 2D vote map
  double translation_bandwidth = 0.08;   // mean shift bandwidth, x diameter
  double rotation_bandwidth_deg = 20.0;  // rotation mode kernel
  std::string validate() const;
};

// Stage 4a, beyond the paper, with the verification: candidate poses from a search of the
// depth around each peak (lchf/pose_search.h), for piles, where the rotation votes are too few
// or too spread.
struct PoseSearchStageOptions {
  // The best `pose_search` views and turns found join the candidates. 0: the vote modes only.
  int pose_search = 4;
  // The coarse pass tries each view at this many turns about the ray (its refinement then
  // turns in steps of 6 degrees and less). 16 takes three quarters of the time of 24 but found
  // a little less and more clutter on real frames (docs/detector.md).
  int pose_search_rolls = 24;
  // Doing less work: a search whose coarse pass found no pose scoring this much (the point
  // score of lchf/pose_search.h, in [-1, 1]) is not refined and adds no candidates: the peak
  // keeps its vote candidates. On the real-like tuning set every search near a true instance
  // reached 0.21 and 60 % of the others stayed below 0.2; at 0.2 the tuning set's detections
  // were identical (docs/detector.md). 0 (or less): every search refined.
  double min_coarse_agreement = 0.2;
  // Doing less work: a peak within `merge_peaks_within` x diameter of a stronger one is
  // verified with it (one pose search and one set of turns for both); off by default, as it
  // lost detections on the real-like set (docs/detector.md). A later explaining-away pass's
  // peak within `reuse_search_within` x diameter of one searched before takes its poses.
  // 0: off.
  double merge_peaks_within = 0.0;
  double reuse_search_within = 0.05;
  std::string validate() const;
};

// Stage 4b, beyond the paper, with the verification: the chosen candidate's turns about the
// object's near-symmetries join the candidates.
struct TurnOptions {
  // For an object that is nearly a surface of revolution (lchf/near_symmetry.h) the chosen
  // candidate turned about that axis in `axis_turns` even steps: votes and pose search get a
  // cup's place and tilt right far more often than its turn, which only the handle shows.
  // 0 or 1: off.
  int axis_turns = 36;
  // Likewise its quarter, half and three-quarter turns about the model's principal axes (a
  // carton's square section).
  bool quarter_turns = true;
  // ... and only at a peak where some candidate's depth agreement (the part of its
  // verification score that bounds it) reaches this: turning a pose moves its appearance,
  // hardly its depth, and below this the appearance would have to be near perfect to reach
  // min_verification.
  double turn_min_depth_agreement = 0.6;
  std::string validate() const;
};

// Stage 5, beyond the paper: rendering the candidates against the frame and choosing among
// them (lchf/candidate_verification.h).
struct VerificationOptions {
  // With the object's mesh, the best `verify_rotations` rotation modes of each hypothesis are
  // rendered and the one that explains the image best (depth agreement x appearance x colour)
  // is kept; the score is multiplied by that verification score. Votes alone cannot tell a
  // cup's handle side when most patches see its body. 0: the paper's single rotation mode, no
  // rendering (and none of the stages that need it).
  int verify_rotations = 5;
  // With the pose search, of each peak's rotation modes and their half turns only the best
  // `vote_candidates_rendered` by the search's point score (no render) are rendered. 0: all.
  // 2 (was 4): the same valid detections on every set measured, fewer renders (docs/detector.md).
  int vote_candidates_rendered = 2;
  // A final hypothesis is valid when its verification score reaches min_verification and its
  // vote score reaches min_vote_score (the votes then only need to say "something is here").
  double min_verification = 0.5;
  double min_vote_score = 0.005;
  // Silhouette scoring: the score of a verified hypothesis is multiplied by its silhouette
  // contrast (the share of the measured pixels just outside its rendered silhouette that lie
  // behind it) and by the share of its rendered pixels the depth confirms (lchf/verification.h),
  // and a valid one needs a contrast of at least min_silhouette_contrast. Real clutter holds
  // many places where a mesh fits the depth and the colours well enough; there the silhouette
  // continues into the surroundings.
  bool silhouette_scoring = true;
  double min_silhouette_contrast = 0.3;
  double verify_tolerance_mm = 15.0;
  // The renders use a copy of the mesh whose vertices are clustered in cells of this fraction
  // of the diameter (model/mesh_decimation.h; 0: the mesh itself), when it has more than 5,000.
  // Scanned meshes have tens of thousands of triangles, most below a pixel; the copy's renders
  // agree with the full mesh's within a few millimetres
  // (tests/core/model/mesh_decimation_test.cpp).
  double render_cell = 0.04;
  std::string validate() const;
};

// Stage 6, beyond the paper, with the verification: explaining away, the outer loop around
// stages 3-5. After the peaks are verified, the patches on pixels the valid hypotheses explain
// stop voting and the peaks of the remaining votes are verified too; a new valid hypothesis is
// kept when at most `explained_overlap` of the pixels it explains were explained already. In a
// pile, the peaks of instances side by side lie closer than the suppression disc and the
// stronger hid the other.
struct ExplainAwayOptions {
  int explain_away_passes = 1;
  double explained_overlap = 0.5;
  std::string validate() const;
};

struct DetectorOptions {
  DescentOptions descent;
  LatentClassOptions latent;
  LocalisationOptions localisation;
  PoseSearchStageOptions search;
  TurnOptions turns;
  VerificationOptions verification;
  ExplainAwayOptions explain_away;
  // Optional refinement: ICP (PCL) of the final hypotheses on the scene points of their
  // occlusion-aware masks only. Needs the mesh too.
  bool icp_refine = false;
  bool keep_trace = true;
  uint64_t seed = 1;
  // "" or the first member out of its limits, as "<stage>.<member>: must be <limits> (got
  // <value>)" (lchf/detector_option_table.h).
  std::string validate() const;
};

struct Hypothesis {
  int obj_id = 0;
  Rigid3d cam_from_model;
  Eigen::Vector3d centre_in_cam = Eigen::Vector3d::Zero();
  double score = 0.0;
  double vote_score = 0.0;       // the vote mass part of the score (the paper's score)
  double depth_agreement = 1.0;  // verification score in [0, 1] (1 without verification)
  double silhouette_contrast = -1.0;  // with silhouette scoring (-1: not judged)
  double explained_share = 0.0;       // with silhouette scoring: rendered pixels the depth confirms
  bool valid = false;
  int first_iteration = 0;  // the iteration in which a hypothesis here was first found
  cv::Mat consensus_mask;   // CV_8U: cells of the foreground patches that voted for it
  cv::Mat segmentation;     // CV_8U: M = B(theta) n Z, the occlusion-aware mask (final only)
  double icp_rmse_mm = -1.0;  // when refined
};

struct IterationTrace {
  int iteration = 0;
  std::vector<int> trees;           // which trees voted
  cv::Mat vote_map;                 // CV_32F, image size: smoothed 2D vote mass
  cv::Mat foreground_probability;   // CV_32F, image size: mean leaf p_fg of each patch's cell,
                                    // as this iteration voted with it (before its update)
  std::vector<Hypothesis> hypotheses;
};

// Where the time of one detection went, in seconds (the bench prints it; the inspector shows it).
struct StageSeconds {
  double descent = 0.0;       // sampling the patches and passing them down every tree, once
  double voting = 0.0;        // the votes of every leaf reached, once; per round their weights, the 2D vote map
  double localisation = 0.0;  // all rounds: peaks, 3D mean shift, rotation modes (without verification)
  double verification = 0.0;  // final round: the pose search, rendering and scoring the candidates
  double labelling = 0.0;     // all rounds: Eq. 8 labels, Eq. 9 updates, the trace's maps
  double refinement = 0.0;    // final round: segmentation and ICP
};

// What the verification did in one detection: counts that do not depend on the machine, so
// the savings of the speed work can be shown exactly (the bench prints them beside the times).
struct VerificationWork {
  long pose_searches = 0;   // peak centres searched (lchf/pose_search.h)
  long depth_renders = 0;   // candidates rendered for their depth agreement (the bound)
  long scored_renders = 0;  // of those, rendered again for the whole score (appearance, colour)
};

struct DetectionResult {
  std::vector<Hypothesis> hypotheses;  // final, sorted by score (valid and not)
  std::vector<IterationTrace> trace;   // iterations 0..K (K = the final vote), when kept
  int patches = 0;
  double seconds = 0.0;
  StageSeconds stages;
  VerificationWork work;
};

// Eq. 9 for one tree: each leaf reached by at least one patch gets the fraction of those
// patches labelled foreground (blended with the old value by `rate`, see
// DetectorOptions::latent.foreground_update_rate); leaves no patch reached keep their p_fg.
// `leaf_of_patch[i]` is the leaf patch i reached, `foreground[i]` its label.
void updateLeafForegroundProbabilities(const std::vector<int>& leaf_of_patch, const std::vector<uint8_t>& foreground,
                                       std::vector<float>* p_fg, double rate = 1.0);

// `image` holds the frame's modalities (computeModalities with the forest's options) and depth.
// `model` (optional) enables the rotation verification of DetectorOptions::verification.verify_rotations.
// Prepares the object for each call (lchf/detector_model.h); to detect in many frames, prepare
// it once and call the DetectorModel overload.
// `progress` (optional) is told of each round and can cancel between rounds (throws Cancelled).
DetectionResult detect(const Forest& forest, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, const ObjectModel* model = nullptr, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
