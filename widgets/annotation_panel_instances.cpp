// The instance tools of the annotation panel: add, select, remove, duplicate; place by point
// pairs, PnP, the gizmo, nudges or numbers; ICP; import and export.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "annotation/bop_export.h"
#include "annotation/keypoint_lift.h"
#include "dataset/add_model.h"
#include "annotation_panel.h"
#include "annotation_session.h"
#include "background_task.h"
#include "frame_view_3d.h"
#include "image_view.h"
#include "util/error.h"

namespace lchf::widgets {
namespace {

Eigen::Vector3d centreOf(const ObjectModel& model) { return model.bboxCentre().cast<double>(); }

constexpr int kNudgeMergeBase = 1000;  // merge key of nudges: base + instance id

}  // namespace

QWidget* AnnotationPanel::buildInstanceTab() {
  auto* tab = new QWidget;
  auto* layout = new QVBoxLayout(tab);
  auto* add_row = new QHBoxLayout;
  object_combo_ = new QComboBox;
  object_combo_->setToolTip("Object of the dataset's models/ to place");
  auto* add = new QPushButton("Add");
  add->setToolTip("A new instance on the measured surface in the middle of this frame");
  auto* duplicate = new QPushButton("Duplicate");
  duplicate->setToolTip("A copy of the selected instance, moved aside by half its diameter");
  auto* remove = new QPushButton("Remove (Del)");
  auto* add_model = new QPushButton("Add Object Model...");
  add_model->setToolTip("A mesh file (PLY, OBJ, STL, glTF, ... via assimp) becomes a new object of the dataset");
  add_row->addWidget(object_combo_, 1);
  add_row->addWidget(add);
  add_row->addWidget(duplicate);
  add_row->addWidget(remove);
  auto* model_row = new QHBoxLayout;
  model_row->addStretch(1);
  model_row->addWidget(add_model);
  instance_table_ = new QTableWidget(0, 5);
  instance_table_->setHorizontalHeaderLabels({"Instance", "Object", "From", "ICP RMSE mm", "Inliers"});
  instance_table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  instance_table_->verticalHeader()->setVisible(false);
  instance_table_->setSelectionMode(QAbstractItemView::SingleSelection);
  instance_table_->setToolTip("Instances live in the world and are projected into every registered frame");

  picks_label_ = new QLabel;
  picks_label_->setWordWrap(true);
  auto* pick_row = new QHBoxLayout;
  auto* fit_pairs = new QPushButton("Fit From Pairs");
  fit_pairs->setToolTip("Rigid fit of 3 or more model-to-scene point pairs (Point pairs tool, F3)");
  auto* pnp = new QPushButton("Solve PnP");
  pnp->setToolTip("4 or more model points and where they are seen in this image (Image points tool, F4)");
  auto* clear = new QPushButton("Clear Picks (Esc)");
  pick_row->addWidget(fit_pairs);
  pick_row->addWidget(pnp);
  pick_row->addWidget(clear);
  auto* icp_row = new QHBoxLayout;
  auto* icp_frame = new QPushButton("ICP: This Frame");
  icp_frame->setToolTip("Refines the selected instance against this frame's points near it");
  auto* icp_all = new QPushButton("ICP: All Frames");
  icp_all->setToolTip("Refines the selected instance against the fused cloud of every registered frame");
  icp_row->addWidget(icp_frame);
  icp_row->addWidget(icp_all);

  auto* pose = new QGridLayout;
  const char* names[6] = {"x mm", "y mm", "z mm", "rx deg", "ry deg", "rz deg"};
  for (int i = 0; i < 6; ++i) {
    auto* field = new QDoubleSpinBox;
    field->setDecimals(i < 3 ? 2 : 3);
    field->setRange(i < 3 ? -1e5 : -360.0, i < 3 ? 1e5 : 360.0);
    field->setToolTip(i < 3 ? "World position of the model's origin" : "World rotation, X-Y-Z Euler angles");
    pose_fields_[i] = field;
    pose->addWidget(new QLabel(names[i]), i / 3, 2 * (i % 3));
    pose->addWidget(field, i / 3, 2 * (i % 3) + 1);
  }
  auto* set_pose = new QPushButton("Set Pose");
  fine_step_ = new QDoubleSpinBox;
  fine_step_->setRange(0.05, 50.0);
  fine_step_->setValue(1.0);
  fine_step_->setSuffix(" mm / deg");
  fine_step_->setToolTip("Nudge step: A/D, W/S, Q/E move along the camera's x, y, z; J/L, I/K, U/O turn about "
                         "them; Shift: ten times the step");
  pose->addWidget(set_pose, 2, 0, 1, 2);
  pose->addWidget(new QLabel("Nudge step"), 2, 2);
  pose->addWidget(fine_step_, 2, 3, 1, 3);

  fused_cloud_ = new QCheckBox("3D view: fused cloud of all registered frames");
  fit_label_ = new QLabel;
  fit_label_->setWordWrap(true);
  auto* io_row = new QHBoxLayout;
  auto* import = new QPushButton("Import BOP Annotations");
  import->setToolTip("Replaces the project by the scene's existing scene_gt.json / scene_camera.json (undoable)");
  auto* export_button = new QPushButton("Export BOP Scene...");
  export_button->setToolTip("scene_gt.json, scene_camera.json, scene_gt_info.json, mask/, mask_visib/");
  auto* save_button = new QPushButton("Save (Ctrl+S)");
  io_row->addWidget(import);
  io_row->addWidget(export_button);
  io_row->addWidget(save_button);

  layout->addLayout(add_row);
  layout->addLayout(model_row);
  layout->addWidget(instance_table_, 1);
  layout->addWidget(picks_label_);
  layout->addLayout(pick_row);
  layout->addLayout(icp_row);
  layout->addLayout(pose);
  layout->addWidget(fused_cloud_);
  layout->addWidget(fit_label_);
  layout->addLayout(io_row);

  connect(add, &QPushButton::clicked, this, [this] {
    if (object_combo_->currentIndex() >= 0) addInstance(object_combo_->currentData().toInt());
  });
  connect(duplicate, &QPushButton::clicked, this, &AnnotationPanel::duplicateSelectedInstance);
  connect(add_model, &QPushButton::clicked, this, [this] {
    if (!dataset_) return;
    const QString file = QFileDialog::getOpenFileName(this, "Add Object Model", QString(),
                                                      "Meshes (*.ply *.obj *.stl *.off *.gltf *.glb *.fbx *.dae);;All files (*)");
    if (file.isEmpty()) return;
    bool ok = false;
    const double scale = QInputDialog::getDouble(this, "Units of the mesh", "Millimetres per mesh unit (1000 for metres):",
                                                 1.0, 1e-6, 1e6, 3, &ok);
    if (ok) addObjectModel(file, scale);
  });
  connect(remove, &QPushButton::clicked, this, &AnnotationPanel::removeSelectedInstance);
  connect(instance_table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { selectInstance(instance_table_->item(row, 0)->data(Qt::UserRole).toInt()); });
  connect(fit_pairs, &QPushButton::clicked, this, &AnnotationPanel::fitSelectedFromPairs);
  connect(pnp, &QPushButton::clicked, this, &AnnotationPanel::solveSelectedPnp);
  connect(clear, &QPushButton::clicked, this, &AnnotationPanel::clearPicks);
  connect(icp_frame, &QPushButton::clicked, this, [this] { refineSelected(false); });
  connect(icp_all, &QPushButton::clicked, this, [this] { refineSelected(true); });
  connect(set_pose, &QPushButton::clicked, this, [this] {
    setSelectedPoseNumerically({pose_fields_[0]->value(), pose_fields_[1]->value(), pose_fields_[2]->value()},
                               {pose_fields_[3]->value(), pose_fields_[4]->value(), pose_fields_[5]->value()});
  });
  connect(fused_cloud_, &QCheckBox::toggled, this, [this] { refreshViews(); });
  connect(import, &QPushButton::clicked, this, &AnnotationPanel::importExistingAnnotations);
  connect(export_button, &QPushButton::clicked, this, [this] {
    if (!dataset_) return;
    const QString dir = QFileDialog::getExistingDirectory(
        this, "Export BOP Scene To (the scene's own folder overwrites its annotations)",
        QString::fromStdString(dataset_->scene(scene_id_)->layout.dir.string()));
    if (!dir.isEmpty()) exportScene(dir);
  });
  connect(save_button, &QPushButton::clicked, this, &AnnotationPanel::save);
  return tab;
}

void AnnotationPanel::refreshInstanceTable() {
  if (dataset_ && object_combo_->count() == 0) {
    for (int obj_id : dataset_->objectIds()) object_combo_->addItem(QString("obj %1").arg(obj_id), obj_id);
  }
  instance_table_->setRowCount(0);
  for (const auto& [id, instance] : session_->project().instances) {
    const int row = instance_table_->rowCount();
    instance_table_->insertRow(row);
    auto* name = cell(QString("#%1").arg(id));
    const cv::Vec3b c = instanceColour(id);
    name->setForeground(QColor(c[2], c[1], c[0]));
    name->setData(Qt::UserRole, id);
    instance_table_->setItem(row, 0, name);
    instance_table_->setItem(row, 1, cell(QString::number(instance.obj_id)));
    instance_table_->setItem(row, 2, cell(annotation::provenanceName(instance.provenance)));
    const auto fit = fitOf(id);
    instance_table_->setItem(row, 3, cell(fit ? QString::number(fit->rmse_mm, 'f', 2) : "-"));
    instance_table_->setItem(row, 4, cell(fit ? QString("%1%").arg(100.0 * fit->inlier_fraction, 0, 'f', 0) : "-"));
    if (id == selected_instance_) instance_table_->selectRow(row);
  }
  const int needed = tool_ == Tool::kImagePoints ? static_cast<int>(image_picks_.size()) : static_cast<int>(scene_picks_.size());
  QString text = QString("Picks: %1 model point(s), %2 %3").arg(model_picks_.size()).arg(needed)
                     .arg(tool_ == Tool::kImagePoints ? "image point(s)" : "scene point(s)");
  if (tool_ == Tool::kPointPairs || tool_ == Tool::kImagePoints) {
    const bool want_model = static_cast<int>(model_picks_.size()) <= needed;
    text += want_model ? " - next: click the selected instance's mesh in the 3D view"
                       : (tool_ == Tool::kImagePoints ? " - next: click where that point is seen in the image"
                                                      : " - next: click that point in the scene (image or 3D cloud)");
  }
  picks_label_->setText(text);
}

void AnnotationPanel::refreshPoseFields() {
  const auto& instances = session_->project().instances;
  const auto it = instances.find(selected_instance_);
  for (auto* field : pose_fields_) field->setEnabled(it != instances.end());
  if (it == instances.end()) return;
  const Rigid3d& pose = it->second.world_from_model;
  const Eigen::Vector3d euler = pose.rotation.eulerAngles(0, 1, 2) * 180.0 / M_PI;
  for (int i = 0; i < 3; ++i) {
    const QSignalBlocker block_t(pose_fields_[i]);
    const QSignalBlocker block_r(pose_fields_[i + 3]);
    pose_fields_[i]->setValue(pose.translation(i));
    pose_fields_[i + 3]->setValue(euler(i));
  }
}

std::optional<annotation::InstanceFit> AnnotationPanel::fitOf(int instance_id) const {
  const auto record = fits_.find(instance_id);
  const auto& instances = session_->project().instances;
  const auto instance = instances.find(instance_id);
  if (record == fits_.end() || instance == instances.end()) return std::nullopt;
  // A fit describes the pose it was computed for; after a move it no longer applies.
  if (!annotation::sameTransform(record->second.world_from_model, instance->second.world_from_model)) return std::nullopt;
  return record->second.fit;
}

int AnnotationPanel::addInstance(int obj_id) {
  const auto world_from_cam = worldFromCam(im_id_);
  const Frame* f = im_id_ >= 0 ? frame(im_id_) : nullptr;
  if (!world_from_cam || f == nullptr) {
    showError("Register this frame first: instances are placed in the world");
    return 0;
  }
  const auto m = model(obj_id);
  if (!m) {
    showError(QString("Object %1 has no readable model in %2").arg(obj_id).arg(QString::fromStdString(dataset_->modelsDir().string())));
    return 0;
  }
  // On the measured surface in the middle of the image, or 600 mm ahead without depth.
  Eigen::Vector3d point_in_cam(0.0, 0.0, 600.0);
  if (f->hasDepth()) {
    const Eigen::Vector2d middle((f->depth_mm.cols - 1) / 2.0, (f->depth_mm.rows - 1) / 2.0);
    annotation::LiftOptions wide;
    wide.max_window_radius_px = 25;
    wide.max_sample_distance_px = 25.0;
    const auto lift = annotation::liftKeypoint(f->depth_mm, f->camera.intrinsics, middle, wide);
    if (lift.ok()) point_in_cam = *lift.point_in_cam;
  }
  const Rigid3d cam_from_model(Eigen::Matrix3d::Identity(), point_in_cam - centreOf(*m));
  const int id = session_->addInstance({obj_id, *world_from_cam * cam_from_model, annotation::Provenance::kManual,
                                        annotation::timestampNow()});
  selectInstance(id);
  return id;
}

void AnnotationPanel::selectInstance(int instance_id) {
  selected_instance_ = session_->project().instances.contains(instance_id) ? instance_id : 0;
  clearPicks();
  refreshInstanceTable();
  refreshPoseFields();
  refreshViews();
}

void AnnotationPanel::removeSelectedInstance() {
  if (selected_instance_ == 0) return;
  session_->removeInstance(selected_instance_);
}

int AnnotationPanel::duplicateSelectedInstance() {
  const auto& instances = session_->project().instances;
  const auto it = instances.find(selected_instance_);
  if (it == instances.end()) return 0;
  annotation::ObjectInstance copy = it->second;
  const auto m = model(copy.obj_id);
  const auto world_from_cam = worldFromCam(im_id_);
  const double aside = m ? 0.5 * m->diameter() : 50.0;
  const Eigen::Vector3d right = world_from_cam ? Eigen::Vector3d(world_from_cam->rotation.col(0)) : Eigen::Vector3d::UnitX();
  copy.world_from_model.translation += aside * right;
  copy.provenance = annotation::Provenance::kPropagated;
  copy.timestamp = annotation::timestampNow();
  const int id = session_->addInstance(copy);
  selectInstance(id);
  return id;
}

int AnnotationPanel::addObjectModel(const QString& mesh_file, double scale_to_mm) {
  if (!dataset_) return 0;
  try {
    const int obj_id = addModelToDataset(*dataset_, mesh_file.toStdString(), {0, scale_to_mm});
    dataset_ = Dataset::open(dataset_->root(), dataset_->split());  // sees the new object
    object_combo_->clear();
    refreshInstanceTable();
    object_combo_->setCurrentIndex(object_combo_->findData(obj_id));
    showStatus(QString("Added %1 as object %2").arg(mesh_file).arg(obj_id));
    return obj_id;
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return 0;
  }
}

// --- picks ----------------------------------------------------------------------------------

void AnnotationPanel::addModelPick(const Eigen::Vector3d& point_in_model) {
  model_picks_.push_back(point_in_model);
  refreshInstanceTable();
  refreshImage();
}

void AnnotationPanel::addScenePick(const Eigen::Vector3d& point_in_world) {
  scene_picks_.push_back(point_in_world);
  refreshInstanceTable();
  refreshImage();
}

void AnnotationPanel::addImagePick(const Eigen::Vector2d& pixel) {
  image_picks_.push_back(pixel);
  refreshInstanceTable();
  refreshImage();
}

void AnnotationPanel::clearPicks() {
  model_picks_.clear();
  scene_picks_.clear();
  image_picks_.clear();
  if (picks_label_ != nullptr) refreshInstanceTable();
}

int AnnotationPanel::pendingPairs() const {
  const size_t other = tool_ == Tool::kImagePoints ? image_picks_.size() : scene_picks_.size();
  return static_cast<int>(std::min(model_picks_.size(), other));
}

void AnnotationPanel::onImageClicked(QPointF position, Qt::MouseButton button, Qt::KeyboardModifiers modifiers) {
  if (button != Qt::LeftButton || !dataset_ || im_id_ < 0) return;
  switch (tool_) {
    case Tool::kNavigate:
      return;
    case Tool::kKeypoints:
      if (modifiers & Qt::ShiftModifier) {
        removeNearestKeypoint(position);
      } else {
        clickKeypoint(position);
      }
      return;
    case Tool::kPointPairs: {
      if (model_picks_.size() <= scene_picks_.size()) {
        showStatus("First click the model point on the selected instance in the 3D view");
        return;
      }
      const Frame* f = frame(im_id_);
      const auto world_from_cam = worldFromCam(im_id_);
      if (f == nullptr || !world_from_cam || !f->hasDepth()) {
        showError("Scene points come from a registered frame's depth");
        return;
      }
      const auto lift = annotation::liftKeypoint(f->depth_mm, f->camera.intrinsics, {position.x(), position.y()});
      if (!lift.ok()) {
        showError("No depth there: " + QString::fromStdString(lift.failure));
        return;
      }
      addScenePick(*world_from_cam * *lift.point_in_cam);
      return;
    }
    case Tool::kImagePoints:
      if (model_picks_.size() <= image_picks_.size()) {
        showStatus("First click the model point on the selected instance in the 3D view");
        return;
      }
      addImagePick({position.x(), position.y()});
      return;
  }
}

void AnnotationPanel::on3dClicked(QPointF widget_pos, Qt::MouseButton button, Qt::KeyboardModifiers) {
  if (button != Qt::LeftButton || (tool_ != Tool::kPointPairs && tool_ != Tool::kImagePoints)) return;
  const auto pick = view_3d_->pickAt(widget_pos);
  const auto cam_from_model = camFromModel(selected_instance_);
  if (!pick || !cam_from_model) return;
  const bool on_selected = pick->mesh_index >= 0 && pick->mesh_index < static_cast<int>(mesh_instances_.size()) &&
                           mesh_instances_[pick->mesh_index] == selected_instance_;
  const size_t other = tool_ == Tool::kImagePoints ? image_picks_.size() : scene_picks_.size();
  if (model_picks_.size() <= other) {
    if (!on_selected) {
      showStatus("Click on the selected instance's mesh for the model point");
      return;
    }
    addModelPick(cam_from_model->inverse() * pick->point_in_cam);
  } else if (tool_ == Tool::kPointPairs && pick->mesh_index < 0) {
    addScenePick(*worldFromCam(im_id_) * pick->point_in_cam);
  }
}

bool AnnotationPanel::fitSelectedFromPairs() {
  if (selected_instance_ == 0) {
    showError("Select an instance first");
    return false;
  }
  const size_t n = std::min(model_picks_.size(), scene_picks_.size());
  if (n < 3) {
    showError(QString("A rigid fit needs 3 or more point pairs (%1 so far)").arg(n));
    return false;
  }
  const std::vector<Eigen::Vector3d> model_points(model_picks_.begin(), model_picks_.begin() + n);
  const std::vector<Eigen::Vector3d> scene_points(scene_picks_.begin(), scene_picks_.begin() + n);
  const auto result = annotation::placeFromPointPairs(model_points, scene_points);
  if (!result.ok()) {
    showError("Point pairs: " + QString::fromStdString(result.failure));
    return false;
  }
  session_->setInstancePose(selected_instance_, result.world_from_model, annotation::Provenance::kPointPairs,
                            QString("Place #%1 from %2 point pairs").arg(selected_instance_).arg(n));
  showStatus(QString("Fitted from %1 pairs: RMSE %2 mm, %3 inliers").arg(n).arg(result.rmse, 0, 'f', 2).arg(result.inliers.size()));
  clearPicks();
  return true;
}

bool AnnotationPanel::solveSelectedPnp() {
  const auto world_from_cam = worldFromCam(im_id_);
  if (selected_instance_ == 0 || !world_from_cam) {
    showError("Select an instance in a registered frame first");
    return false;
  }
  const size_t n = std::min(model_picks_.size(), image_picks_.size());
  if (n < 4) {
    showError(QString("PnP needs 4 or more model points with their image points (%1 so far)").arg(n));
    return false;
  }
  const std::vector<Eigen::Vector3d> model_points(model_picks_.begin(), model_picks_.begin() + n);
  const std::vector<Eigen::Vector2d> pixels(image_picks_.begin(), image_picks_.begin() + n);
  const auto result = annotation::placeFromImagePoints(model_points, pixels, intrinsics_.at(im_id_), *world_from_cam);
  if (!result.ok()) {
    showError("PnP: " + QString::fromStdString(result.failure));
    return false;
  }
  session_->setInstancePose(selected_instance_, result.world_from_model, annotation::Provenance::kPnp,
                            QString("Place #%1 by PnP from %2 points").arg(selected_instance_).arg(n));
  showStatus(QString("PnP from %1 points: reprojection RMSE %2 px").arg(n).arg(result.rmse, 0, 'f', 2));
  clearPicks();
  return true;
}

bool AnnotationPanel::refineSelected(bool all_frames) {
  const auto& instances = session_->project().instances;
  const auto it = instances.find(selected_instance_);
  if (it == instances.end()) {
    showError("Select an instance first");
    return false;
  }
  std::vector<annotation::RegisteredDepth> views;
  if (all_frames) {
    views = registeredDepths();
  } else {
    const Frame* f = frame(im_id_);
    const auto world_from_cam = worldFromCam(im_id_);
    if (f != nullptr && f->hasDepth() && world_from_cam) views.push_back({im_id_, f->depth_mm, f->camera.intrinsics, *world_from_cam});
  }
  if (views.empty()) {
    showError("ICP needs a registered frame with depth");
    return false;
  }
  const auto m = model(it->second.obj_id);
  if (!m) {
    showError(QString("Object %1 has no readable model").arg(it->second.obj_id));
    return false;
  }
  const int id = selected_instance_;
  const Rigid3d start = it->second.world_from_model;
  auto fit = std::make_shared<annotation::InstanceFit>();
  return startTask(QString("ICP of instance #%1 on %2 frame(s)").arg(id).arg(views.size()),
                   [m, start, views, fit](ProgressSink* progress) {
                     progress->report("Fusing the scene points", 0, 2);
                     const annotation::OrientedCloud cloud = annotation::fuseRegisteredOrientedClouds(views);
                     progress->report("ICP", 1, 2);
                     *fit = annotation::refineInstanceWithIcp(*m, start, cloud, views);
                     progress->report("ICP", 2, 2);
                   },
                   [this, id, fit, views] {
                     if (!fit->ok()) {
                       showError("ICP: " + QString::fromStdString(fit->failure));
                       return;
                     }
                     fits_[id] = {*fit, fit->world_from_model};
                     session_->setInstancePose(id, fit->world_from_model, annotation::Provenance::kIcp,
                                               QString("ICP of #%1 on %2 frame(s)").arg(id).arg(views.size()));
                     refreshTables();
                     refreshDifferenceMap();
                     showStatus(QString("ICP: RMSE %1 mm, inliers %2%").arg(fit->rmse_mm, 0, 'f', 2)
                                    .arg(100.0 * fit->inlier_fraction, 0, 'f', 0));
                   });
}

void AnnotationPanel::nudgeSelected(int axis, double step, bool rotate) {
  const auto world_from_cam = worldFromCam(im_id_);
  const auto& instances = session_->project().instances;
  const auto it = instances.find(selected_instance_);
  if (it == instances.end() || !world_from_cam || axis < 0 || axis > 2) return;
  const auto m = model(it->second.obj_id);
  const Eigen::Vector3d direction = world_from_cam->rotation.col(axis);  // the camera's axis in the world
  Rigid3d pose = it->second.world_from_model;
  if (rotate) {
    const Eigen::Vector3d centre = pose * (m ? centreOf(*m) : Eigen::Vector3d::Zero());
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(step * M_PI / 180.0, direction).toRotationMatrix();
    pose = Rigid3d(turn * pose.rotation, turn * (pose.translation - centre) + centre);
  } else {
    pose.translation += step * direction;
  }
  const int id = selected_instance_;
  session_->apply(QString("Nudge #%1").arg(id), [&](annotation::AnnotationProject& p) {
    auto& instance = p.instances.at(id);
    instance.world_from_model = pose;
    instance.provenance = annotation::Provenance::kManual;
    instance.timestamp = annotation::timestampNow();
  }, kNudgeMergeBase + id);
}

void AnnotationPanel::setSelectedPoseNumerically(const Eigen::Vector3d& translation, const Eigen::Vector3d& euler_deg) {
  if (selected_instance_ == 0) return;
  const Eigen::Vector3d e = euler_deg * M_PI / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ())).toRotationMatrix();
  session_->setInstancePose(selected_instance_, Rigid3d(r, translation), annotation::Provenance::kManual,
                            QString("Set the pose of #%1").arg(selected_instance_));
}

