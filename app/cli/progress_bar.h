#pragma once
// A terminal progress bar for long commands (in a log, whole lines at each tenth instead); Ctrl+C cancels the work cleanly (the algorithm
// sees cancelled() and stops; nothing half-written is left because every write is atomic).
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

#include "util/progress.h"

namespace lchf::cli {

class ProgressBar : public ProgressSink {
 public:
  ProgressBar();
  ~ProgressBar() override;
  void report(const std::string& stage, long done, long total) override;
  bool cancelled() const override;

 private:
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drew_ = false;
  bool terminal_ = true;      // stderr is a terminal: redraw one line; else whole lines (see report)
  std::string logged_stage_;  // not a terminal: what the last line said
  long logged_tenth_ = -1;
};


}  // namespace lchf::cli
