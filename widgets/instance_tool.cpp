// The Instances tab (instance_tool.h).
#include "instance_tool.h"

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
#include "annotation_session.h"
#include "table_cell.h"
#include "util/error.h"

namespace lchf::widgets {
namespace {

Eigen::Vector3d centreOf(const ObjectModel& model) { return model.bboxCentre().cast<double>(); }

constexpr int kNudgeMergeBase = 1000;  // merge key of nudges: base + instance id

}  // namespace

InstanceTool::InstanceTool(AnnotationContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  auto* layout = new QVBoxLayout(this);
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
  table_ = new QTableWidget(0, 5);
  table_->setHorizontalHeaderLabels({"Instance", "Object", "From", "ICP RMSE mm", "Inliers"});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->verticalHeader()->setVisible(false);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setToolTip("Instances live in the world and are projected into every registered frame");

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
  layout->addWidget(table_, 1);
  layout->addWidget(picks_label_);
  layout->addLayout(pick_row);
  layout->addLayout(icp_row);
  layout->addLayout(pose);
  layout->addWidget(fused_cloud_);
  layout->addWidget(fit_label_);
  layout->addLayout(io_row);

  connect(add, &QPushButton::clicked, this, [this] {
    if (object_combo_->currentIndex() >= 0) this->add(object_combo_->currentData().toInt());
  });
  connect(duplicate, &QPushButton::clicked, this, &InstanceTool::duplicateSelected);
  connect(add_model, &QPushButton::clicked, this, [this] {
    if (!context_.dataset()) return;
    const QString file = QFileDialog::getOpenFileName(this, "Add Object Model", QString(),
                                                      "Meshes (*.ply *.obj *.stl *.off *.gltf *.glb *.fbx *.dae);;All files (*)");
    if (file.isEmpty()) return;
    bool ok = false;
    const double scale = QInputDialog::getDouble(this, "Units of the mesh", "Millimetres per mesh unit (1000 for metres):",
                                                 1.0, 1e-6, 1e6, 3, &ok);
    if (ok) emit addObjectModelRequested(file, scale);
  });
  connect(remove, &QPushButton::clicked, this, &InstanceTool::removeSelected);
  // Through the panel: selecting also redraws the views and moves the gizmo.
  connect(table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { context_.selectInstance(table_->item(row, 0)->data(Qt::UserRole).toInt()); });
  connect(fit_pairs, &QPushButton::clicked, this, &InstanceTool::fitFromPairs);
  connect(pnp, &QPushButton::clicked, this, &InstanceTool::solvePnp);
  connect(clear, &QPushButton::clicked, this, &InstanceTool::clearPicks);
  connect(icp_frame, &QPushButton::clicked, this, [this] { refine(false); });
  connect(icp_all, &QPushButton::clicked, this, [this] { refine(true); });
  connect(set_pose, &QPushButton::clicked, this, [this] {
    setPoseNumerically({pose_fields_[0]->value(), pose_fields_[1]->value(), pose_fields_[2]->value()},
                               {pose_fields_[3]->value(), pose_fields_[4]->value(), pose_fields_[5]->value()});
  });
  connect(fused_cloud_, &QCheckBox::toggled, this, [this] { context_.refreshViews(); });
  connect(import, &QPushButton::clicked, this, &InstanceTool::importExisting);
  connect(export_button, &QPushButton::clicked, this, [this] {
    if (!context_.dataset()) return;
    const QString dir = QFileDialog::getExistingDirectory(
        this, "Export BOP Scene To (the scene's own folder overwrites its annotations)",
        QString::fromStdString(context_.dataset()->scene(context_.sceneId())->layout.dir.string()));
    if (!dir.isEmpty()) exportScene(dir);
  });
  connect(save_button, &QPushButton::clicked, this, &InstanceTool::saveRequested);
}

bool InstanceTool::fusedCloud() const { return fused_cloud_->isChecked(); }
void InstanceTool::showFit(const QString& text) { fit_label_->setText(text); }
double InstanceTool::nudgeStep() const { return fine_step_->value(); }

void InstanceTool::objectsChanged(int select_obj_id) {
  object_combo_->clear();
  if (const auto dataset = context_.dataset()) {
    for (int obj_id : dataset->objectIds()) object_combo_->addItem(QString("obj %1").arg(obj_id), obj_id);
  }
  if (select_obj_id != 0) object_combo_->setCurrentIndex(object_combo_->findData(select_obj_id));
}

void InstanceTool::reset() {
  fits_.clear();
  selected_ = 0;
  objectsChanged();
  clearPicks();
}

void InstanceTool::projectChanged() {
  if (selected_ != 0 && !context_.session()->project().instances.contains(selected_)) selected_ = 0;
}

void InstanceTool::refresh() {
  table_->setRowCount(0);
  for (const auto& [id, instance] : context_.session()->project().instances) {
    const int row = table_->rowCount();
    table_->insertRow(row);
    auto* name =readOnlyCell(QString("#%1").arg(id));
    const cv::Vec3b c = context_.instanceColour(id);
    name->setForeground(QColor(c[2], c[1], c[0]));
    name->setData(Qt::UserRole, id);
    table_->setItem(row, 0, name);
    table_->setItem(row, 1,readOnlyCell(QString::number(instance.obj_id)));
    table_->setItem(row, 2,readOnlyCell(annotation::provenanceName(instance.provenance)));
    const auto fit = fitOf(id);
    table_->setItem(row, 3,readOnlyCell(fit ? QString::number(fit->rmse_mm, 'f', 2) : "-"));
    table_->setItem(row, 4,readOnlyCell(fit ? QString("%1%").arg(100.0 * fit->inlier_fraction, 0, 'f', 0) : "-"));
    if (id == selected_) table_->selectRow(row);
  }
  const int needed = context_.tool() == AnnotationTool::kImagePoints ? static_cast<int>(image_picks_.size()) : static_cast<int>(scene_picks_.size());
  QString text = QString("Picks: %1 model point(s), %2 %3").arg(model_picks_.size()).arg(needed)
                     .arg(context_.tool() == AnnotationTool::kImagePoints ? "image point(s)" : "scene point(s)");
  if (context_.tool() == AnnotationTool::kPointPairs || context_.tool() == AnnotationTool::kImagePoints) {
    const bool want_model = static_cast<int>(model_picks_.size()) <= needed;
    text += want_model ? " - next: click the selected instance's mesh in the 3D view"
                       : (context_.tool() == AnnotationTool::kImagePoints ? " - next: click where that point is seen in the image"
                                                      : " - next: click that point in the scene (image or 3D cloud)");
  }
  picks_label_->setText(text);
  refreshPoseFields();
}

void InstanceTool::refreshPoseFields() {
  const auto& instances = context_.session()->project().instances;
  const auto it = instances.find(selected_);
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

std::optional<annotation::InstanceFit> InstanceTool::fitOf(int instance_id) const {
  const auto record = fits_.find(instance_id);
  const auto& instances = context_.session()->project().instances;
  const auto instance = instances.find(instance_id);
  if (record == fits_.end() || instance == instances.end()) return std::nullopt;
  // A fit describes the pose it was computed for; after a move it no longer applies.
  if (!annotation::sameTransform(record->second.world_from_model, instance->second.world_from_model)) return std::nullopt;
  return record->second.fit;
}

int InstanceTool::add(int obj_id) {
  const auto world_from_cam = context_.worldFromCam(context_.currentImId());
  const Frame* f = context_.currentImId() >= 0 ? context_.frame(context_.currentImId()) : nullptr;
  if (!world_from_cam || f == nullptr) {
    context_.showError("Register this frame first: instances are placed in the world");
    return 0;
  }
  const auto m = context_.model(obj_id);
  if (!m) {
    context_.showError(QString("Object %1 has no readable model in %2").arg(obj_id).arg(QString::fromStdString(context_.dataset()->modelsDir().string())));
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
  const int id = context_.session()->addInstance({obj_id, *world_from_cam * cam_from_model, annotation::Provenance::kManual,
                                        annotation::timestampNow()});
  context_.selectInstance(id);
  return id;
}

void InstanceTool::select(int instance_id) {
  selected_ = context_.session()->project().instances.contains(instance_id) ? instance_id : 0;
  clearPicks();  // and the table, the picks and the pose fields shown again
}

void InstanceTool::removeSelected() {
  if (selected_ == 0) return;
  context_.session()->removeInstance(selected_);
}

int InstanceTool::duplicateSelected() {
  const auto& instances = context_.session()->project().instances;
  const auto it = instances.find(selected_);
  if (it == instances.end()) return 0;
  annotation::ObjectInstance copy = it->second;
  const auto m = context_.model(copy.obj_id);
  const auto world_from_cam = context_.worldFromCam(context_.currentImId());
  const double aside = m ? 0.5 * m->diameter() : 50.0;
  const Eigen::Vector3d right = world_from_cam ? Eigen::Vector3d(world_from_cam->rotation.col(0)) : Eigen::Vector3d::UnitX();
  copy.world_from_model.translation += aside * right;
  copy.provenance = annotation::Provenance::kPropagated;
  copy.timestamp = annotation::timestampNow();
  const int id = context_.session()->addInstance(copy);
  context_.selectInstance(id);
  return id;
}

void InstanceTool::addModelPick(const Eigen::Vector3d& point_in_model) {
  model_picks_.push_back(point_in_model);
  refresh();
  context_.refreshImage();
}

void InstanceTool::addScenePick(const Eigen::Vector3d& point_in_world) {
  scene_picks_.push_back(point_in_world);
  refresh();
  context_.refreshImage();
}

void InstanceTool::addImagePick(const Eigen::Vector2d& pixel) {
  image_picks_.push_back(pixel);
  refresh();
  context_.refreshImage();
}

void InstanceTool::clearPicks() {
  model_picks_.clear();
  scene_picks_.clear();
  image_picks_.clear();
  refresh();
}

int InstanceTool::pendingPairs() const {
  const size_t other = context_.tool() == AnnotationTool::kImagePoints ? image_picks_.size() : scene_picks_.size();
  return static_cast<int>(std::min(model_picks_.size(), other));
}

bool InstanceTool::fitFromPairs() {
  if (selected_ == 0) {
    context_.showError("Select an instance first");
    return false;
  }
  const size_t n = std::min(model_picks_.size(), scene_picks_.size());
  if (n < 3) {
    context_.showError(QString("A rigid fit needs 3 or more point pairs (%1 so far)").arg(n));
    return false;
  }
  const std::vector<Eigen::Vector3d> model_points(model_picks_.begin(), model_picks_.begin() + n);
  const std::vector<Eigen::Vector3d> scene_points(scene_picks_.begin(), scene_picks_.begin() + n);
  const auto result = annotation::placeFromPointPairs(model_points, scene_points);
  if (!result.ok()) {
    context_.showError("Point pairs: " + QString::fromStdString(result.failure));
    return false;
  }
  context_.session()->setInstancePose(selected_, result.world_from_model, annotation::Provenance::kPointPairs,
                            QString("Place #%1 from %2 point pairs").arg(selected_).arg(n));
  context_.showStatus(QString("Fitted from %1 pairs: RMSE %2 mm, %3 inliers").arg(n).arg(result.rmse, 0, 'f', 2).arg(result.inliers.size()));
  clearPicks();
  return true;
}

bool InstanceTool::solvePnp() {
  const auto world_from_cam = context_.worldFromCam(context_.currentImId());
  if (selected_ == 0 || !world_from_cam) {
    context_.showError("Select an instance in a registered frame first");
    return false;
  }
  const size_t n = std::min(model_picks_.size(), image_picks_.size());
  if (n < 4) {
    context_.showError(QString("PnP needs 4 or more model points with their image points (%1 so far)").arg(n));
    return false;
  }
  const std::vector<Eigen::Vector3d> model_points(model_picks_.begin(), model_picks_.begin() + n);
  const std::vector<Eigen::Vector2d> pixels(image_picks_.begin(), image_picks_.begin() + n);
  const auto result = annotation::placeFromImagePoints(model_points, pixels, context_.frameIntrinsics().at(context_.currentImId()), *world_from_cam);
  if (!result.ok()) {
    context_.showError("PnP: " + QString::fromStdString(result.failure));
    return false;
  }
  context_.session()->setInstancePose(selected_, result.world_from_model, annotation::Provenance::kPnp,
                            QString("Place #%1 by PnP from %2 points").arg(selected_).arg(n));
  context_.showStatus(QString("PnP from %1 points: reprojection RMSE %2 px").arg(n).arg(result.rmse, 0, 'f', 2));
  clearPicks();
  return true;
}

bool InstanceTool::refine(bool all_frames) {
  const auto& instances = context_.session()->project().instances;
  const auto it = instances.find(selected_);
  if (it == instances.end()) {
    context_.showError("Select an instance first");
    return false;
  }
  std::vector<annotation::RegisteredDepth> views;
  if (all_frames) {
    views = context_.registeredDepths();
  } else {
    const Frame* f = context_.frame(context_.currentImId());
    const auto world_from_cam = context_.worldFromCam(context_.currentImId());
    if (f != nullptr && f->hasDepth() && world_from_cam) views.push_back({context_.currentImId(), f->depth_mm, f->camera.intrinsics, *world_from_cam});
  }
  if (views.empty()) {
    context_.showError("ICP needs a registered frame with depth");
    return false;
  }
  const auto m = context_.model(it->second.obj_id);
  if (!m) {
    context_.showError(QString("Object %1 has no readable model").arg(it->second.obj_id));
    return false;
  }
  const int id = selected_;
  const Rigid3d start = it->second.world_from_model;
  auto fit = std::make_shared<annotation::InstanceFit>();
  return context_.startTask(QString("ICP of instance #%1 on %2 frame(s)").arg(id).arg(views.size()),
                   [m, start, views, fit](ProgressSink* progress) {
                     progress->report("Fusing the scene points", 0, 2);
                     const annotation::OrientedCloud cloud = annotation::fuseRegisteredOrientedClouds(views);
                     progress->report("ICP", 1, 2);
                     *fit = annotation::refineInstanceWithIcp(*m, start, cloud, views);
                     progress->report("ICP", 2, 2);
                   },
                   [this, id, fit, views] {
                     if (!fit->ok()) {
                       context_.showError("ICP: " + QString::fromStdString(fit->failure));
                       return;
                     }
                     fits_[id] = {*fit, fit->world_from_model};
                     context_.session()->setInstancePose(id, fit->world_from_model, annotation::Provenance::kIcp,
                                               QString("ICP of #%1 on %2 frame(s)").arg(id).arg(views.size()));
                     refresh();
                     context_.refreshViews();
                     context_.showStatus(QString("ICP: RMSE %1 mm, inliers %2%").arg(fit->rmse_mm, 0, 'f', 2)
                                    .arg(100.0 * fit->inlier_fraction, 0, 'f', 0));
                   });
}

void InstanceTool::nudge(int axis, double step, bool rotate) {
  const auto world_from_cam = context_.worldFromCam(context_.currentImId());
  const auto& instances = context_.session()->project().instances;
  const auto it = instances.find(selected_);
  if (it == instances.end() || !world_from_cam || axis < 0 || axis > 2) return;
  const auto m = context_.model(it->second.obj_id);
  const Eigen::Vector3d direction = world_from_cam->rotation.col(axis);  // the camera's axis in the world
  Rigid3d pose = it->second.world_from_model;
  if (rotate) {
    const Eigen::Vector3d centre = pose * (m ? centreOf(*m) : Eigen::Vector3d::Zero());
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(step * M_PI / 180.0, direction).toRotationMatrix();
    pose = Rigid3d(turn * pose.rotation, turn * (pose.translation - centre) + centre);
  } else {
    pose.translation += step * direction;
  }
  const int id = selected_;
  context_.session()->apply(QString("Nudge #%1").arg(id), [&](annotation::AnnotationProject& p) {
    auto& instance = p.instances.at(id);
    instance.world_from_model = pose;
    instance.provenance = annotation::Provenance::kManual;
    instance.timestamp = annotation::timestampNow();
  }, kNudgeMergeBase + id);
}

void InstanceTool::setPoseNumerically(const Eigen::Vector3d& translation, const Eigen::Vector3d& euler_deg) {
  if (selected_ == 0) return;
  const Eigen::Vector3d e = euler_deg * M_PI / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ())).toRotationMatrix();
  context_.session()->setInstancePose(selected_, Rigid3d(r, translation), annotation::Provenance::kManual,
                            QString("Set the pose of #%1").arg(selected_));
}

bool InstanceTool::importExisting() {
  const auto dataset = context_.dataset();
  if (!dataset) return false;
  annotation::AnnotationProject imported;
  try {
    imported = annotation::importBopScene(*dataset, context_.sceneId(), context_.session()->project().reference_im_id);
  } catch (const DataError& e) {
    context_.showError(QString::fromStdString(e.what()));
    return false;
  }
  imported.dataset_root = context_.session()->project().dataset_root;
  imported.keypoints = context_.session()->project().keypoints;  // clicks are kept: they are work too
  imported.notes = context_.session()->project().notes;
  context_.session()->apply("Import the scene's BOP annotations", [&](annotation::AnnotationProject& p) { p = imported; });
  context_.showStatus(QString("Imported %1 camera(s) and %2 instance(s)").arg(imported.cameras.size()).arg(imported.instances.size()));
  return true;
}

bool InstanceTool::exportScene(const QString& scene_dir) {
  if (!context_.dataset()) return false;
  const annotation::AnnotationProject project = context_.session()->project();
  const std::shared_ptr<Dataset> dataset = context_.dataset();
  const std::filesystem::path dir = scene_dir.toStdString();
  auto summary = std::make_shared<annotation::ExportSummary>();
  return context_.startTask("Exporting the BOP scene to " + scene_dir,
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
                     context_.showStatus(text);
                   });
}

}  // namespace lchf::widgets
