#pragma once
// A terminal progress bar for long commands; Ctrl+C cancels the work cleanly (the algorithm
// sees cancelled() and stops; nothing half-written is left because every write is atomic).
#include <atomic>
#include <chrono>
#include <mutex>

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
};

}  // namespace lchf::cli
