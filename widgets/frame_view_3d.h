#pragma once
// The 3D view of one frame, in that frame's camera coordinates (OpenCV convention, mm): the
// back-projected point cloud coloured by RGB and object meshes at their cam_from_model poses.
#include <QWidget>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <vtkSmartPointer.h>

#include "geometry/depth_cloud.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"

class vtkActor;
class vtkPolyData;

namespace lchf::widgets {

class VtkView;

struct PlacedMesh {
  std::shared_ptr<const ObjectModel> model;
  Rigid3d cam_from_model;
  cv::Vec3b colour_bgr;
  bool visible = true;
  double opacity = 0.85;
  bool wireframe = false;  // e.g. ground truth beside detections
};

class FrameView3d : public QWidget {
  Q_OBJECT
 public:
  explicit FrameView3d(QWidget* parent = nullptr);

  void setCloud(const ColouredCloud& cloud);
  void setMeshes(const std::vector<PlacedMesh>& meshes);
  void setMeshVisible(size_t index, bool visible);
  // Looks from the camera centre along +z with y down, framing what is shown.
  void resetView();
  VtkView* vtkView() const { return view_; }

  // What is under a widget position: the nearest visible mesh surface, else the nearest cloud
  // point within a few pixels. Camera frame, mm.
  struct Pick {
    Eigen::Vector3d point_in_cam;
    int mesh_index = -1;  // into the meshes given to setMeshes; -1: the point cloud
  };
  std::optional<Pick> pickAt(QPointF widget_pos) const;
  // Widget position where a camera-frame point is drawn (for tests and handles).
  QPointF widgetPosOf(const Eigen::Vector3d& point_in_cam) const;
  size_t pointCount() const { return point_count_; }

 private:
  VtkView* view_ = nullptr;
  vtkActor* cloud_actor_ = nullptr;  // owned by the renderer
  std::vector<vtkActor*> mesh_actors_;
  // VTK polydata per model, so stepping through frames does not rebuild meshes.
  std::map<std::shared_ptr<const ObjectModel>, vtkSmartPointer<vtkPolyData>> mesh_cache_;
  size_t point_count_ = 0;
};

}  // namespace lchf::widgets
