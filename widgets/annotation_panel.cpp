#include "annotation_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QShortcut>
#include <QSplitter>
#include <QTableWidget>
#include <QTabWidget>
#include <QTimer>
#include <QUndoView>
#include <QVBoxLayout>
#include <chrono>
#include <system_error>

#include "annotation/annotation_overlay.h"
#include "annotation/keypoint_lift.h"
#include "annotation/project_registration.h"
#include "annotation/registration_icp.h"
#include "annotation_session.h"
#include "background_task.h"
#include "frame_view_3d.h"
#include "geometry/depth_cloud.h"
#include "image_view.h"
#include "instance_gizmo.h"
#include "magnifier.h"
#include "render/overlay.h"
#include "util/error.h"
#include "vtk_view.h"
#include "proposal_tool.h"
#include "table_cell.h"

namespace lchf::widgets {

QTableWidgetItem* AnnotationPanel::cell(const QString& text, bool warn) { return readOnlyCell(text, warn); }

AnnotationPanel::AnnotationPanel(QWidget* parent) : QWidget(parent) {
  session_ = new AnnotationSession(this);
  task_ = new BackgroundTask(this);
  buildLayout();
  connect(session_, &AnnotationSession::changed, this, &AnnotationPanel::onProjectChanged);
  connect(task_, &BackgroundTask::progress, this, [this](const QString& stage, long done, long total) {
    status_label_->setText(total > 0 ? QString("%1: %2 / %3").arg(stage).arg(done).arg(total) : stage);
  });
  connect(task_, &BackgroundTask::finished, this, [this](bool ok, bool cancelled, const QString& error) {
    if (!ok && !cancelled) showError(error);
    if (cancelled) showStatus("Cancelled");
    emit taskFinished(ok, cancelled);
  });
}

AnnotationPanel::~AnnotationPanel() { task_->cancel(); }

void AnnotationPanel::buildLayout() {
  image_view_ = new ImageView;
  image_view_->setPlaceholder("Open a dataset: its scene is annotated here");
  image_view_->setFocusPolicy(Qt::StrongFocus);  // a click gives the panel's shortcuts the keyboard
  magnifier_ = new Magnifier;
  difference_view_ = new ImageView;
  difference_view_->setPlaceholder("Select an instance: rendered minus measured depth");
  difference_view_->setToolTip("Fit feedback: the selected instance's rendered depth minus the measured depth "
                               "(red: the model lies behind the surface, blue: in front)");
  view_3d_ = new FrameView3d;
  gizmo_ = new InstanceGizmo(view_3d_->vtkView(), this);

  auto* bottom = new QWidget;
  auto* bottom_layout = new QHBoxLayout(bottom);
  bottom_layout->setContentsMargins(0, 0, 0, 0);
  bottom_layout->addWidget(magnifier_, 1);
  bottom_layout->addWidget(difference_view_, 2);
  auto* left = new QSplitter(Qt::Vertical);
  left->addWidget(image_view_);
  left->addWidget(bottom);
  left->setStretchFactor(0, 3);
  left->setStretchFactor(1, 1);

  auto* right = new QWidget;
  auto* right_layout = new QVBoxLayout(right);
  right_layout->setContentsMargins(4, 0, 0, 0);
  project_label_ = new QLabel;
  project_label_->setWordWrap(true);
  tool_combo_ = new QComboBox;
  tool_combo_->addItem("Navigate (drag pans, wheel zooms)", static_cast<int>(Tool::kNavigate));
  tool_combo_->addItem("Keypoints (click; shift+click removes)", static_cast<int>(Tool::kKeypoints));
  tool_combo_->addItem("Point pairs (model in 3D, then scene)", static_cast<int>(Tool::kPointPairs));
  tool_combo_->addItem("Image points for PnP (model in 3D, then image)", static_cast<int>(Tool::kImagePoints));
  tool_combo_->setCurrentIndex(1);
  tool_combo_->setToolTip("What a click in the colour image and the 3D view does (F1..F4)");
  connect(tool_combo_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int index) { setTool(static_cast<Tool>(tool_combo_->itemData(index).toInt())); });
  tools_ = new QTabWidget;
  keypoints_ = new KeypointTool(*this);
  connect(keypoints_, &KeypointTool::frameRequested, this, &AnnotationPanel::frameRequested);
  tools_->addTab(keypoints_, "Keypoints");
  instances_ = new InstanceTool(*this);
  connect(instances_, &InstanceTool::addObjectModelRequested, this, &AnnotationPanel::addObjectModel);
  connect(instances_, &InstanceTool::saveRequested, this, &AnnotationPanel::save);
  tools_->addTab(instances_, "Instances");
  proposals_ = new ProposalTool(*this);
  tools_->addTab(proposals_, "Proposals");
  history_ = new QUndoView(session_->undoStack());
  history_->setEmptyLabel("Opened project");
  history_->setToolTip("Every edit; click one to go back to it (Ctrl+Z / Ctrl+Shift+Z)");
  notes_ = new QPlainTextEdit;
  notes_->setPlaceholderText("Notes kept in the project (what is hard to see, what is left to do)");
  notes_->setMaximumHeight(90);
  auto* notes_timer = new QTimer(this);
  notes_timer->setSingleShot(true);
  notes_timer->setInterval(800);  // one edit per pause in typing, not per key
  connect(notes_, &QPlainTextEdit::textChanged, notes_timer, qOverload<>(&QTimer::start));
  connect(notes_timer, &QTimer::timeout, this, [this] { session_->setNotes(notes_->toPlainText().toStdString()); });
  auto* history_tab = new QWidget;
  auto* history_layout = new QVBoxLayout(history_tab);
  history_layout->addWidget(new QLabel("Notes"));
  history_layout->addWidget(notes_);
  history_layout->addWidget(new QLabel("Edits"));
  history_layout->addWidget(history_, 1);
  tools_->addTab(history_tab, "History");
  status_label_ = new QLabel;
  status_label_->setWordWrap(true);
  right_layout->addWidget(project_label_);
  right_layout->addWidget(tool_combo_);
  right_layout->addWidget(tools_, 1);
  right_layout->addWidget(status_label_);

