#include "lchf/detect_frame.h"

#include <chrono>

#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

namespace lchf::detector {

bool sameModalities(const ModalityOptions& a, const ModalityOptions& b) {
  return a.gradient_threshold == b.gradient_threshold && a.normal_step_px == b.normal_step_px &&
         a.normal_max_jump_mm == b.normal_max_jump_mm && a.spread_t == b.spread_t;
}

std::vector<DetectorModel> prepareDetectorModels(const std::vector<std::shared_ptr<const Forest>>& forests,
                                                 const ModelLookup& models, const DetectorOptions& options) {
  // The objects side by side: each loads its mesh and pose-search table, clusters the mesh and
  // checks its winding (8 LINEMOD objects: about 1 s one after another).
  std::vector<DetectorModel> prepared(forests.size());
  tbb::parallel_for(size_t(0), forests.size(), [&](size_t i) {
    prepared[i] = prepareDetectorModel(forests[i], models ? models(forests[i]->obj_id) : nullptr, options);
  });
  return prepared;
}

FrameDetection detectInFrame(const std::vector<DetectorModel>& objects, const Frame& frame, const DetectorOptions& options,
                             ProgressSink* progress) {
  if (!frame.hasDepth()) {
    throw std::invalid_argument("scene " + std::to_string(frame.scene_id) + " image " + std::to_string(frame.im_id) +
                                " has no depth image; the detector needs RGB-D");
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::pair<ModalityOptions, Modalities>> computed;
  FrameDetection out;
  for (size_t k = 0; k < objects.size(); ++k) {
    reportProgress(progress, "detecting objects", static_cast<long>(k), static_cast<long>(objects.size()));
    const Forest& forest = *objects[k].forest;
    const Modalities* modalities = nullptr;
    for (const auto& [settings, m] : computed) {
      if (sameModalities(settings, forest.modalities)) modalities = &m;
    }
    if (modalities == nullptr) {
      computed.emplace_back(forest.modalities, computeModalities(frame.colour, frame.depth_mm, frame.camera.intrinsics, forest.modalities));
      modalities = &computed.back().second;
    }
    out.objects.push_back({forest.obj_id, detect(objects[k], *modalities, frame.camera.intrinsics, options, progress)});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

FrameDetection detectInFrame(const std::vector<std::shared_ptr<const Forest>>& forests, const Frame& frame,
                             const DetectorOptions& options, const ModelLookup& models, ProgressSink* progress) {
  if (!frame.hasDepth()) return detectInFrame(std::vector<DetectorModel>{}, frame, options, progress);  // its error
  const auto start = std::chrono::steady_clock::now();
  FrameDetection out = detectInFrame(prepareDetectorModels(forests, models, options), frame, options, progress);
  // The preparation is part of this frame's time.
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace lchf::detector
