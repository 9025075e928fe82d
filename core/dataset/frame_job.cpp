#include "dataset/frame_job.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "util/error.h"

namespace lchf {

std::vector<FrameRef> selectFrames(const Dataset& dataset, const FrameSelection& selection) {
  if (selection.frame_step < 1) throw std::invalid_argument("frame step must be 1 or more");
  if (selection.max_frames < 0) throw std::invalid_argument("frame count must be 0 (all) or more");
  std::vector<FrameRef> frames;
  for (int scene_id : selection.scenes.empty() ? dataset.sceneIds() : selection.scenes) {
    const std::vector<int> ids = dataset.scene(scene_id)->imageIds();
    int taken = 0;
    for (size_t i = 0; i < ids.size(); i += static_cast<size_t>(selection.frame_step)) {
      const auto& wanted = selection.image_ids;
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), ids[i]) == wanted.end()) continue;
      if (selection.max_frames > 0 && taken++ >= selection.max_frames) break;
      frames.push_back({scene_id, ids[i]});
    }
  }
  return frames;
}

double FrameJobSummary::medianSeconds() const {
  if (seconds.empty()) return 0.0;
  std::vector<double> sorted = seconds;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  return sorted[sorted.size() / 2];
}

FrameJobSummary runFrameJob(const Dataset& dataset, const std::vector<FrameRef>& frames, const FrameJobOptions& options,
                            ProgressSink* progress, const std::function<void(const Frame&, ProgressSink*)>& work) {
  FrameJobSummary summary;
  summary.total = frames.size();
  const long total = static_cast<long>(frames.size());
  auto where = [](const FrameRef& f) { return "scene " + std::to_string(f.scene_id) + " image " + std::to_string(f.im_id); };
  try {
    for (size_t i = 0; i < frames.size(); ++i) {
      reportProgress(progress, options.label, static_cast<long>(i), total);
      const FrameRef& ref = frames[i];
      Frame frame;
      try {
        frame = dataset.loadFrame(ref.scene_id, ref.im_id);
      } catch (const DataError& e) {
        if (!options.keep_going) {
          summary.stopped = where(ref) + ": " + e.what();
          return summary;
        }
        summary.skipped.push_back(where(ref) + ": " + e.what());
        continue;
      }
      if (options.needs_depth && !frame.hasDepth()) {
        summary.skipped.push_back(where(ref) + ": no depth image");
        continue;
      }
      const auto start = std::chrono::steady_clock::now();
      work(frame, progress);
      summary.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      summary.done.push_back(ref);
    }
    if (progress != nullptr) progress->report(options.label, total, total);  // done: nothing left to cancel
  } catch (const Cancelled&) {
    summary.cancelled = true;
  }
  return summary;
}

}  // namespace lchf