  auto* splitter = new QSplitter(Qt::Horizontal);
  splitter->addWidget(left);
  splitter->addWidget(view_3d_);
  splitter->addWidget(right);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 2);
  splitter->setStretchFactor(2, 2);
  splitter->setSizes({600, 420, 440});
  left->setSizes({560, 200});

  auto* banner = new QWidget;
  banner_widget_ = banner;
  auto* banner_layout = new QHBoxLayout(banner);
  banner_layout->setContentsMargins(6, 2, 6, 2);
  banner_ = new QLabel;
  banner_->setStyleSheet("color: #ffd54f;");
  restore_button_ = new QPushButton("Restore autosaved work");
  discard_button_ = new QPushButton("Discard it");
  banner_layout->addWidget(banner_, 1);
  banner_layout->addWidget(restore_button_);
  banner_layout->addWidget(discard_button_);
  banner->setVisible(false);
  connect(restore_button_, &QPushButton::clicked, this, [this, banner] {
    try {
      session_->restoreAutosave();
    } catch (const DataError& e) {
      showError(QString::fromStdString(e.what()));
    }
    banner->setVisible(false);
  });
  connect(discard_button_, &QPushButton::clicked, this, [this, banner] {
    std::error_code ec;
    std::filesystem::rename(session_->autosaveFile(), session_->autosaveFile().string() + ".discarded", ec);
    banner->setVisible(false);
  });

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(banner);
  layout->addWidget(splitter, 1);

  connect(image_view_, &ImageView::clickedAt, this, &AnnotationPanel::onImageClicked);
  connect(image_view_, &ImageView::hoveredAt, magnifier_, &Magnifier::setCentre);
  connect(view_3d_->vtkView(), &VtkView::clicked, this, &AnnotationPanel::on3dClicked);
  connect(gizmo_, &InstanceGizmo::moving, this, [this](const Rigid3d& pose) { onGizmoMoved(pose, false); });
  connect(gizmo_, &InstanceGizmo::moved, this, [this](const Rigid3d& pose) { onGizmoMoved(pose, true); });

  auto shortcut = [this](const QKeySequence& keys, std::function<void()> action) {
    auto* s = new QShortcut(keys, this);
    s->setContext(Qt::WidgetWithChildrenShortcut);
    connect(s, &QShortcut::activated, this, action);
  };
  shortcut(QKeySequence::Undo, [this] { session_->undoStack()->undo(); });
  shortcut(QKeySequence::Redo, [this] { session_->undoStack()->redo(); });
  shortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), [this] { session_->undoStack()->redo(); });
  shortcut(QKeySequence::Save, [this] { save(); });
  shortcut(QKeySequence(Qt::Key_N), [this] { setActiveKeypoint(0); });
  shortcut(QKeySequence(Qt::Key_Escape), [this] { clearPicks(); });
  shortcut(QKeySequence(Qt::Key_Delete), [this] { removeSelectedInstance(); });
  for (int i = 0; i < 4; ++i) {
    shortcut(QKeySequence(Qt::Key_F1 + i), [this, i] { tool_combo_->setCurrentIndex(i); });
  }
}