void AnnotationPanel::onGizmoMoved(const Rigid3d& cam_from_model, bool final) {
  const auto world_from_cam = worldFromCam(im_id_);
  if (selected_instance_ == 0 || !world_from_cam) return;
  if (!final) {
    dragging_cam_from_model_ = cam_from_model;
    refreshImage();  // the overlay follows the drag
    return;
  }
  dragging_cam_from_model_.reset();
  // A click on the box without a drag: no edit (the widget's rounding is not a move).
  const auto current = camFromModel(selected_instance_);
  if (current && (current->translation - cam_from_model.translation).norm() < 1e-6 &&
      Eigen::AngleAxisd(current->rotation.transpose() * cam_from_model.rotation).angle() < 1e-9) {
    refreshImage();
    return;
  }
  session_->setInstancePose(selected_instance_, *world_from_cam * cam_from_model, annotation::Provenance::kManual,
                            QString("Drag #%1").arg(selected_instance_));
}

// --- import / export ------------------------------------------------------------------------

bool AnnotationPanel::importExistingAnnotations() {
  if (!dataset_) return false;
  annotation::AnnotationProject imported;
  try {
    imported = annotation::importBopScene(*dataset_, scene_id_, session_->project().reference_im_id);
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return false;
  }
  imported.dataset_root = session_->project().dataset_root;
  imported.keypoints = session_->project().keypoints;  // clicks are kept: they are work too
  imported.notes = session_->project().notes;
  session_->apply("Import the scene's BOP annotations", [&](annotation::AnnotationProject& p) { p = imported; });
  showStatus(QString("Imported %1 camera(s) and %2 instance(s)").arg(imported.cameras.size()).arg(imported.instances.size()));
  return true;
}

bool AnnotationPanel::exportScene(const QString& scene_dir) {
  if (!dataset_) return false;
  const annotation::AnnotationProject project = session_->project();
  const std::shared_ptr<Dataset> dataset = dataset_;
  const std::filesystem::path dir = scene_dir.toStdString();
  auto summary = std::make_shared<annotation::ExportSummary>();
  return startTask("Exporting the BOP scene to " + scene_dir,
                   [project, dataset, dir, summary](ProgressSink* progress) {
                     progress->report("Rendering masks and writing the scene", 0, 1);
                     *summary = annotation::exportBopScene(project, *dataset, dir);
                     progress->report("Rendering masks and writing the scene", 1, 1);
                   },
                   [this, summary, scene_dir] {
                     QString text = QString("Exported %1 frame(s), %2 ground-truth entries to %3")
                                        .arg(summary->frames).arg(summary->instances).arg(scene_dir);
                     if (!summary->unregistered.empty()) {
                       text += QString("; %1 frame(s) without a camera were written without ground truth")
                                   .arg(summary->unregistered.size());
                     }
                     showStatus(text);
                   });
}

}  // namespace lchf::widgets
