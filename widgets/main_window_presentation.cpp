// The main window's presentation: full-screen playback and video export of the scene with its
// detections, over the one frame job (dataset/frame_job.h), detecting the frames not yet cached.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QStatusBar>

#include "background_task.h"
#include "dataset/frame_job.h"
#include "detection_model.h"
#include "detector_form.h"
#include "lchf/detect_frame.h"
#include "main_window.h"
#include "present/presentation_frame.h"
#include "present/sequence_writer.h"
#include "presentation_window.h"

namespace lchf::widgets {

PresentationWindow* MainWindow::presentation() const { return presentation_.data(); }

PresentationOptions MainWindow::presentationOptions() const {
  PresentationOptions o;
  o.layout = parseLayout(present_layout_->currentData().toString().toStdString());
  return o;
}

// The frames of the current scene with their detections, taken from the cache or computed,
// for the presentation and its export. A snapshot: it runs on the worker thread.
struct MainWindow::SceneJob {
  std::shared_ptr<Dataset> dataset;
  int scene_id = 0;
  std::vector<int> im_ids;
  std::map<std::pair<int, int>, std::shared_ptr<const detector::FrameDetection>> cached;
  std::vector<std::shared_ptr<const detector::Forest>> forests;
  detector::ModelLookup models;
  detector::DetectorOptions options;
  QPointer<DetectionModel> model;  // where new detections go (if it is still of `generation`)
  int generation = 0;
  std::shared_ptr<const std::vector<detector::DetectorModel>> prepared;  // null: prepared on the first frame to detect

  // Calls use(frame, detection) for every frame with depth; new detections go to the window's
  // cache too. A frame that cannot be read is skipped (the summary lists it); Cancel throws.
  template <typename Use>
  FrameJobSummary forEachFrame(ProgressSink* sink, Use&& use) const {
    std::vector<FrameRef> frames;
    for (int im_id : im_ids) frames.push_back({scene_id, im_id});
    std::shared_ptr<const std::vector<detector::DetectorModel>> objects;  // on the first frame not in the cache
    const FrameJobSummary summary =
        runFrameJob(*dataset, frames, {.label = "frames", .keep_going = true}, sink, [&](const Frame& frame, ProgressSink* inner) {
          const auto it = cached.find({scene_id, frame.im_id});
          std::shared_ptr<const detector::FrameDetection> detection = it != cached.end() ? it->second : nullptr;
          if (!detection) {
            if (!objects) {
              objects = prepared ? prepared
                                 : std::make_shared<const std::vector<detector::DetectorModel>>(
                                       detector::prepareDetectorModels(forests, models, options));
            }
            detection = std::make_shared<const detector::FrameDetection>(detector::detectInFrame(*objects, frame, options, inner));
            QMetaObject::invokeMethod(model, [m = model, scene = scene_id, im = frame.im_id, detection, g = generation] {
              if (m) m->store(g, scene, im, detection);
            }, Qt::QueuedConnection);
          }
          use(frame, detection);
        });
    throwUnlessComplete(summary);
    return summary;
  }
};

std::optional<MainWindow::SceneJob> MainWindow::sceneJob(const QString& purpose) {
  if (!dataset_ || image_ids_.empty() || detection_model_->forests().empty()) {
    showError(purpose + " needs a dataset and at least one forest");
    return std::nullopt;
  }
  return SceneJob{dataset_,       scene_id_,         image_ids_,
                  detection_model_->detections(), votingForests(), modelLookup(), detector_form_->options(),
                  detection_model_, detection_model_->generation(), detection_model_->prepared()};
}

bool MainWindow::startPresentation() {
  const auto job = sceneJob("Presentation");
  if (!job) return false;
  auto items = std::make_shared<std::vector<PresentationItem>>();
  auto skipped = std::make_shared<std::vector<std::string>>();
  return startTask("Preparing presentation", [job = *job, items, skipped](ProgressSink* sink) {
    *skipped = job.forEachFrame(sink, [&](Frame frame, std::shared_ptr<const detector::FrameDetection> detection) {
      items->push_back({std::move(frame), std::move(detection)});
    }).skipped;
  }, [this, items, skipped, models = job->models, ids = job->dataset->objectIds()] {
    showSkippedFrames(*skipped);
    if (presentation_) presentation_->close();
    presentation_ = new PresentationWindow(std::move(*items), models, ids, presentationOptions(), present_fps_->value());
    presentation_->showFullScreen();
    presentation_->setPlaying(true);
  });
}

bool MainWindow::exportPresentation(const QString& path) {
  const auto job = sceneJob("Export");
  if (!job) return false;
  const auto ids = dataset_->objectIds();
  const PresentationOptions look = presentationOptions();
  const double fps = present_fps_->value();
  const std::string out = path.toStdString();
  auto skipped = std::make_shared<std::vector<std::string>>();
  return startTask("Exporting " + QFileInfo(path).fileName(), [job = *job, ids, look, fps, out, skipped](ProgressSink* sink) {
    SequenceWriter writer(out, fps);  // removes its temporary unless finished
    *skipped = job.forEachFrame(sink, [&](const Frame& frame, const std::shared_ptr<const detector::FrameDetection>& detection) {
      writer.write(composePresentationFrame(frame, *detection, job.models, ids, look));
    }).skipped;
    writer.finish();
  }, [this, path, skipped] {
    statusBar()->showMessage("Wrote " + path);
    showSkippedFrames(*skipped);
  });
}

void MainWindow::showSkippedFrames(const std::vector<std::string>& skipped) {
  if (skipped.empty()) return;
  QString all;
  for (const std::string& why : skipped) all += (all.isEmpty() ? "" : "\n") + QString::fromStdString(why);
  statusBar()->showMessage(QString("%1 frame(s) left out (%2%3)")
                               .arg(skipped.size())
                               .arg(QString::fromStdString(skipped.front()))
                               .arg(skipped.size() > 1 ? "; more in the tooltip" : ""));
  statusBar()->setToolTip(all);
}

}  // namespace lchf::widgets
