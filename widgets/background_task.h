#pragma once
// Runs one piece of long core work (training, detection over frames, video export) on a worker
// thread, never on the GUI thread. The work gets a ProgressSink; its reports arrive on the GUI
// thread as signals (throttled), and cancel() makes the sink say cancelled() so the core stops
// by throwing Cancelled. One task at a time per BackgroundTask.
#include <QObject>
#include <QString>
#include <QThread>
#include <atomic>
#include <functional>
#include <memory>

#include "dataset/frame_job.h"
#include "util/progress.h"

namespace lchf::widgets {

class BackgroundTask : public QObject {
  Q_OBJECT
 public:
  // The work runs on the worker thread; an exception it throws becomes finished(false, ...),
  // Cancelled becomes finished(false, true, ...). `done` runs on the GUI thread after a
  // successful run (to take the result into the window).
  using Work = std::function<void(ProgressSink*)>;

  explicit BackgroundTask(QObject* parent = nullptr);
  ~BackgroundTask() override;  // cancels and waits for the worker

  // Returns false (and does nothing) while another run is going.
  bool start(const QString& name, Work work, std::function<void()> done = {});
  void cancel();
  bool isRunning() const { return thread_ != nullptr; }
  QString name() const { return name_; }
  // Blocks until the current run ends (tests, shutdown). Events are not processed meanwhile.
  void wait();

 signals:
  void progress(const QString& stage, long done, long total);
  void finished(bool ok, bool cancelled, const QString& error);

 private:
  class Sink;
  void onWorkerDone(bool ok, bool cancelled, const QString& error);

  QThread* thread_ = nullptr;
  std::shared_ptr<std::atomic<bool>> cancel_flag_;
  std::function<void()> done_;
  QString name_;
};

// For a task's work over a dataset's frames (dataset/frame_job.h): throws Cancelled when the
// job was cancelled and std::runtime_error with its reason when a bad frame stopped it, so the
// task reports "cancelled" or "failed: scene S image I: ..." (the frames done stay done).
void throwUnlessComplete(const FrameJobSummary& summary);

}  // namespace lchf::widgets
