#pragma once
// Instance proposals: the embedded detector run on the registered frames of an annotation
// project, every detection brought into the world frame, clustered per object (symmetries
// respected), one proposed instance per cluster that enough frames agree on and the measured
// depth confirms. The user then accepts (an ObjectInstance with provenance "proposed") or
// rejects each one; the proposals never become instances on their own.
#include <string>
#include <vector>

#include "annotation/fused_cloud.h"
#include "annotation/project.h"
#include "dataset/dataset.h"
#include "lchf/detector_model.h"
#include "lchf/detector.h"
#include "proposals/detection_clustering.h"
#include "util/progress.h"

namespace lchf::proposals {

struct ProposalOptions {
  // Registered frames the detector runs on, spread evenly over the sequence (0: all). Each
  // costs one detection per object; 8 views of a handheld sweep see every instance from
  // enough sides for the clusters, at a fraction of the time of all frames.
  int max_frames = 8;
  ClusterOptions cluster;
  // A cluster becomes a proposal when at least this many frames, and this share of the frames
  // that see it, agree on it: one frame's false detection does not.
  int min_support = 2;
  double min_support_fraction = 0.3;
  // ... and when its fit (below) is at least this.
  double min_fit = 0.5;
  // A rendered pixel of the proposal agrees with the measured depth within this distance (mm).
  double fit_tolerance_mm = 15.0;

  std::string validate() const;  // empty when valid; else the first rule broken, naming the field
};

// What the run did with each frame it ran on.
struct ProposalFrame {
  int im_id = 0;
  int detections = 0;    // valid detections, all objects
  double seconds = 0.0;  // the detection
  std::string failure;   // why it was skipped (no depth, unreadable); empty otherwise
};

struct ProposalRun {
  std::vector<annotation::InstanceProposal> proposals;  // most supported first
  std::vector<ProposalFrame> frames;
  int detections = 0;  // valid detections in all frames
  int clusters = 0;
  // Clusters that did not become proposals, by the first reason.
  int too_little_support = 0, poor_fit = 0, duplicates = 0, already_annotated = 0;
  double detect_seconds = 0.0, cluster_seconds = 0.0;
};

// The frames proposals run on: registered frames of the scene, up to `max_frames` (0: all)
// taken evenly from the first to the last.
std::vector<int> proposalFrames(const annotation::AnnotationProject& project, int max_frames);

// The whole run: detect (each frame with every object of `objects`, prepared for `detector`),
// cluster, judge. The project is read only (its cameras, and its instances: no proposal is made
// where an instance already is). Throws std::invalid_argument for invalid options, a forest of
// an object the dataset has no model of, or no registered frame; Cancelled when `progress`
// asks to stop.
ProposalRun proposeInstances(const Dataset& dataset, const annotation::AnnotationProject& project,
                             const std::vector<detector::DetectorModel>& objects, const detector::DetectorOptions& detector,
                             const ProposalOptions& options = {}, ProgressSink* progress = nullptr);

// The part after detection, on detections already in the world frame: `views` are the frames
// the detector ran on (a proposal's support is out of those that see it, its fit is measured in
// them). Meshes from `dataset`.
ProposalRun proposalsFromDetections(const std::vector<WorldDetection>& detections,
                                    const std::vector<annotation::RegisteredDepth>& views, const Dataset& dataset,
                                    const annotation::AnnotationProject& project, const ProposalOptions& options);

// Share of the model's rendered pixels (at `cam_from_model`) the measured depth confirms, of
// those it confirms or contradicts (measured surface farther than the model: seen through it);
// pixels where something stands in front are left out. -1 with fewer than 50 such pixels.
double depthFit(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                const Intrinsics& intrinsics, double tolerance_mm);

// Project edits. setProposals replaces the pending proposals by `proposals`.
void setProposals(annotation::AnnotationProject* project, const std::vector<annotation::InstanceProposal>& proposals);
// The proposal becomes an instance (provenance "proposed", stamped `timestamp`); returns its
// instance id, 0 when there is no such proposal.
int acceptProposal(annotation::AnnotationProject* project, int proposal_id, const std::string& timestamp);
// Every pending proposal accepted, in id order; returns how many.
int acceptAllProposals(annotation::AnnotationProject* project, const std::string& timestamp);
bool rejectProposal(annotation::AnnotationProject* project, int proposal_id);

}  // namespace lchf::proposals
