#pragma once
// Every forest on one frame: the modalities computed once per distinct modality setting (the
// common case is one setting for all forests), each forest's detection with its object's mesh
// for verification. The one path `lchf detect`, the studio's inspector and the presentation
// mode take.
#include <functional>
#include <memory>
#include <vector>

#include "dataset/dataset.h"
#include "lchf/detector.h"
#include "lchf/detector_model.h"

namespace lchf::detector {

struct ObjectDetection {
  int obj_id = 0;
  DetectionResult result;
};

struct FrameDetection {
  std::vector<ObjectDetection> objects;  // one per forest, in the forests' order
  double seconds = 0.0;                  // the whole frame, all objects (the BOP time column)
};

// Returns the mesh of an object, or nullptr when it is unknown (then no verification). Called
// from several threads at once (prepareDetectorModels prepares the objects in parallel).
using ModelLookup = std::function<std::shared_ptr<const ObjectModel>(int obj_id)>;

// Each forest with its object's mesh (from `models`; none: no verification), prepared for
// `options` once: what a run over many frames passes to detectInFrame.
std::vector<DetectorModel> prepareDetectorModels(const std::vector<std::shared_ptr<const Forest>>& forests,
                                                 const ModelLookup& models, const DetectorOptions& options);

// `frame` must have depth (std::invalid_argument otherwise). Checks `progress` between objects.
FrameDetection detectInFrame(const std::vector<DetectorModel>& objects, const Frame& frame, const DetectorOptions& options,
                             ProgressSink* progress = nullptr);

// The same, preparing the objects for this one frame.
FrameDetection detectInFrame(const std::vector<std::shared_ptr<const Forest>>& forests, const Frame& frame,
                             const DetectorOptions& options, const ModelLookup& models,
                             ProgressSink* progress = nullptr);

bool sameModalities(const ModalityOptions& a, const ModalityOptions& b);

}  // namespace lchf::detector