void AnnotationPanel::keyPressEvent(QKeyEvent* event) {
  // Nudges in the current camera's frame (x right, y down, z away): translate with A/D, W/S,
  // Q/E; rotate about the instance's centre with J/L, I/K, U/O; Shift for ten times the step.
  // Key events rather than shortcuts: they reach the panel only when the focused child does
  // not want them, so letters typed into a number field never move an instance.
  const struct {
    int key;
    int axis;
    double sign;
    bool rotate;
  } nudges[] = {{Qt::Key_D, 0, 1, false}, {Qt::Key_A, 0, -1, false}, {Qt::Key_S, 1, 1, false},
                {Qt::Key_W, 1, -1, false}, {Qt::Key_E, 2, 1, false}, {Qt::Key_Q, 2, -1, false},
                {Qt::Key_K, 0, 1, true},   {Qt::Key_I, 0, -1, true}, {Qt::Key_L, 1, 1, true},
                {Qt::Key_J, 1, -1, true},  {Qt::Key_O, 2, 1, true},  {Qt::Key_U, 2, -1, true}};
  const Qt::KeyboardModifiers modifiers = event->modifiers() & ~Qt::KeypadModifier;
  if (modifiers == Qt::NoModifier || modifiers == Qt::ShiftModifier) {
    for (const auto& n : nudges) {
      if (event->key() != n.key) continue;
      const double coarse = modifiers == Qt::ShiftModifier ? 10.0 : 1.0;
      nudgeSelected(n.axis, n.sign * instances_->nudgeStep() * coarse, n.rotate);
      event->accept();
      return;
    }
  }
  QWidget::keyPressEvent(event);
}

std::filesystem::path AnnotationPanel::projectFileFor(const Dataset& dataset, int scene_id) {
  return annotation::defaultProjectFile(dataset.scene(scene_id)->layout.dir);
}

bool AnnotationPanel::setScene(std::shared_ptr<Dataset> dataset, int scene_id) {
  task_->cancel();
  task_->wait();
  dataset_ = std::move(dataset);
  scene_id_ = scene_id;
  im_id_ = -1;
  frames_.clear();
  intrinsics_.clear();
  cloud_key_.reset();
  instances_->reset();  // the object menu from the new dataset's objects
  keypoints_->reset();
  gizmo_->detach();
  std::shared_ptr<const Scene> scene;
  try {
    scene = dataset_->scene(scene_id);
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  for (const auto& [im_id, camera] : scene->cameras) intrinsics_[im_id] = camera.intrinsics;
  annotation::AnnotationProject fresh;
  fresh.dataset_root = dataset_->root();
  fresh.split = dataset_->split();
  fresh.scene_id = scene_id;
  const std::vector<int> images = scene->imageIds();
  fresh.reference_im_id = images.empty() ? 0 : images.front();
  fresh.cameras[fresh.reference_im_id] = {Rigid3d(), annotation::Provenance::kReference, annotation::timestampNow()};
  const std::filesystem::path file = projectFileFor(*dataset_, scene_id);
  try {
    session_->open(file, fresh);
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()) + " (the project was not opened; fix or move the file)");
    return false;
  }
  project_label_->setText(QString("Project: %1").arg(QString::fromStdString(file.string())));
  const bool recoverable = session_->hasRecoverableAutosave();
  if (recoverable) {
    std::error_code ec;
    const auto when = std::filesystem::last_write_time(session_->autosaveFile(), ec);
    const auto age = std::chrono::duration_cast<std::chrono::minutes>(std::filesystem::file_time_type::clock::now() - when);
    banner_->setText(QString("Work of an earlier session that was not saved was found (autosaved %1 min ago).")
                         .arg(age.count()));
  }
  banner_widget_->setVisible(recoverable);
  return true;
}

