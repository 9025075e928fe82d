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

// Passes another sink's cancellation through and drops its reports: for inner work whose
// progress would overwrite the outer loop's bar (one frame's objects inside `lchf detect`).
class CancellationOf : public ProgressSink {
 public:
  explicit CancellationOf(const ProgressSink* outer) : outer_(outer) {}
  void report(const std::string&, long, long) override {}
  bool cancelled() const override { return outer_ != nullptr && outer_->cancelled(); }

 private:
  const ProgressSink* outer_;
};

}  // namespace lchf::cli
