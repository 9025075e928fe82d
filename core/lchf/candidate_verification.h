#pragma once
// The detector's verification stage (beyond the paper; DetectorOptions::verification.verify_rotations and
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
  std::vector<double> depth_fraction;  // the depth part of each candidate's score: a bound of it
};

// Peaks (strongest first) whose centres lie within `radius` (mm) of a stronger found one's are
// verified with it: their candidates join the stronger's, and they are no longer found. One pose
// search and one set of turns then serve both; the suppression after the verification
// (strongestApart, half a diameter) kept only one of them anyway. 0: off.
void mergeNearPeaks(double radius, const std::vector<PeakCandidates*>& peaks);

class CandidateVerifier {
 public:
  // `render_mesh` is what the verification renders (the mesh or its coarse copy);
  // `centre_in_model` the forest's model centre (a candidate's centre is where it lies).
  CandidateVerifier(const ObjectModel& render_mesh, const Modalities& image, const Intrinsics& k,
                    const ModalityOptions& modalities, double tolerance_mm, const Eigen::Vector3f& centre_in_model);

  Rigid3d poseOf(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre) const;

  // The best poses of the pose search around each found peak's centre join its candidates
  // (`search`: how many, the turns of its coarse pass, the coarse score it needs; one search per
  // centre and detection; a peak within `reuse_within` x diameter of a centre searched in an
  // earlier call takes that search's poses).
  void addSearchedPoses(const PoseSearchTable& table, const PoseSearchOptions& search, double reuse_within,
                        const std::vector<PeakCandidates*>& peaks);

  // Early rejection without rendering: of each found peak's new candidates from the votes (not
  // searched), only the best `keep` by the pose search's point score (lchf/pose_search.h,
  // poseAgreement on the table's view nearest each) stay to be rendered. The point score reads
  // about a hundred pixels where a render fills thousands. 0: all stay.
  void screenVoteCandidates(const PoseSearchTable& table, size_t keep, const std::vector<PeakCandidates*>& peaks);

  // Scores every candidate not scored yet, peak by peak (peaks in parallel), in two phases. First
  // the depth agreement of each new candidate (in parallel), an upper bound of its score, its
  // render kept. Then the new candidates from the highest bound down, the whole score (the kept
  // render shaded, not rasterised again) only for those whose bound x sqrt(explained) can still
  // beat the peak's best choice so far; the others cannot be chosen and get -1. The choice is
  // the same as with every candidate scored.
  void verify(const std::vector<PeakCandidates*>& peaks);

  // The chosen candidate of each found peak turned by each of `turns` (model_from_model) joins
  // its candidates, marked as searched; only at peaks where some candidate's depth agreement (the
  // bound of its verification score) reaches `min_depth_agreement`.
  void addTurnsOfChosen(const std::vector<Rigid3d>& turns, const std::vector<PeakCandidates*>& peaks,
                        double min_depth_agreement) const;

  // The candidate that explains the image best and most of it: verification score x
  // sqrt(pixels it explains); the first of equals. The score alone is a fraction of the
  // candidate's own pixels, so a cup turned to hide its handle scores as well as the truth,
  // which also explains the handle's pixels (the square root chose the true pose more often
  // than the score alone or the count itself: docs/detector.md, "Tried and measured").
  static size_t chosen(const PeakCandidates& p);

  // The searches and renders done so far (the memo's look-ups not counted).
  const VerificationWork& work() const { return work_; }

  // Silhouette scoring (DetectorOptions::verification.silhouette_scoring): each hypothesis' score times its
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
  VerificationWork work_;
  std::vector<std::pair<Eigen::Vector3d, CentreKey>> searched_centres_;  // in the order searched
};

}  // namespace lchf::detector::detail
