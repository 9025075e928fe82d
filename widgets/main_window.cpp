#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QSettings>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QVBoxLayout>

#include "annotation_panel.h"
#include "frame_view_3d.h"
#include "geometry/depth_cloud.h"
#include "image_view.h"
#include "inspector_view.h"
#include "render/gt_overlay.h"
#include "render/overlay.h"
#include "util/error.h"
#include "detection_model.h"

namespace lchf::widgets {
namespace {

constexpr const char* kRecentKey = "recentDatasets";
constexpr const char* kGeometryKey = "window/geometry";
constexpr const char* kStateKey = "window/state";

QIcon swatch(const cv::Vec3b& bgr) {
  QPixmap pixmap(14, 14);
  pixmap.fill(QColor(bgr[2], bgr[1], bgr[0]));
  return QIcon(pixmap);
}

QImage turboBar(int height) {
  cv::Mat ramp(height, 1, CV_32F);
  for (int i = 0; i < height; ++i) ramp.at<float>(i) = static_cast<float>(1.0 + i);
  return ImageView::fromBgr(colouriseDepth(ramp, 1.0, height));
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("LCHF Studio");
  resize(1400, 900);
  detection_model_ = new DetectionModel(this);
  connect(detection_model_, &DetectionModel::forestsChanged, this, &MainWindow::onForestsChanged);
  colour_view_ = new ImageView;
  depth_view_ = new ImageView;
  view_3d_ = new FrameView3d;
  inspector_ = new InspectorView;
  annotation_ = new AnnotationPanel;
  colour_view_->setPlaceholder("Open a BOP dataset (File > Open Dataset...)");
  depth_view_->setPlaceholder("Depth");
  auto* images = new QSplitter(Qt::Horizontal);
  images->addWidget(colour_view_);
  images->addWidget(depth_view_);
  tabs_ = new QTabWidget;
  tabs_->addTab(images, "Frame");
  tabs_->addTab(inspector_, "Inspector");
  tabs_->addTab(annotation_, "Annotate");
  tabs_->setTabToolTip(0, "Colour image with ground-truth overlays and the depth (Ctrl+1)");
  tabs_->setTabToolTip(1, "The detection of this frame, iteration by iteration (Ctrl+2)");
  tabs_->setTabToolTip(2, "Annotate the scene: register the frames, place the objects, export to BOP (Ctrl+3)");
  connect(annotation_, &AnnotationPanel::frameRequested, this, [this](int im_id) {
    const auto it = std::find(image_ids_.begin(), image_ids_.end(), im_id);
    if (it != image_ids_.end()) showFrameIndex(static_cast<int>(it - image_ids_.begin()));
  });
  setCentralWidget(tabs_);
  hover_label_ = new QLabel;
  statusBar()->addPermanentWidget(hover_label_);
  connect(colour_view_, &ImageView::hovered, this, &MainWindow::showHoverInfo);
  connect(depth_view_, &ImageView::hovered, this, &MainWindow::showHoverInfo);
  connect(inspector_, &InspectorView::hovered, this, [this](QPoint p) { hover_label_->setText(inspector_->describePixel(p)); });
  connect(tabs_, &QTabWidget::currentChanged, this, &MainWindow::onTabChanged);
  buildDocks();
  buildDetectorDock();
  buildMenus();
  buildDetectorMenu();
  // The dock layout of the last session, when there was one.
  QSettings settings;
  restoreGeometry(settings.value(kGeometryKey).toByteArray());
  restored_layout_ = restoreState(settings.value(kStateKey).toByteArray());
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (shown_once_) return;
  shown_once_ = true;
  // The default layout: the 3D view gets about 40% of the height (dock sizes apply once shown).
  if (!restored_layout_) resizeDocks({view_3d_dock_}, {height() * 2 / 5}, Qt::Vertical);
}

MainWindow::~MainWindow() = default;

void MainWindow::onTabChanged(int index) {
  const bool annotate = tabs_->widget(index) == annotation_;
  if (annotate && !docks_before_annotate_) {
    docks_before_annotate_ = {view_3d_dock_->isVisible(), detector_dock_->isVisible()};
    view_3d_dock_->hide();
    detector_dock_->hide();
  } else if (!annotate && docks_before_annotate_) {
    view_3d_dock_->setVisible(docks_before_annotate_->first);
    detector_dock_->setVisible(docks_before_annotate_->second);
    docks_before_annotate_.reset();
  }
  if (!annotate) update3dMeshes();
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  QAction* open = file->addAction("&Open Dataset...", this, &MainWindow::chooseAndOpenDataset);
  open->setShortcut(QKeySequence::Open);
  recent_menu_ = file->addMenu("Open &Recent");
  refreshRecentMenu();
  file->addAction("&Import Recording...", this, &MainWindow::showImportDialog);
  file->addSeparator();
  QAction* quit = file->addAction("&Quit", this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* view = menuBar()->addMenu("&View");
  QAction* reset = view->addAction("&Reset 3D View", view_3d_, &FrameView3d::resetView);
  reset->setShortcut(Qt::Key_R);
  QAction* next = view->addAction("&Next Frame", this, [this] { showFrameIndex(frameIndex() + 1); });
  next->setShortcuts({QKeySequence(Qt::Key_Right), QKeySequence(Qt::Key_PageDown)});
  QAction* prev = view->addAction("&Previous Frame", this, [this] { showFrameIndex(frameIndex() - 1); });
  prev->setShortcuts({QKeySequence(Qt::Key_Left), QKeySequence(Qt::Key_PageUp)});
  for (QAction* a : {reset, next, prev}) a->setShortcutContext(Qt::WindowShortcut);
}

void MainWindow::buildDocks() {
  auto* frames = new QWidget;
  auto* layout = new QVBoxLayout(frames);
  scene_combo_ = new QComboBox;
  scene_combo_->setToolTip("Scene of the dataset's split");
  frame_slider_ = new QSlider(Qt::Horizontal);
  frame_slider_->setToolTip("Frame (Left/Right arrow keys)");
  frame_list_ = new QListWidget;
  layout->addWidget(new QLabel("Scene"));
  layout->addWidget(scene_combo_);
  layout->addWidget(new QLabel("Frame"));
  layout->addWidget(frame_slider_);
  layout->addWidget(frame_list_);
  auto* frames_dock = new QDockWidget("Frames");
  frames_dock->setObjectName("framesDock");
  frames_dock->setWidget(frames);
  addDockWidget(Qt::LeftDockWidgetArea, frames_dock);
  connect(scene_combo_, qOverload<int>(&QComboBox::currentIndexChanged), this, &MainWindow::selectScene);
  connect(frame_slider_, &QSlider::valueChanged, this, &MainWindow::showFrameIndex);
  connect(frame_list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) showFrameIndex(row);
  });

