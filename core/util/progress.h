#pragma once
// Progress and cancellation for long work (training, detection over a dataset, evaluation).
// Algorithms take a nullable `ProgressSink*`; the CLI implements it with a progress bar, the
// studio with a thread-safe bridge to a progress widget. The algorithm never knows which.
#include <atomic>
#include <string>

namespace lchf {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // `done` of `total` steps of `stage` are finished. May be called from worker threads.
  virtual void report(const std::string& stage, long done, long total) = 0;
  // Polled by the algorithm between steps; true stops the work as soon as possible.
  virtual bool cancelled() const = 0;
};

// Thrown by an algorithm that stopped because its sink said cancelled().
struct Cancelled {};

// Reports if `sink` is set; throws Cancelled when the sink asks to stop.
inline void reportProgress(ProgressSink* sink, const std::string& stage, long done, long total) {
  if (sink == nullptr) return;
  sink->report(stage, done, total);
  if (sink->cancelled()) throw Cancelled{};
}

// A sink that only counts and can be cancelled programmatically (tests, scripted runs).
class CancelFlag : public ProgressSink {
 public:
  void report(const std::string&, long, long) override {}
  bool cancelled() const override { return flag_.load(); }
  void cancel() { flag_.store(true); }

 private:
  std::atomic<bool> flag_{false};
};

// Passes another sink's cancellation through and drops its reports: for inner work whose
// progress would overwrite the outer loop's bar (one frame's objects inside `lchf detect`,
// one frame's detection inside the instance proposals).
class CancellationOf : public ProgressSink {
 public:
  explicit CancellationOf(const ProgressSink* outer) : outer_(outer) {}
  void report(const std::string&, long, long) override {}
  bool cancelled() const override { return outer_ != nullptr && outer_->cancelled(); }

 private:
  const ProgressSink* outer_;
};

}  // namespace lchf
