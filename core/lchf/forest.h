#pragma once
// The Latent-Class Hough Forest (LCHF Sec. 3.1): randomised binary trees whose split nodes hold
// a template patch T and a threshold tau (Eq. 1 with the similarity of Eq. 5), and whose leaves
// hold the indices of their training patches, the modes of their votes (mean shift) and the
// latent class distribution, which starts at p_fg = 1 and is changed only at inference.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "lchf/leaf_colour.h"
#include "lchf/patch.h"
#include "lchf/training_data.h"
#include "util/progress.h"

namespace lchf::detector {

struct VoteMode {
  Eigen::Vector3f offset_in_ray;       // to the object centre, mm
  Eigen::Quaternionf rotation_in_ray;  // ray_from_model
  float weight = 0.0f;                 // fraction of the leaf's patches in this mode
};

struct Leaf {
  std::vector<uint32_t> patch_indices;  // training patches that reached the leaf
  std::vector<VoteMode> modes;
  // Beyond the paper: the chromaticities of the leaf's patches' centres (lchf/leaf_colour.h;
  // all zero when not learnt), and the leaf's foreground probability before any test image,
  // learnt from generic background frames (lchf/background_prior.h): for a test patch whose
  // centre's chromaticity is among the leaf's, and for one whose is not. Both 1 when no
  // background was seen: the paper's initial p_fg, no colour check.
  ChromaCells chroma_cells = {};
  float background_prior = 1.0f;
  float colour_mismatch_prior = 1.0f;
};

struct Node {
  int left = -1, right = -1;  // children; -1 at leaves
  int leaf = -1;              // index into Tree::leaves at leaves
  float tau = 0.0f;           // S(X, T) > tau goes right (Eq. 1)
  PatchTemplate templ;        // T
  bool isLeaf() const { return leaf >= 0; }
};

struct Tree {
  std::vector<Node> nodes;  // nodes[0] is the root
  std::vector<Leaf> leaves;
  // A patch's descent: PackedTree::leafOf (lchf/packed_tree.h).
};

struct ForestOptions {
  int trees = 10;                 // the paper's default
  int max_depth = 15;             // 2^15 leaves at most: deeper gives leaves of a few patches
  int min_samples = 20;           // a node with fewer patches becomes a leaf
  int candidate_templates = 30;   // random templates tried per node
  int thresholds_per_template = 8;  // tau values tried per template, from the observed range
  double tree_subset_fraction = 0.6;  // each tree trains on this random fraction of the patches
  double mean_shift_bandwidth_mm = 12.0;  // leaf vote modes
  int max_modes_per_leaf = 3;
  uint64_t seed = 1;
  int threads = 0;                // 0: all cores
  std::string validate() const;
};

struct Forest {
  int obj_id = 0;
  double diameter_mm = 0.0;
  Eigen::Vector3f centre_in_model = Eigen::Vector3f::Zero();  // the voted point, model frame
  Eigen::Vector3f bbox_min = Eigen::Vector3f::Zero(), bbox_size = Eigen::Vector3f::Zero();
  double patch_fraction = 2.0 / 3.0;
  PatchOptions patch;
  ModalityOptions modalities;
  ForestOptions options;
  TrainingDataOptions training;
  std::vector<Tree> trees;
  long training_patches = 0;
  int background_frames = 0;  // frames the leaves' background priors were learnt from (0: none)
};

// Information gain of a split, from the regression term only (no negatives exist at training
// time). Offsets and rotations are never mixed in one distance: each node picks one measure at
// random, offset variance (mm^2) or rotation spread (1 - |<q, mean q>|^2), as Hough forests
// alternate their two terms.
enum class GainMeasure { kOffset, kRotation };
double splitGain(const std::vector<const TrainingPatch*>& left, const std::vector<const TrainingPatch*>& right,
                 GainMeasure measure);

// Mean shift with a Gaussian kernel over 3D points; returns modes sorted by support, with the
// indices of the points that converged to each.
struct Mode3 {
  Eigen::Vector3f centre;
  std::vector<int> members;
};
std::vector<Mode3> meanShiftModes(const std::vector<Eigen::Vector3f>& points, double bandwidth, int max_modes);

Forest trainForest(const ObjectModel& model, int obj_id, const TrainingData& data, const ForestOptions& options,
                   const PatchOptions& patch_options, double patch_fraction, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
