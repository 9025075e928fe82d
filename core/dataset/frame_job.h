#pragma once
// One job over a dataset's frames for everything that runs per frame (lchf detect, lchf
// baseline, the studio's Detect Frames, presentation and video export, the parameter study):
// which frames, progress and cancel, what a frame that cannot be read does to the run, and a
// summary of what was done. The work on a frame is the caller's.
#include <functional>
#include <string>
#include <vector>

#include "dataset/dataset.h"
#include "util/progress.h"

namespace lchf {

struct FrameRef {
  int scene_id = 0;
  int im_id = 0;
  bool operator==(const FrameRef&) const = default;
};

struct FrameSelection {
  std::vector<int> scenes = {};     // empty: every scene of the dataset
  std::vector<int> image_ids = {};  // empty: every image of a scene
  int max_frames = 0;          // per scene (after the step and the image ids); 0: all
  int frame_step = 1;          // every n-th image of a scene
  // A split of the run (--shard K/N): of the frames selected above, in order, this run does
  // frame i when i % N == K - 1. The N shards together do exactly the unsharded run's frames,
  // each as many as the others within one.
  int shard_index = 1;  // K, 1 to N
  int shard_count = 1;  // N
};

// "K/N", or "slurm": K and N from a Slurm job array's environment (SLURM_ARRAY_TASK_ID minus
// SLURM_ARRAY_TASK_MIN, plus 1; SLURM_ARRAY_TASK_COUNT). Sets `selection`'s shard; "" or what
// is wrong with `text` (or with the environment).
std::string parseShard(const std::string& text, FrameSelection* selection);

// The selected frames, scene by scene in the order given (the dataset's when none is), images
// in id order, then this shard's of them. Throws std::invalid_argument for a step below 1, a
// negative frame count or a shard outside 1..N, and DataError for a scene the dataset does not
// have.
std::vector<FrameRef> selectFrames(const Dataset& dataset, const FrameSelection& selection);

struct FrameJobOptions {
  std::string label = "frames";  // the progress stage
  bool keep_going = false;       // a frame that cannot be read is reported and skipped, not the end
  bool needs_depth = true;       // a frame without a depth image is reported and skipped
};

struct FrameJobSummary {
  size_t total = 0;                  // frames selected
  std::vector<FrameRef> done;        // frames the work ran on, in order
  std::vector<double> seconds;       // the work's wall time on each done frame
  std::vector<std::string> skipped;  // "scene S image I: why", one per skipped frame
  std::vector<FrameRef> skipped_frames;  // the same frames
  std::string stopped;               // the error that ended the run early ("" when none did)
  bool cancelled = false;
  bool complete() const { return stopped.empty() && !cancelled; }
  double medianSeconds() const;      // of `seconds`; 0 when none
};

// Calls work(frame, progress) on each frame in order, reporting "label" i of N before each
// (0 of N at once) and N of N at the end. `progress` may cancel: between frames, or inside the
// work when it polls the sink it is given; the run then ends with `cancelled` set and what was
// done stays in the summary. A frame whose loading throws DataError is skipped (keep_going) or
// ends the run with `stopped` naming the file and the frame; never an exception for either, so
// a caller can always write the results of the frames done. Exceptions from the work other
// than Cancelled propagate.
FrameJobSummary runFrameJob(const Dataset& dataset, const std::vector<FrameRef>& frames, const FrameJobOptions& options,
                            ProgressSink* progress, const std::function<void(const Frame&, ProgressSink*)>& work);

}  // namespace lchf
