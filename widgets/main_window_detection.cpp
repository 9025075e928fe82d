// The detector side of the main window: forests (train, load), detection of frames in the
// background with a per-frame cache, the inspector, the 3D view of detections, presentation
// mode and exports. Every long step runs on task_ (a worker thread); results come back to the
// GUI thread by queued calls.
#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSlider>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabWidget>
#include <QVBoxLayout>

#include "annotation_panel.h"
#include "background_task.h"
#include "dataset/frame_job.h"
#include "detector_form.h"
#include "frame_view_3d.h"
#include "geometry/depth_cloud.h"
#include "image_view.h"
#include "inspector_view.h"
#include "lchf/forest_io.h"
#include "lchf/trace_io.h"
#include "main_window.h"
#include "present/sequence_writer.h"
#include "presentation_window.h"
#include "render/heat_map.h"
#include "render/overlay.h"
#include "train_dialog.h"
#include "detection_model.h"
#include "util/error.h"

namespace lchf::widgets {
namespace {
constexpr int kCloudStride = 2;
}  // namespace

void MainWindow::buildDetectorDock() {
  task_ = new BackgroundTask(this);
  // The Annotate tab's Propose Instances detects with what this dock has loaded and set.
  annotation_->setDetectorSource([this] {
    return AnnotationPanel::DetectorInputs{votingForests(), modelLookup(), detector_form_->options()};
  });
  auto* panel = new QWidget;
  auto* layout = new QVBoxLayout(panel);
  forest_list_ = new QListWidget;
  forest_list_->setToolTip("Forests that detect: one per object");
  forest_list_->setMaximumHeight(110);
  auto* load = new QPushButton("Load...");
  load->setToolTip("Load a forest file (.lchf) (Ctrl+L)");
  auto* train = new QPushButton("Train...");
  train->setToolTip("Train a forest for an object of the dataset (Ctrl+T)");
  auto* remove = new QPushButton("Remove");
  remove->setToolTip("Stop using the selected forest");
  auto* forest_buttons = new QHBoxLayout;
  forest_buttons->addWidget(load);
  forest_buttons->addWidget(train);
  forest_buttons->addWidget(remove);
  detector_form_ = new DetectorForm;
  auto_detect_ = new QCheckBox("Detect when the frame changes");
  auto_detect_->setToolTip("Run the detector on every frame shown that is not detected yet");
  auto* detect = new QPushButton("Detect Frame");
  detect->setToolTip("Detect in the current frame with the forests and parameters above (Ctrl+D)");
  auto* detect_all = new QPushButton("Detect Frames");
  detect_all->setToolTip("Detect in the frames from .. to of the scene, in the background (Ctrl+Shift+D)");
  range_from_ = new QSpinBox;
  range_to_ = new QSpinBox;
  range_from_->setToolTip("First frame (index in the scene) of Detect Frames");
  range_to_->setToolTip("Last frame (index in the scene) of Detect Frames");
  auto* range = new QHBoxLayout;
  range->addWidget(new QLabel("Frames"));
  range->addWidget(range_from_, 1);
  range->addWidget(new QLabel("to"));
  range->addWidget(range_to_, 1);
  auto* detect_buttons = new QHBoxLayout;
  detect_buttons->addWidget(detect);
  detect_buttons->addWidget(detect_all);
  colour_by_foreground_ = new QCheckBox("3D points coloured by p_fg");
  colour_by_foreground_->setToolTip("Colour the 3D view's points by the foreground probability of the shown iteration");
  present_layout_ = new QComboBox;
  present_layout_->addItem("Detections", "colour");
  present_layout_->addItem("Detections | foreground", "side-by-side");
  present_layout_->addItem("Foreground overlay", "overlay");
  present_layout_->setToolTip("Layout of presentation mode and of the exported video");
  present_fps_ = new QDoubleSpinBox;
  present_fps_->setRange(0.5, 60.0);
  present_fps_->setValue(5.0);
  present_fps_->setSuffix(" fps");
  present_fps_->setToolTip("Playback and video frame rate");
  auto* present = new QPushButton("Present");
  present->setToolTip("Full-screen playback of the scene with detections (F5); Space, arrows, +/-, L, F, Esc");
  auto* export_video = new QPushButton("Export Video...");
  export_video->setToolTip("Write the presentation as .avi/.mp4 or, for a folder name, a numbered PNG sequence");
  auto* present_form = new QFormLayout;
  present_form->addRow("Layout", present_layout_);
  present_form->addRow("Rate", present_fps_);
  auto* present_buttons = new QHBoxLayout;
  present_buttons->addWidget(present);
  present_buttons->addWidget(export_video);

  layout->addWidget(new QLabel("<b>Forests</b>"));
  layout->addWidget(forest_list_);
  layout->addLayout(forest_buttons);
  layout->addWidget(new QLabel("<b>Detector</b>"));
  layout->addWidget(detector_form_);
  layout->addWidget(auto_detect_);
  layout->addLayout(range);
  layout->addLayout(detect_buttons);
  layout->addWidget(colour_by_foreground_);
  layout->addWidget(new QLabel("<b>Presentation</b>"));
  layout->addLayout(present_form);
  layout->addLayout(present_buttons);
  layout->addStretch(1);
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  auto* dock = new QDockWidget("Detector");
  detector_dock_ = dock;
  dock->setObjectName("detectorDock");
  dock->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  task_label_ = new QLabel;
  task_progress_ = new QProgressBar;
  task_progress_->setMaximumWidth(220);
  task_progress_->setVisible(false);
  task_cancel_ = new QPushButton("Cancel");
  task_cancel_->setToolTip("Stop the running work (Esc)");
  task_cancel_->setVisible(false);
  statusBar()->addWidget(task_label_);
  statusBar()->addWidget(task_progress_);
  statusBar()->addWidget(task_cancel_);

  connect(load, &QPushButton::clicked, this, &MainWindow::chooseAndLoadForests);
  connect(train, &QPushButton::clicked, this, &MainWindow::showTrainDialog);
  connect(remove, &QPushButton::clicked, this, [this] {
    detection_model_->removeForest(forest_list_->currentRow());
  });
  connect(detect, &QPushButton::clicked, this, &MainWindow::detectCurrentFrame);
  connect(detect_all, &QPushButton::clicked, this, [this] { detectFrames(range_from_->value(), range_to_->value()); });
  connect(present, &QPushButton::clicked, this, &MainWindow::startPresentation);
  connect(export_video, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, "Export Presentation", "presentation.avi",
                                                      "Video (*.avi *.mp4);;PNG sequence folder (*)");
    if (!file.isEmpty()) exportPresentation(file);
  });
  connect(detector_form_, &DetectorForm::changed, this, [this] {
    // Cached results are of the old parameters.
    detection_model_->clear();
    showDetectionOfCurrentFrame();
  });
  connect(colour_by_foreground_, &QCheckBox::toggled, this, [this] { update3dMeshes(); });
  connect(task_cancel_, &QPushButton::clicked, this, &MainWindow::cancelTask);
  connect(task_, &BackgroundTask::progress, this, [this](const QString& stage, long done, long total) {
    task_label_->setText(task_->name() + ": " + stage);
    task_progress_->setRange(0, static_cast<int>(std::max(1L, total)));
    task_progress_->setValue(static_cast<int>(done));
  });
  connect(task_, &BackgroundTask::finished, this, &MainWindow::onTaskFinished);
  connect(inspector_, &InspectorView::iterationShown, this, [this] { update3dMeshes(); });
  connect(inspector_, &InspectorView::hypothesisSelected, this, [this] { update3dMeshes(); });
  updateForestList();
}

