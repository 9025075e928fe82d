#pragma once
// What the detector needs of one object beyond the frame, prepared once per object and options
// and passed in, so that nothing per object lives in process-wide caches: the forest, the mesh
// its verification compares with, the mesh the verification renders (the mesh or its clustered
// copy), the pose-search table and the candidate turns (about the revolution axis, the
// principal quarter turns). The slow parts (the table, the axis) come from the disk cache beside
// the pose-search tables (lchf/pose_search_cache.h) or are built and saved there.
#include <memory>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "lchf/detector.h"
#include "lchf/forest.h"
#include "lchf/pose_search.h"
#include "model/object_model.h"

namespace lchf::detector {

struct DetectorModel {
  std::shared_ptr<const Forest> forest;  // the caller's, or its copy with DetectorOptions::descent.trees trees
  std::shared_ptr<const ObjectModel> mesh;         // null: no verification
  // With verification: a copy of `mesh`, or its clustered copy (DetectorOptions::verification.render_cell), with
  // its winding measured (ObjectModel::winding: the renders skip its back faces where that is right).
  std::shared_ptr<const ObjectModel> render_mesh;
  std::shared_ptr<const PoseSearchTable> search_table;  // with verification and DetectorOptions::search.pose_search
  std::vector<Rigid3d> candidate_turns;  // model_from_model: DetectorOptions::turns.axis_turns, quarter_turns

  // What it was prepared for: the options that shape it.
  size_t forest_trees = 0;  // the caller's forest's
  int trees = 0;            // of them kept (DescentOptions::trees; 0: every tree)
  bool verification = false;
  bool pose_search = false;
  double render_cell = 0.0;
  int axis_turns = 0;
  bool quarter_turns = false;

  // "" when detect() may run it with `options`; else what differs (prepare it again).
  std::string mismatch(const DetectorOptions& options) const;
};

// Prepares `forest`'s object for detection with `options`; `mesh` may be null (no
// verification then, whatever the options say). Throws std::invalid_argument for a null forest
// or options that do not validate.
DetectorModel prepareDetectorModel(std::shared_ptr<const Forest> forest, std::shared_ptr<const ObjectModel> mesh,
                                   const DetectorOptions& options);

// detect() (lchf/detector.h) with the object prepared: throws std::invalid_argument when
// `model` was prepared for options that shape it differently (DetectorModel::mismatch).
DetectionResult detect(const DetectorModel& model, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, ProgressSink* progress = nullptr);

}  // namespace lchf::detector