  object_list_ = new QListWidget;
  object_list_->setToolTip("Tick to show an object's ground-truth overlay and mesh");
  auto* objects_dock = new QDockWidget("Objects");
  objects_dock->setObjectName("objectsDock");
  objects_dock->setWidget(object_list_);
  addDockWidget(Qt::LeftDockWidgetArea, objects_dock);
  connect(object_list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    setObjectVisible(item->data(Qt::UserRole).toInt(), item->checkState() == Qt::Checked);
  });

  view_3d_dock_ = new QDockWidget("3D View");
  view_3d_dock_->setObjectName("view3dDock");
  view_3d_dock_->setWidget(view_3d_);
  addDockWidget(Qt::BottomDockWidgetArea, view_3d_dock_);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings settings;
  settings.setValue(kGeometryKey, saveGeometry());
  settings.setValue(kStateKey, saveState());
  QMainWindow::closeEvent(event);
}

void MainWindow::chooseAndOpenDataset() {
  const QString dir = QFileDialog::getExistingDirectory(this, "Open BOP Dataset (folder with models/)");
  if (!dir.isEmpty()) openDataset(dir);
}

bool MainWindow::openDataset(const QString& path) {
  try {
    dataset_ = Dataset::open(path.toStdString());
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  rememberRecent(path);
  cloud_key_ = {-1, -1, -1, -1};
  cancelTask();  // a run on the old dataset must not fill the new one's cache
  detection_model_->clear();
  setWindowTitle("LCHF Studio - " + path);
  object_visible_.clear();
  object_list_->blockSignals(true);
  object_list_->clear();
  const std::vector<int> ids = dataset_->objectIds();
  for (size_t i = 0; i < ids.size(); ++i) {
    auto* item = new QListWidgetItem(swatch(objectColour(ids, ids[i])),
                                     QString("obj %1  (%2 mm)").arg(ids[i]).arg(dataset_->modelsInfo().at(ids[i]).diameter, 0, 'f', 1));
    item->setData(Qt::UserRole, ids[i]);
    item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
    item->setCheckState(Qt::Checked);
    object_list_->addItem(item);
    object_visible_[ids[i]] = true;
  }
  object_list_->blockSignals(false);
  scene_combo_->blockSignals(true);
  scene_combo_->clear();
  for (int scene_id : dataset_->sceneIds()) scene_combo_->addItem(QString("%1 / %2").arg(QString::fromStdString(dataset_->split())).arg(scene_id, 6, 10, QChar('0')), scene_id);
  scene_combo_->blockSignals(false);
  if (dataset_->sceneIds().empty()) {
    showError("The dataset has no scenes: " + path);
    return true;
  }
  selectScene(0);
  view_3d_->resetView();
  return true;
}

void MainWindow::selectScene(int combo_index) {
  if (!dataset_ || combo_index < 0) return;
  const int scene_id = scene_combo_->itemData(combo_index).toInt();
  std::shared_ptr<const Scene> scene;
  try {
    scene = dataset_->scene(scene_id);
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return;
  }
  scene_id_ = scene_id;
  image_ids_ = scene->imageIds();
  frame_list_->blockSignals(true);
  frame_list_->clear();
  for (int im_id : image_ids_) {
    const auto gt = scene->gt.find(im_id);
    frame_list_->addItem(QString("%1  (%2 gt)").arg(im_id, 6, 10, QChar('0')).arg(gt == scene->gt.end() ? 0 : gt->second.size()));
  }
  frame_list_->blockSignals(false);
  frame_slider_->blockSignals(true);
  frame_slider_->setRange(0, std::max(0, static_cast<int>(image_ids_.size()) - 1));
  frame_slider_->blockSignals(false);
  frame_ = std::nullopt;
  updateFrameRange();
  annotation_->setScene(dataset_, scene_id_);
  showFrameIndex(0);
}

int MainWindow::frameIndex() const { return frame_list_->currentRow(); }
int MainWindow::frameCount() const { return static_cast<int>(image_ids_.size()); }

void MainWindow::showFrameIndex(int index) {
  if (!dataset_ || image_ids_.empty()) return;
  index = std::clamp(index, 0, frameCount() - 1);
  const int im_id = image_ids_[index];
  if (frame_ && frame_->scene_id == scene_id_ && frame_->im_id == im_id) return;
  frame_list_->blockSignals(true);
  frame_list_->setCurrentRow(index);
  frame_list_->blockSignals(false);
  frame_slider_->blockSignals(true);
  frame_slider_->setValue(index);
  frame_slider_->blockSignals(false);
  std::vector<PosedModel> posed;
  try {
    frame_ = dataset_->loadFrame(scene_id_, im_id);
    for (const GtInstance& inst : frame_->gt) posed.push_back({dataset_->model(inst.obj_id), inst.cam_from_model});
  } catch (const DataError& e) {
    frame_ = std::nullopt;
    colour_view_->setPlaceholder(QString::fromStdString(e.what()));
    showError(QString::fromStdString(e.what()));
    return;
  }
  instance_ids_ = renderInstanceIds(frame_->camera.intrinsics, posed);
  updateColourView();

  if (frame_->hasDepth()) {
    const auto [low, high] = robustDepthRange(frame_->depth_mm);
    depth_view_->setImage(ImageView::fromBgr(colouriseDepth(frame_->depth_mm, low, high)));
    depth_view_->setLegend(turboBar(256), low, high, "mm");
  } else {
    depth_view_->setPlaceholder("This frame has no depth image");
  }
  showDetectionOfCurrentFrame();  // also fills the 3D view
  annotation_->showFrame(im_id);
  statusBar()->showMessage(QString("scene %1, image %2: %3 ground-truth instance(s)%4")
                               .arg(scene_id_).arg(im_id).arg(frame_->gt.size())
                               .arg(frame_->hasDepth() ? "" : ", no depth"));
  emit frameShown(scene_id_, im_id);
}

void MainWindow::updateColourView() {
  if (!frame_) return;
  std::vector<cv::Vec3b> colours;
  std::vector<bool> visible;
  const std::vector<int> ids = dataset_->objectIds();
  for (const GtInstance& inst : frame_->gt) {
    colours.push_back(objectColour(ids, inst.obj_id));
    visible.push_back(object_visible_[inst.obj_id]);
  }
  colour_view_->setImage(ImageView::fromBgr(blendInstances(frame_->colour, instance_ids_, colours, visible)));
}

void MainWindow::setObjectVisible(int obj_id, bool visible) {
  object_visible_[obj_id] = visible;
  for (int row = 0; row < object_list_->count(); ++row) {
    QListWidgetItem* item = object_list_->item(row);
    if (item->data(Qt::UserRole).toInt() == obj_id && (item->checkState() == Qt::Checked) != visible) {
      item->setCheckState(visible ? Qt::Checked : Qt::Unchecked);  // re-enters once, harmlessly
    }
  }
  if (!frame_) return;
  updateColourView();
  update3dMeshes();
}

void MainWindow::showHoverInfo(QPoint p) {
  if (!frame_ || p.x() < 0 || p.y() < 0 || p.x() >= frame_->colour.cols || p.y() >= frame_->colour.rows) {
    hover_label_->clear();
    return;
  }
  QString text = QString("pixel (%1, %2)").arg(p.x()).arg(p.y());
  if (frame_->hasDepth()) text += QString("  depth %1 mm").arg(frame_->depth_mm.at<float>(p.y(), p.x()), 0, 'f', 1);
  const int id = instance_ids_.empty() ? 0 : instance_ids_.at<uint16_t>(p.y(), p.x());
  if (id > 0) text += QString("  obj %1").arg(frame_->gt[id - 1].obj_id);
  hover_label_->setText(text);
}

void MainWindow::rememberRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value(kRecentKey).toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kMaxRecentDatasets) recent.removeLast();
  settings.setValue(kRecentKey, recent);
  refreshRecentMenu();
}

void MainWindow::refreshRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = QSettings().value(kRecentKey).toStringList();
  for (const QString& path : recent) recent_menu_->addAction(path, this, [this, path] { openDataset(path); });
  recent_menu_->setEnabled(!recent.isEmpty());
}

void MainWindow::showError(const QString& message) {
  last_error_ = message;
  statusBar()->showMessage("Error: " + message);
  // Non-modal: the window stays usable and scripted sessions never block on it.
  auto* box = new QMessageBox(QMessageBox::Warning, "LCHF Studio", message, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  box->show();
}

}  // namespace lchf::widgets
