#include "dataset/frame_job.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "util/error.h"

namespace lchf {

std::vector<FrameRef> selectFrames(const Dataset& dataset, const FrameSelection& selection) {
  if (selection.frame_step < 1) throw std::invalid_argument("frame step must be 1 or more");
  if (selection.max_frames < 0) throw std::invalid_argument("frame count must be 0 (all) or more");
  if (selection.shard_count < 1 || selection.shard_index < 1 || selection.shard_index > selection.shard_count)
    throw std::invalid_argument("shard must be K/N with 1 <= K <= N");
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
  if (selection.shard_count == 1) return frames;
  std::vector<FrameRef> shard;
  for (size_t i = static_cast<size_t>(selection.shard_index - 1); i < frames.size(); i += static_cast<size_t>(selection.shard_count))
    shard.push_back(frames[i]);
  return shard;
}

std::string parseShard(const std::string& text, FrameSelection* selection) {
  long k = 0, n = 0;
  if (text == "slurm") {
    auto number = [](const char* name, long* out) {
      const char* value = std::getenv(name);
      if (value == nullptr || *value == '\0') return false;
      char* end = nullptr;
      *out = std::strtol(value, &end, 10);
      return *end == '\0';
    };
    long id = 0, min = 0;
    if (!number("SLURM_ARRAY_TASK_ID", &id) || !number("SLURM_ARRAY_TASK_COUNT", &n))
      return "--shard slurm needs SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (run it as a task of a job array)";
    if (!number("SLURM_ARRAY_TASK_MIN", &min)) min = 0;
    k = id - min + 1;
  } else {
    const size_t slash = text.find('/');
    char* end = nullptr;
    if (slash == std::string::npos) return "--shard must be K/N (e.g. 2/5) or slurm, not '" + text + "'";
    const std::string ks = text.substr(0, slash), ns = text.substr(slash + 1);
    k = std::strtol(ks.c_str(), &end, 10);
    if (ks.empty() || *end != '\0') return "--shard must be K/N (e.g. 2/5) or slurm, not '" + text + "'";
    n = std::strtol(ns.c_str(), &end, 10);
    if (ns.empty() || *end != '\0') return "--shard must be K/N (e.g. 2/5) or slurm, not '" + text + "'";
  }
  if (n < 1 || n > 1000000 || k < 1 || k > n)
    return "--shard K/N needs 1 <= K <= N <= 1000000 (got " + std::to_string(k) + "/" + std::to_string(n) + ")";
  selection->shard_index = static_cast<int>(k);
  selection->shard_count = static_cast<int>(n);
  return "";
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
        summary.skipped_frames.push_back(ref);
        continue;
      }
      if (options.needs_depth && !frame.hasDepth()) {
        summary.skipped.push_back(where(ref) + ": no depth image");
        summary.skipped_frames.push_back(ref);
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
