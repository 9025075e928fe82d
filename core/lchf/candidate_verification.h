#pragma once
// The detector's verification stage (beyond the paper; DetectorOptions::verify_rotations and
// what builds on it): the candidate poses of each vote peak, rendered and scored against the
// frame, and the choice among them. A peak's candidates come from its rotation modes (and their
// half turns), from the pose search around it (lchf/pose_search.h) and from the chosen pose's
// turns about the model's near-symmetries (lchf/near_symmetry.h). What was verified once in a
// detection is not rendered again (lchf/detection_memo.h).
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"
#include "lchf/detection_memo.h"
#include "lchf/detector.h"
#include "lchf/modalities.h"
#include "lchf/pose_search.h"
#include "model/object_model.h"

namespace lchf::detector::detail {

// The pose whose model centre (`centre_in_model`, model frame) lies at `centre` (camera frame).
Rigid3d poseAtCentre(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre, const Eigen::Vector3f& centre_in_model);

// One vote peak's place and the candidate poses the verification chooses from.
struct PeakCandidates {
  bool found = false;                                // the votes converged to a translation
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // the mean-shift centre (camera frame)
  struct Candidate {
    Eigen::Quaternionf rotation;  // cam_from_model
    Eigen::Vector3d centre;       // of the forest's model centre, camera frame
    bool searched = false;        // found by the pose search or a turn: the verification judged the rotation
  };
  std::vector<Candidate> candidates;
  std::vector<double> agreement;  // verification score of each candidate (-1: could not be chosen, not scored)
  std::vector<long> explained;    // and the rendered pixels the measured depth agrees with
};

class CandidateVerifier {
 public:
  // `render_mesh` is what the verification renders (the mesh or its coarse copy);
  // `centre_in_model` the forest's model centre (a candidate's centre is where it lies).
  CandidateVerifier(const ObjectModel& render_mesh, const Modalities& image, const Intrinsics& k,
                    const ModalityOptions& modalities, double tolerance_mm, const Eigen::Vector3f& centre_in_model);

  Rigid3d poseOf(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre) const;

  // The best `returned` poses of the pose search around each found peak's centre join its
  // candidates (one search per centre and detection).
  void addSearchedPoses(const PoseSearchTable& table, int returned, const std::vector<PeakCandidates*>& peaks);

  // Scores every candidate not scored yet, in two phases. First the depth agreement of each (in
  // parallel): an upper bound of its score. Then per peak (peaks in parallel), the new candidates
  // from the highest bound down, the whole score only for those whose bound x sqrt(explained)
  // can still beat the peak's best choice so far; the others cannot be chosen and get -1. The
  // choice is the same as with every candidate scored.
  void verify(const std::vector<PeakCandidates*>& peaks);

  // The chosen candidate of each found peak turned by each of `turns` (model_from_model) joins
  // its candidates, marked as searched.
  void addTurnsOfChosen(const std::vector<Rigid3d>& turns, const std::vector<PeakCandidates*>& peaks) const;

  // The candidate that explains the image best and most of it: verification score x
  // sqrt(pixels it explains); the first of equals. The score alone is a fraction of the
  // candidate's own pixels, so a cup turned to hide its handle scores as well as the truth,
  // which also explains the handle's pixels (the square root chose the true pose more often
  // than the score alone or the count itself: docs/detector.md, "Tried and measured").
  static size_t chosen(const PeakCandidates& p);

  // Silhouette scoring (DetectorOptions::silhouette_scoring): each hypothesis' score times its
  // silhouette contrast and the share of its rendered pixels the depth confirms
  // (lchf/verification.h, silhouetteEvidence); one standing out by less than `min_contrast` is
  // not valid. When the ring cannot be judged (no depth around it) the contrast counts as just
  // enough.
  void scoreSilhouettes(double min_contrast, std::vector<Hypothesis>* hypotheses) const;

 private:
  const ObjectModel& mesh_;
  const Modalities& image_;
  const Intrinsics& k_;
  const ModalityOptions& modalities_;
  double tolerance_mm_;
  Eigen::Vector3f centre_in_model_;
  std::optional<PoseSearchImage> search_image_;  // built at the first pose search
  DetectionMemo memo_;
};

}  // namespace lchf::detector::detail
