#pragma once
// The annotation panel's Instances tab: add, select, remove and duplicate object instances;
// place the selected one by point pairs or PnP from the picks, by numbers or nudges; refine it
// by ICP on this frame or on every registered frame; import the scene's BOP annotations and
// export the scene. Instances live in the world (the project, edited through the session,
// undoable); the panel draws them, routes the clicks of the pick tools here and moves the
// selected one with the gizmo.
#include <Eigen/Core>
#include <QWidget>
#include <array>
#include <map>
#include <optional>
#include <vector>

#include "annotation/instance_placement.h"
#include "annotation_context.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace lchf::widgets {

class InstanceTool : public QWidget {
  Q_OBJECT
 public:
  explicit InstanceTool(AnnotationContext& context, QWidget* parent = nullptr);

  int selected() const { return selected_; }
  void select(int instance_id);  // clears the picks
  int add(int obj_id);           // at the measured surface in the middle of the shown frame
  void removeSelected();
  int duplicateSelected();

  // Point pairs / image points of the pick tools, for the selected instance.
  void addModelPick(const Eigen::Vector3d& point_in_model);
  void addScenePick(const Eigen::Vector3d& point_in_world);
  void addImagePick(const Eigen::Vector2d& pixel);
  void clearPicks();
  int pendingPairs() const;
  const std::vector<Eigen::Vector3d>& modelPicks() const { return model_picks_; }
  const std::vector<Eigen::Vector3d>& scenePicks() const { return scene_picks_; }
  const std::vector<Eigen::Vector2d>& imagePicks() const { return image_picks_; }
  bool fitFromPairs();
  bool solvePnp();
  bool refine(bool all_frames);  // ICP in the background
  // axis 0..2 in the shown camera's frame; mm, or degrees about the instance's centre.
  void nudge(int axis, double step, bool rotate);
  double nudgeStep() const;
  void setPoseNumerically(const Eigen::Vector3d& translation_world_mm, const Eigen::Vector3d& euler_xyz_deg);
  std::optional<annotation::InstanceFit> fitOf(int instance_id) const;  // of the last ICP, while the pose is its

  bool importExisting();
  bool exportScene(const QString& scene_dir);  // in the background

  bool fusedCloud() const;            // the 3D view shows the fused cloud of all registered frames
  void showFit(const QString& text);  // the selected instance's fit in the shown frame (the views measure it)
  void objectsChanged(int select_obj_id = 0);  // the dataset's objects changed: the menu again
  void reset();           // a new scene
  void projectChanged();  // the selection, if it is gone
  void refresh();         // the table, the picks and the pose fields

  QTableWidget* table() const { return table_; }

 signals:
  void addObjectModelRequested(const QString& mesh_file, double scale_to_mm);
  void saveRequested();
  void fusedCloudToggled();

 private:
  void refreshPoseFields();

  AnnotationContext& context_;
  int selected_ = 0;
  struct FitRecord {
    annotation::InstanceFit fit;
    Rigid3d world_from_model;  // the pose it describes: stale once the pose changes
  };
  std::map<int, FitRecord> fits_;
  std::vector<Eigen::Vector3d> model_picks_;
  std::vector<Eigen::Vector3d> scene_picks_;
  std::vector<Eigen::Vector2d> image_picks_;
  QComboBox* object_combo_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* picks_label_ = nullptr;
  QLabel* fit_label_ = nullptr;
  QCheckBox* fused_cloud_ = nullptr;
  QDoubleSpinBox* fine_step_ = nullptr;
  std::array<QDoubleSpinBox*, 6> pose_fields_{};
};

}  // namespace lchf::widgets