void MainWindow::buildDetectorMenu() {
  QMenu* detect = menuBar()->addMenu("&Detect");
  auto add = [&](QMenu* menu, const QString& text, QKeySequence key, auto slot) {
    QAction* a = menu->addAction(text, this, slot);
    a->setShortcut(key);
    a->setShortcutContext(Qt::WindowShortcut);
    return a;
  };
  add(detect, "&Load Forest...", QKeySequence("Ctrl+L"), [this] { chooseAndLoadForests(); });
  add(detect, "&Train Forest...", QKeySequence("Ctrl+T"), [this] { showTrainDialog(); });
  detect->addSeparator();
  add(detect, "&Detect Frame", QKeySequence("Ctrl+D"), [this] { detectCurrentFrame(); });
  add(detect, "Detect &Frames", QKeySequence("Ctrl+Shift+D"), [this] { detectFrames(range_from_->value(), range_to_->value()); });
  add(detect, "&Cancel", QKeySequence(Qt::Key_Escape), [this] { cancelTask(); });
  detect->addSeparator();
  add(detect, "&Previous Iteration", QKeySequence(Qt::Key_BracketLeft), [this] { inspector_->setIteration(inspector_->iteration() - 1); });
  add(detect, "&Next Iteration", QKeySequence(Qt::Key_BracketRight), [this] { inspector_->setIteration(inspector_->iteration() + 1); });
  add(detect, "&Play Iterations", QKeySequence(Qt::Key_P), [this] { inspector_->setPlaying(!inspector_->isPlaying()); });
  add(detect, "Show &Frame", QKeySequence("Ctrl+1"), [this] { tabs_->setCurrentIndex(0); });
  add(detect, "Show &Inspector", QKeySequence("Ctrl+2"), [this] { tabs_->setCurrentIndex(1); });
  add(detect, "Show &Annotation Tools", QKeySequence("Ctrl+3"), [this] { tabs_->setCurrentIndex(2); });
  detect->addSeparator();
  add(detect, "E&xport Trace...", QKeySequence("Ctrl+E"), [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Export Trace To Folder");
    if (!dir.isEmpty()) exportTrace(dir);
  });
  add(detect, "P&resent", QKeySequence(Qt::Key_F5), [this] { startPresentation(); });
}