void AnnotationPanel::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  if (views_dirty_) refreshViews();
  // Frame the cloud once the layout has given the 3D view its size.
  if (!view_framed_) {
    QTimer::singleShot(0, this, [this] {
      if (cloud_key_) {
        view_3d_->resetView();
        view_framed_ = true;
      }
    });
  }
}

void AnnotationPanel::showFrame(int im_id) {
  if (!dataset_ || im_id == im_id_) return;
  im_id_ = im_id;
  clearPicks();
  keypoints_->frameShown(im_id);
  refreshTables();
  refreshViews();
}

const Frame* AnnotationPanel::frame(int im_id) {
  const auto it = frames_.find(im_id);
  if (it != frames_.end()) return &it->second;
  try {
    return &frames_.emplace(im_id, dataset_->loadFrame(scene_id_, im_id)).first->second;
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return nullptr;
  }
}

std::optional<Rigid3d> AnnotationPanel::worldFromCam(int im_id) const {
  const auto& cameras = session_->project().cameras;
  const auto it = cameras.find(im_id);
  if (it == cameras.end()) return std::nullopt;
  return it->second.world_from_cam;
}

std::optional<Rigid3d> AnnotationPanel::camFromModel(int instance_id) const {
  const auto& instances = session_->project().instances;
  const auto it = instances.find(instance_id);
  const auto world_from_cam = worldFromCam(im_id_);
  if (it == instances.end() || !world_from_cam) return std::nullopt;
  return annotation::camFromModel(*world_from_cam, it->second.world_from_model);
}

std::vector<annotation::RegisteredDepth> AnnotationPanel::registeredDepths() {
  std::vector<annotation::RegisteredDepth> depths;
  for (const auto& [im_id, camera] : session_->project().cameras) {
    const Frame* f = frame(im_id);
    if (f != nullptr && f->hasDepth()) depths.push_back({im_id, f->depth_mm, f->camera.intrinsics, camera.world_from_cam});
  }
  return depths;
}

std::shared_ptr<const ObjectModel> AnnotationPanel::model(int obj_id) const {
  try {
    return dataset_ ? dataset_->model(obj_id) : nullptr;
  } catch (const DataError&) {
    return nullptr;  // reported when the instance is added or exported
  }
}

cv::Vec3b AnnotationPanel::instanceColour(int instance_id) const { return paletteColour(instance_id - 1); }

void AnnotationPanel::setTool(Tool tool) {
  tool_ = tool;
  const int index = tool_combo_->findData(static_cast<int>(tool));
  if (index >= 0 && tool_combo_->currentIndex() != index) tool_combo_->setCurrentIndex(index);
  clearPicks();
  if (tool == Tool::kPointPairs || tool == Tool::kImagePoints) tools_->setCurrentIndex(1);
  if (tool == Tool::kKeypoints) tools_->setCurrentIndex(0);
  refreshViews();
}

void AnnotationPanel::onProjectChanged() {
  const auto& project = session_->project();
  instances_->projectChanged();
  keypoints_->projectChanged();
  if (notes_->toPlainText().toStdString() != project.notes) {
    const QSignalBlocker block(notes_);
    notes_->setPlainText(QString::fromStdString(project.notes));
  }
  refreshTables();
  refreshViews();
}

// --- common ---------------------------------------------------------------------------------

bool AnnotationPanel::save() {
  try {
    session_->save();
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  showStatus("Saved " + QString::fromStdString(session_->projectFile().string()));
  return true;
}

bool AnnotationPanel::startTask(const QString& name, std::function<void(ProgressSink*)> work, std::function<void()> done) {
  if (!task_->start(name, std::move(work), std::move(done))) {
    showError("Wait for \"" + task_->name() + "\" to finish first");
    return false;
  }
  showStatus(name + "...");
  return true;
}

void AnnotationPanel::showError(const QString& message) {
  last_error_ = message;
  status_label_->setText("<span style='color:#ef5350'>Error: " + message.toHtmlEscaped() + "</span>");
}

void AnnotationPanel::showStatus(const QString& message) { status_label_->setText(message); }

}  // namespace lchf::widgets
