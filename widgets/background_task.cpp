#include "background_task.h"

#include <stdexcept>

#include <QElapsedTimer>
#include <QMetaObject>
#include <QPointer>
#include <mutex>

namespace lchf::widgets {

// Forwards reports to the GUI thread, at most every 50 ms (and always the last step), so a
// fast inner loop cannot flood the event queue.
class BackgroundTask::Sink : public ProgressSink {
 public:
  Sink(BackgroundTask* task, std::shared_ptr<std::atomic<bool>> flag) : task_(task), flag_(std::move(flag)) {
    timer_.start();
  }
  void report(const std::string& stage, long done, long total) override {
    {
      std::lock_guard lock(mutex_);
      if (done < total && timer_.elapsed() < 50) return;
      timer_.restart();
    }
    QPointer<BackgroundTask> task = task_;
    const QString s = QString::fromStdString(stage);
    QMetaObject::invokeMethod(task_, [task, s, done, total] {
      if (task) emit task->progress(s, done, total);
    }, Qt::QueuedConnection);
  }
  bool cancelled() const override { return flag_->load(); }

 private:
  BackgroundTask* task_;
  std::shared_ptr<std::atomic<bool>> flag_;
  std::mutex mutex_;
  QElapsedTimer timer_;
};

BackgroundTask::BackgroundTask(QObject* parent) : QObject(parent) {}

BackgroundTask::~BackgroundTask() {
  cancel();
  wait();
  delete thread_;
}

bool BackgroundTask::start(const QString& name, Work work, std::function<void()> done) {
  if (thread_ != nullptr) return false;
  name_ = name;
  done_ = std::move(done);
  cancel_flag_ = std::make_shared<std::atomic<bool>>(false);
  auto sink = std::make_shared<Sink>(this, cancel_flag_);
  QPointer<BackgroundTask> self = this;
  thread_ = QThread::create([self, sink, work = std::move(work)] {
    bool ok = false, cancelled = false;
    QString error;
    try {
      work(sink.get());
      ok = true;
    } catch (const Cancelled&) {
      cancelled = true;
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    } catch (...) {
      error = "unknown error";
    }
    if (self) {
      QMetaObject::invokeMethod(self, [self, ok, cancelled, error] {
        if (self) self->onWorkerDone(ok, cancelled, error);
      }, Qt::QueuedConnection);
    }
  });
  thread_->start(QThread::LowPriority);  // the window's thread comes first
  return true;
}

void BackgroundTask::cancel() {
  if (cancel_flag_) cancel_flag_->store(true);
}

void BackgroundTask::wait() {
  if (thread_ == nullptr) return;
  thread_->wait();
}

void BackgroundTask::onWorkerDone(bool ok, bool cancelled, const QString& error) {
  if (thread_ != nullptr) {
    thread_->wait();
    delete thread_;
    thread_ = nullptr;
  }
  std::function<void()> done = std::move(done_);
  done_ = {};
  if (ok && done) {
    try {
      done();
    } catch (const std::exception& e) {
      emit finished(false, false, QString::fromStdString(e.what()));
      return;
    }
  }
  emit finished(ok, cancelled, error);
}

void throwUnlessComplete(const FrameJobSummary& summary) {
  if (summary.cancelled) throw Cancelled{};
  if (!summary.stopped.empty()) throw std::runtime_error(summary.stopped);
}

}  // namespace lchf::widgets