void MainWindow::chooseAndLoadForests() {
  const QString dir = dataset_ ? QString::fromStdString(dataset_->root().string()) : QString();
  for (const QString& f : QFileDialog::getOpenFileNames(this, "Load Forest", dir, "Forests (*.lchf)")) loadForest(f);
}

void MainWindow::updateFrameRange() {
  const int last = std::max(0, frameCount() - 1);
  for (QSpinBox* box : {range_from_, range_to_}) box->setRange(0, last);
  range_from_->setValue(0);
  range_to_->setValue(last);
}

void MainWindow::updateForestList() {
  forest_list_->clear();
  for (const DetectionModel::LoadedForest& f : detection_model_->forests()) {
    auto* item = new QListWidgetItem(QString("obj %1  %2 trees  %3").arg(f.forest->obj_id).arg(f.forest->trees.size())
                                         .arg(QFileInfo(f.path).fileName()));
    item->setToolTip(f.path);
    forest_list_->addItem(item);
  }
  if (detection_model_->forests().empty()) forest_list_->addItem("(none: Train... or Load...)");
}

void MainWindow::onForestsChanged() {
  updateForestList();
  showDetectionOfCurrentFrame();
}

bool MainWindow::loadForest(const QString& path) {
  try {
    // One forest per object: a new one for the same object replaces the old.
    detection_model_->setForest(std::make_shared<const detector::Forest>(detector::loadForest(path.toStdString())), path);
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  statusBar()->showMessage("Loaded forest " + path);
  return true;
}

void MainWindow::showTrainDialog() {
  if (!dataset_) {
    showError("Open a dataset first: forests are trained from its models/");
    return;
  }
  TrainDialog dialog(dataset_->objectIds(), QString::fromStdString(dataset_->root().string()), this);
  if (dialog.exec() == QDialog::Accepted) startTraining(dialog.request(), dialog.outputPath());
}

bool MainWindow::startTraining(const detector::TrainRequest& given, const QString& out_path) {
  if (!dataset_) {
    showError("Open a dataset first: forests are trained from its models/");
    return false;
  }
  detector::TrainRequest request = given;
  if (dataset_->datasetCamera()) request.training.camera = dataset_->datasetCamera()->intrinsics;
  if (std::string e = request.validate(); !e.empty()) {
    showError("Cannot train: " + QString::fromStdString(e));
    return false;
  }
  if (!dataset_->modelsInfo().count(request.obj_id)) {
    showError(QString("Cannot train: object %1 is not in the dataset").arg(request.obj_id));
    return false;
  }
  auto dataset = dataset_;
  auto result = std::make_shared<std::shared_ptr<const detector::Forest>>();
  const std::string out = out_path.toStdString();
  return startTask(QString("Training obj %1").arg(request.obj_id), [dataset, request, out, result](ProgressSink* sink) {
    auto forest = std::make_shared<detector::Forest>(detector::trainObjectForest(*dataset->model(request.obj_id), request, sink));
    detector::saveForest(out, *forest);  // atomic: a cancelled or failed run leaves no file
    *result = forest;
  }, [this, result, out_path] {
    detection_model_->setForest(*result, out_path);
  });
}

std::vector<std::shared_ptr<const detector::Forest>> MainWindow::votingForests() const {
  return detection_model_->votingForests();
}

detector::ModelLookup MainWindow::modelLookup() const {
  auto dataset = dataset_;
  return [dataset](int obj_id) -> std::shared_ptr<const ObjectModel> {
    return dataset && dataset->modelsInfo().count(obj_id) ? dataset->model(obj_id) : nullptr;
  };
}

bool MainWindow::detectCurrentFrame() {
  if (!frame_) {
    showError("Open a dataset and show a frame first");
    return false;
  }
  if (!frame_->hasDepth()) {
    showError(QString("Image %1 has no depth image: the detector needs RGB-D").arg(frame_->im_id));
    return false;
  }
  return detectFrames(frameIndex(), frameIndex());
}

bool MainWindow::detectFrames(int first_index, int last_index) {
  if (!dataset_ || image_ids_.empty()) {
    showError("Open a dataset first");
    return false;
  }
  if (detection_model_->forests().empty()) {
    showError("No forest to detect with: train one (Ctrl+T) or load one (Ctrl+L)");
    return false;
  }
  const detector::DetectorOptions options = detector_form_->options();
  if (std::string e = options.validate(); !e.empty()) {
    showError("Invalid detector parameters: " + QString::fromStdString(e));
    return false;
  }
  first_index = std::clamp(first_index, 0, frameCount() - 1);
  last_index = std::clamp(last_index, first_index, frameCount() - 1);
  std::vector<int> im_ids(image_ids_.begin() + first_index, image_ids_.begin() + last_index + 1);
  auto dataset = dataset_;
  const int scene_id = scene_id_;
  const auto forests = votingForests();
  const auto models = modelLookup();
  auto clock = std::make_shared<QElapsedTimer>();
  clock->start();
  QPointer<MainWindow> self = this;
  const int generation = detection_model_->generation();
  const auto prepared = detection_model_->prepared();
  return startTask(im_ids.size() == 1 ? QString("Detecting image %1").arg(im_ids[0]) : QString("Detecting %1 frames").arg(im_ids.size()),
                   [=](ProgressSink* sink) {
    std::vector<FrameRef> frames;
    for (int im_id : im_ids) frames.push_back({scene_id, im_id});
    auto objects = prepared;
    if (!objects) {
      objects = std::make_shared<const std::vector<detector::DetectorModel>>(detector::prepareDetectorModels(forests, models, options));
      QMetaObject::invokeMethod(self, [self, objects, generation] { if (self) self->detection_model_->keepPrepared(objects, generation); },
                                Qt::QueuedConnection);
    }
    // A frame that cannot be read ends the run with its error; the frames before it stay.
    const FrameJobSummary summary = runFrameJob(*dataset, frames, {.label = "frames"}, sink, [&](const Frame& frame, ProgressSink* inner) {
      auto detection = std::make_shared<const detector::FrameDetection>(detector::detectInFrame(*objects, frame, options, inner));
      // Each frame appears as soon as it is done, not when the whole range is.
      QMetaObject::invokeMethod(self, [self, scene_id, im_id = frame.im_id, detection, clock, generation] {
        // Dropped when the parameters or the data changed meanwhile.
        if (!self || !self->detection_model_->store(generation, scene_id, im_id, detection)) return;
        if (self->frame_ && self->frame_->scene_id == scene_id && self->frame_->im_id == im_id) {
          self->showDetectionOfCurrentFrame();
          if (self->detect_to_draw_ms_ < 0 || clock->isValid()) self->detect_to_draw_ms_ = clock->nsecsElapsed() / 1e6;
          clock->invalidate();
        }
      }, Qt::QueuedConnection);
    });
    throwUnlessComplete(summary);
  }, {});
}

int MainWindow::forestCount() const { return static_cast<int>(detection_model_->forests().size()); }

std::shared_ptr<const detector::FrameDetection> MainWindow::cachedDetection(int im_id) const {
  return detection_model_->detection(scene_id_, im_id);
}

void MainWindow::showDetectionOfCurrentFrame() {
  if (!frame_) return;
  const auto detection = cachedDetection(frame_->im_id);
  if (detection) {
    inspector_->setDetection(*frame_, detection, dataset_);
    emit detectionShown(frame_->scene_id, frame_->im_id);
  } else {
    inspector_->clear(detection_model_->forests().empty() ? "Train (Ctrl+T) or load (Ctrl+L) a forest, then Detect (Ctrl+D)"
                                       : "Not detected yet: Detect (Ctrl+D)");
    if (auto_detect_->isChecked() && !detection_model_->forests().empty() && frame_->hasDepth() && !task_->isRunning()) detectCurrentFrame();
  }
  update3dMeshes();
}

void MainWindow::update3dMeshes() {
  if (!frame_ || !dataset_) return;
  const std::vector<int> ids = dataset_->objectIds();
  const bool inspecting = tabs_->currentWidget() == inspector_ && inspector_->hasDetection();
  // The cloud is rebuilt only when what it shows changes (uploading 300k points is most of
  // the cost of a redraw in software OpenGL).
  const auto* trace = inspecting ? inspector_->shownTrace(inspector_->objectIndex()) : nullptr;
  const bool by_foreground = colour_by_foreground_->isChecked() && trace && !trace->foreground_probability.empty();
  const std::array<int, 4> cloud_key = {frame_->scene_id, frame_->im_id, by_foreground ? inspector_->objectIndex() : -1,
                                        by_foreground ? inspector_->iteration() : -1};
  if (cloud_key != cloud_key_ || !frame_->hasDepth()) {
    cloud_key_ = cloud_key;
    if (frame_->hasDepth()) {
      const cv::Mat colour = by_foreground ? colouriseHeat(trace->foreground_probability, 1.0) : frame_->colour;
      // Every second pixel: 77k points at 640x480 look the same on screen and draw four times
      // faster (measured under software OpenGL: a redraw went from about 150 ms to 40 ms).
      view_3d_->setCloud(backProjectDepth(frame_->depth_mm, frame_->camera.intrinsics, colour, kCloudStride));
    } else {
      view_3d_->setCloud({});
    }
  }
  std::vector<PlacedMesh> meshes;
  for (const GtInstance& inst : frame_->gt) {
    if (!dataset_->modelsInfo().count(inst.obj_id)) continue;
    PlacedMesh m{dataset_->model(inst.obj_id), inst.cam_from_model, objectColour(ids, inst.obj_id), object_visible_[inst.obj_id]};
    if (inspecting) {  // ground truth beside the detections: white wireframe
      m.colour_bgr = {235, 235, 235};
      m.wireframe = true;
      m.opacity = 1.0;
    }
    meshes.push_back(m);
  }
  if (inspecting) {
    const auto& rows = inspector_->table()->rows();
    for (size_t r = 0; r < rows.size(); ++r) {
      const detector::Hypothesis& h = *rows[r].hypothesis;
      const bool highlighted = static_cast<int>(r) == inspector_->selectedHypothesis();
      if ((!h.valid && !highlighted) || !dataset_->modelsInfo().count(h.obj_id)) continue;
      meshes.push_back({dataset_->model(h.obj_id), h.cam_from_model,
                        highlighted ? cv::Vec3b(255, 255, 255) : objectColour(ids, h.obj_id), true, 1.0});
    }
  }
  view_3d_->setMeshes(meshes);
}

bool MainWindow::startTask(const QString& name, std::function<void(ProgressSink*)> work, std::function<void()> done) {
  if (task_->isRunning()) {
    showError(task_->name() + " is still running: wait or cancel it (Esc)");
    return false;
  }
  task_->start(name, std::move(work), std::move(done));
  task_label_->setText(name + "...");
  task_progress_->setRange(0, 0);  // busy until the first report
  task_progress_->setVisible(true);
  task_cancel_->setVisible(true);
  return true;
}

void MainWindow::cancelTask() {
  if (!task_->isRunning()) return;
  task_->cancel();
  task_label_->setText(task_->name() + ": cancelling...");
}

void MainWindow::onTaskFinished(bool ok, bool cancelled, const QString& error) {
  task_progress_->setVisible(false);
  task_cancel_->setVisible(false);
  if (ok) {
    task_label_->setText(task_->name() + ": done");
  } else if (cancelled) {
    task_label_->setText(task_->name() + ": cancelled");
  } else {
    task_label_->setText(task_->name() + ": failed");
    showError(task_->name() + " failed: " + error);
  }
  emit taskFinished(ok, cancelled);
}

bool MainWindow::exportTrace(const QString& dir) {
  const auto detection = frame_ ? cachedDetection(frame_->im_id) : nullptr;
  if (!detection) {
    showError("Nothing to export: detect in this frame first (Ctrl+D)");
    return false;
  }
  try {
    for (const auto& object : detection->objects) {
      char name[64];
      std::snprintf(name, sizeof name, "%06d_%06d_obj%06d", frame_->scene_id, frame_->im_id, object.obj_id);
      detector::writeTrace(std::filesystem::path(dir.toStdString()) / name, object.result, frame_->colour);
    }
    // The inspector's four pictures as shown now.
    const QDir out(dir);
    inspector_->hypothesesView()->image().save(out.filePath("view_hypotheses.png"));
    inspector_->votesView()->image().save(out.filePath("view_votes.png"));
    inspector_->foregroundView()->image().save(out.filePath("view_foreground.png"));
    inspector_->masksView()->image().save(out.filePath("view_masks.png"));
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  statusBar()->showMessage("Trace written to " + dir);
  return true;
}

}  // namespace lchf::widgets
