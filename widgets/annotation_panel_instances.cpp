// The annotation panel's instances: the Instances tab (instance_tool.h) does the work; here
// are the clicks of the pick tools routed to it, the gizmo's drag, adding an object model to
// the dataset, and the panel's own entry points to the tool (the tests and shortcuts call them).
#include <QTableWidget>

#include "annotation/keypoint_lift.h"
#include "annotation_panel.h"
#include "annotation_session.h"
#include "dataset/add_model.h"
#include "frame_view_3d.h"
#include "util/error.h"

namespace lchf::widgets {

int AnnotationPanel::addInstance(int obj_id) { return instances_->add(obj_id); }
void AnnotationPanel::selectInstance(int instance_id) {
  instances_->select(instance_id);
  refreshViews();
}
int AnnotationPanel::selectedInstance() const { return instances_->selected(); }
void AnnotationPanel::removeSelectedInstance() { instances_->removeSelected(); }
int AnnotationPanel::duplicateSelectedInstance() { return instances_->duplicateSelected(); }
void AnnotationPanel::addModelPick(const Eigen::Vector3d& point_in_model) { instances_->addModelPick(point_in_model); }
void AnnotationPanel::addScenePick(const Eigen::Vector3d& point_in_world) { instances_->addScenePick(point_in_world); }
void AnnotationPanel::addImagePick(const Eigen::Vector2d& pixel) { instances_->addImagePick(pixel); }
void AnnotationPanel::clearPicks() { instances_->clearPicks(); }
int AnnotationPanel::pendingPairs() const { return instances_->pendingPairs(); }
const std::vector<Eigen::Vector3d>& AnnotationPanel::modelPicks() const { return instances_->modelPicks(); }
bool AnnotationPanel::fitSelectedFromPairs() { return instances_->fitFromPairs(); }
bool AnnotationPanel::solveSelectedPnp() { return instances_->solvePnp(); }
bool AnnotationPanel::refineSelected(bool all_frames) { return instances_->refine(all_frames); }
void AnnotationPanel::nudgeSelected(int axis, double step, bool rotate) { instances_->nudge(axis, step, rotate); }
void AnnotationPanel::setSelectedPoseNumerically(const Eigen::Vector3d& translation, const Eigen::Vector3d& euler_deg) {
  instances_->setPoseNumerically(translation, euler_deg);
}
std::optional<annotation::InstanceFit> AnnotationPanel::fitOf(int instance_id) const { return instances_->fitOf(instance_id); }
bool AnnotationPanel::importExistingAnnotations() { return instances_->importExisting(); }
bool AnnotationPanel::exportScene(const QString& scene_dir) { return instances_->exportScene(scene_dir); }
QTableWidget* AnnotationPanel::instanceTable() const { return instances_->table(); }

int AnnotationPanel::addObjectModel(const QString& mesh_file, double scale_to_mm) {
  if (!dataset_) return 0;
  try {
    const int obj_id = addModelToDataset(*dataset_, mesh_file.toStdString(), {0, scale_to_mm});
    dataset_ = Dataset::open(dataset_->root(), dataset_->split());  // sees the new object
    instances_->objectsChanged(obj_id);
    showStatus(QString("Added %1 as object %2").arg(mesh_file).arg(obj_id));
    return obj_id;
  } catch (const DataError& e) {
    showError(QString::fromStdString(e.what()));
    return 0;
  }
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
      if (instances_->modelPicks().size() <= instances_->scenePicks().size()) {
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
      instances_->addScenePick(*world_from_cam * *lift.point_in_cam);
      return;
    }
    case Tool::kImagePoints:
      if (instances_->modelPicks().size() <= instances_->imagePicks().size()) {
        showStatus("First click the model point on the selected instance in the 3D view");
        return;
      }
      instances_->addImagePick({position.x(), position.y()});
      return;
  }
}

void AnnotationPanel::on3dClicked(QPointF widget_pos, Qt::MouseButton button, Qt::KeyboardModifiers) {
  if (button != Qt::LeftButton || (tool_ != Tool::kPointPairs && tool_ != Tool::kImagePoints)) return;
  const auto pick = view_3d_->pickAt(widget_pos);
  const int selected = instances_->selected();
  const auto cam_from_model = camFromModel(selected);
  if (!pick || !cam_from_model) return;
  const bool on_selected = pick->mesh_index >= 0 && pick->mesh_index < static_cast<int>(mesh_instances_.size()) &&
                           mesh_instances_[pick->mesh_index] == selected;
  const size_t other = tool_ == Tool::kImagePoints ? instances_->imagePicks().size() : instances_->scenePicks().size();
  if (instances_->modelPicks().size() <= other) {
    if (!on_selected) {
      showStatus("Click on the selected instance's mesh for the model point");
      return;
    }
    instances_->addModelPick(cam_from_model->inverse() * pick->point_in_cam);
  } else if (tool_ == Tool::kPointPairs && pick->mesh_index < 0) {
    instances_->addScenePick(*worldFromCam(im_id_) * pick->point_in_cam);
  }
}

void AnnotationPanel::onGizmoMoved(const Rigid3d& cam_from_model, bool final) {
  const auto world_from_cam = worldFromCam(im_id_);
  const int selected = instances_->selected();
  if (selected == 0 || !world_from_cam) return;
  if (!final) {
    dragging_cam_from_model_ = cam_from_model;
    refreshImage();  // the overlay follows the drag
    return;
  }
  dragging_cam_from_model_.reset();
  // A click on the box without a drag: no edit (the widget's rounding is not a move).
  const auto current = camFromModel(selected);
  if (current && (current->translation - cam_from_model.translation).norm() < 1e-6 &&
      Eigen::AngleAxisd(current->rotation.transpose() * cam_from_model.rotation).angle() < 1e-9) {
    refreshImage();
    return;
  }
  session_->setInstancePose(selected, *world_from_cam * cam_from_model, annotation::Provenance::kManual,
                            QString("Drag #%1").arg(selected));
}

}  // namespace lchf::widgets
