#pragma once
// Inference (LCHF Sec. 3.2, Algorithm 1): patches sampled on pixels with depth go down the
// forest once (their leaves are cached); then, per iteration, a subset of trees votes
// (weighted by the leaves' p_fg, Eq. 6-7), hypotheses are localised in three stages (2D vote
// peaks, mean shift in 3D translation, rotation mode given the translation), the consensus
// patches of valid hypotheses are back-projected to label pixels foreground or background
// (Eq. 8), and each leaf's p_fg becomes the fraction of foreground patches reaching it (Eq. 9).
// The iterations' state is returned as a trace for the studio's inspector.
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "lchf/forest.h"
#include "lchf/modalities.h"
#include "model/object_model.h"
#include "util/progress.h"

namespace lchf::detector {

// The defaults are the `accurate` preset (lchf/detector_presets.h): the best configuration
// measured on real-like data (LINEMOD meshes on real RGB-D backgrounds at any rotation,
// docs/results/real-like); `paper` names the paper's own pipeline.
struct DetectorOptions {
  int stride_px = 6;          // patch centres every n pixels (with valid depth)
  // Latent-class iterations before the final vote (0 to 20). 0 by default: with the in-plane
  // search, 10 iterations and 10 peaks gave mean F1 0.694 on the real-like set against 0.721
  // without iterations and 20 peaks; on our own sets 10 iterations moved it by +0.017 (bin
  // picking) and -0.008 (household) at 1.2-1.5 times the time (docs/results).
  int iterations = 0;
  // N: vote peaks kept per object. 20: with the in-plane search a peak's copies in
  // neighbouring turns share the budget.
  int max_hypotheses = 20;
  // A hypothesis is valid when its score reaches this. The score is the vote mass supporting the
  // pose divided by the number of patches the object's silhouette would hold at that distance
  // (so it does not depend on distance or stride); about the fraction of the object's patches
  // that agree on the pose.
  double min_score = 0.04;
  double vote_sigma_px = 2.0;             // smoothing of the 2D vote map
  double translation_bandwidth = 0.08;    // mean shift bandwidth, x diameter
  double rotation_bandwidth_deg = 20.0;   // rotation mode kernel
  double foreground_radius = 1.0;         // consensus pixels within this x diameter of the centre (Eq. 8)
  // Trees voting per iteration: 0 splits the forest into two halves that alternate and update
  // each other (co-training); k > 0 draws k trees at random (bagging).
  int trees_per_iteration = 0;
  // Beyond the paper: Eq. 9 damped, p_fg <- (1 - rate) p_fg + rate x (foreground fraction).
  // 1 is the paper's update. The full update lets one round's labels decide a leaf: leaves
  // reached by a true instance's patches and by many clutter patches drop, the instance loses
  // its votes, is not valid next round and drops further (the inspector shows it: the true
  // joystick found at iteration 0 was gone by iteration 10). Measured on a generated joystick
  // set (18 instances): F1 0.24 without iterations, 0.33 with 10 at rate 1, 0.50 at rate 0.5,
  // 0.44 at 0.25; on a second set 0.33 / 0.35 / 0.35. With the verification, the axis and
  // quarter turns (8 in-plane turns, 20 peaks, 10 iterations), mean F1 at 0.5 / 0.25 / without
  // iterations: bin-picking benchmark 0.604 / 0.653 / 0.640, bin-picking tuning set 0.539 /
  // 0.616 / 0.611, household 0.658 / 0.666 / 0.671: 0.25.
  double foreground_update_rate = 0.25;
  // Beyond the paper: in-plane rotation search. The forest is trained from views with one
  // camera roll, so an object turned about the viewing ray (lying in a bin, or on its side on
  // a table at any yaw) matches no template. With n > 1 every patch also goes down the forest
  // with the templates turned by 360/n degrees (n = 2, 4 or 8: 8 x 45 degrees is exact for the
  // quantised labels) and votes with the vote turned alike; the leaves' p_fg are shared. Costs
  // n times the descent and the votes. 1: the paper's detector. 8 by default: objects lying at
  // any rotation on real backgrounds were found at mean F1 0.70 with it, 0.50 without.
  int in_plane_search = 8;
  bool keep_trace = true;
  // Beyond the paper: the leaves start from the forest's background priors instead of p_fg = 1,
  // and a patch whose centre's colour none of its leaf's training patches had votes with the
  // leaf's colour-mismatch prior instead (both learnt at training from generic background
  // frames, lchf/background_prior.h). No effect on a forest trained without them.
  bool background_prior = true;
  // Beyond the paper: when the object's mesh is given to detect(), the best `verify_rotations`
  // rotation modes of each hypothesis are rendered and the one that explains the image best
  // (depth agreement x LINEMOD appearance response) is kept; the score is then multiplied by
  // that verification score. Votes alone cannot tell a cup's handle side when most patches
  // see its body. 0: the paper's single rotation mode, no rendering.
  int verify_rotations = 5;
  // Beyond the paper, with the verification: the poses of the best `pose_search` views and
  // turns found by a search of the depth around each peak (lchf/pose_search.h) join the
  // rotation modes as candidates. For piles, where the rotation votes are too few or too
  // spread. 0: the vote modes only.
  int pose_search = 4;
  // Beyond the paper, with the verification: for an object that is nearly a surface of
  // revolution (a cup: lathe body and handle; lchf/near_symmetry.h), the chosen candidate of
  // each peak turned about that axis in `axis_turns` even steps joins the candidates, and the
  // choice is made again. The votes and the pose search get a cup's place and tilt right far
  // more often than its turn, which only the handle shows. 0 or 1: off; no effect on other
  // objects.
  int axis_turns = 36;
  // Beyond the paper, with the verification: likewise the chosen candidate's quarter, half and
  // three-quarter turns about the model's principal axes (a carton's square section repeats
  // under a quarter turn about its long axis: its misses were such turns, centre within 7 mm).
  bool quarter_turns = true;
  // Beyond the paper, with the verification: explaining away. After the peaks are verified,
  // the patches on pixels the valid hypotheses explain (rendered, measured depth within the
  // tolerance) stop voting, the peaks of the remaining votes are verified too, and a new valid
  // hypothesis is kept when at most `explained_overlap` of the pixels it explains were
  // explained already; `explain_away_passes` such passes at most (0: off). In a pile the
  // peaks of instances side by side lie closer than the suppression disc and the stronger hid
  // the other.
  int explain_away_passes = 1;
  double explained_overlap = 0.5;
  // With verification, a final hypothesis is valid when its verification score reaches
  // min_verification and its vote score reaches min_vote_score (the votes then only need to
  // say "something is here"; measured: true poses verify at 0.66-0.85, false peaks at
  // 0.13-0.42).
  double min_verification = 0.5;
  double min_vote_score = 0.005;
  // Beyond the paper, with the verification: silhouette scoring. The score of a verified
  // hypothesis is multiplied by its silhouette contrast (the share of the measured pixels just
  // outside its rendered silhouette that lie behind it) and by the share of its rendered pixels
  // the depth confirms (lchf/verification.h, silhouetteEvidence), and a valid one needs a
  // contrast of at least min_silhouette_contrast. Real clutter (boxes, heaps, walls, other
  // objects) holds many places where a mesh fits the depth and the colours well enough; there
  // the silhouette continues into the surroundings. Chosen on a tuning set of its own (the
  // LINEMOD meshes on the real training frames 900:1-3): mean F1 0.686 -> 0.738; measured on
  // the real-like benchmark and the real clutter frames in docs/results (real-like,
  // real-frames).
  bool silhouette_scoring = true;
  double min_silhouette_contrast = 0.3;
  // Beyond the paper: verify (and search poses) in every iteration, not only the final one, so
  // the iterations' foreground labels (Eq. 8) come from verified hypotheses only. Without it a
  // peak on the bin's walls is "valid" by its votes and the iterations teach the forest that
  // walls are cartons. Measured on the bin-picking set (8 turns, 20 peaks): mean F1 0.314 ->
  // 0.385, at 5x the time (24 s per frame). Needs the mesh.
  bool verify_iterations = false;
  // Optional refinement: ICP (PCL) of the final hypotheses on the scene points of their
  // occlusion-aware masks only. Needs the mesh too.
  bool icp_refine = false;
  double verify_tolerance_mm = 15.0;
  // Beyond the paper, with the verification: the renders of the verification use a copy of the
  // mesh whose vertices are clustered in cells of this fraction of the diameter
  // (model/mesh_decimation.h; 0: the mesh itself), when it has more than 5,000. Scanned meshes have tens of thousands of
  // triangles, most below a pixel, and rasterising them was half of the accurate preset's time.
  // At 0.04 the LINEMOD meshes keep 1,700-3,200 of their 11,700-45,700 triangles, and their
  // renders agree with the full mesh's within 5 mm on 95% of the pixels or more
  // (tests/core/mesh_decimation_test.cpp).
  double render_cell = 0.04;
  uint64_t seed = 1;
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

struct DetectionResult {
  std::vector<Hypothesis> hypotheses;  // final, sorted by score (valid and not)
  std::vector<IterationTrace> trace;   // iterations 0..K (K = the final vote), when kept
  int patches = 0;
  double seconds = 0.0;
  StageSeconds stages;
};

// Eq. 9 for one tree: each leaf reached by at least one patch gets the fraction of those
// patches labelled foreground (blended with the old value by `rate`, see
// DetectorOptions::foreground_update_rate); leaves no patch reached keep their p_fg.
// `leaf_of_patch[i]` is the leaf patch i reached, `foreground[i]` its label.
void updateLeafForegroundProbabilities(const std::vector<int>& leaf_of_patch, const std::vector<uint8_t>& foreground,
                                       std::vector<float>* p_fg, double rate = 1.0);

// `image` holds the frame's modalities (computeModalities with the forest's options) and depth.
// `model` (optional) enables the rotation verification of DetectorOptions::verify_rotations.
// `progress` (optional) is told of each round and can cancel between rounds (throws Cancelled).
DetectionResult detect(const Forest& forest, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, const ObjectModel* model = nullptr, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
