#include "frame_view_3d.h"

#include <QVBoxLayout>
#include <algorithm>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkPointPicker.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>

#include "vtk_conversions.h"
#include "vtk_view.h"

namespace lchf::widgets {

FrameView3d::FrameView3d(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  view_ = new VtkView(this);
  layout->addWidget(view_);
  view_->renderer()->SetBackground(0.12, 0.13, 0.15);
  view_->renderer()->SetBackground2(0.28, 0.30, 0.34);
  view_->renderer()->GradientBackgroundOn();
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetPointSize(2.0f);
  actor->GetProperty()->LightingOff();
  view_->renderer()->AddActor(actor);
  cloud_actor_ = actor;
}

void FrameView3d::setCloud(const ColouredCloud& cloud) {
  auto* mapper = vtkPolyDataMapper::SafeDownCast(cloud_actor_->GetMapper());
  mapper->SetInputData(toPolyData(cloud));
  mapper->SetScalarVisibility(!cloud.colours.empty());
  mapper->SetColorModeToDirectScalars();
  point_count_ = cloud.points.size();
  view_->requestRender();
}

void FrameView3d::setMeshes(const std::vector<PlacedMesh>& meshes) {
  // Actors are reused where the model is the same: a new mapper would upload its mesh to the
  // GPU again, which is most of a redraw when stepping through detections.
  std::vector<vtkActor*> keep;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const PlacedMesh& placed = meshes[i];
    auto& poly = mesh_cache_[placed.model];
    if (!poly) poly = toPolyData(*placed.model);
    vtkActor* actor = nullptr;
    if (i < mesh_actors_.size() && vtkPolyDataMapper::SafeDownCast(mesh_actors_[i]->GetMapper())->GetInput() == poly) {
      actor = mesh_actors_[i];
    } else {
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputData(poly);
      mapper->ScalarVisibilityOff();
      // The meshes lie on the measured points they explain: pull their polygons towards the
      // camera in the depth test so they are not lost in the cloud.
      mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-6.0, -60.0);
      vtkNew<vtkActor> created;
      created->SetMapper(mapper);
      view_->renderer()->AddActor(created);
      actor = created;
    }
    actor->SetUserMatrix(toVtkMatrix(placed.cam_from_model));
    actor->GetProperty()->SetColor(placed.colour_bgr[2] / 255.0, placed.colour_bgr[1] / 255.0, placed.colour_bgr[0] / 255.0);
    actor->GetProperty()->SetOpacity(placed.opacity);
    if (placed.wireframe) {
      actor->GetProperty()->SetRepresentationToWireframe();
      actor->GetProperty()->LightingOff();
    } else {
      actor->GetProperty()->SetRepresentationToSurface();
      actor->GetProperty()->LightingOn();
    }
    actor->SetVisibility(placed.visible);
    keep.push_back(actor);
  }
  for (vtkActor* actor : mesh_actors_) {
    if (std::find(keep.begin(), keep.end(), actor) == keep.end()) view_->renderer()->RemoveActor(actor);
  }
  mesh_actors_ = keep;
  view_->requestRender();
}

void FrameView3d::setMeshVisible(size_t index, bool visible) {
  if (index < mesh_actors_.size()) {
    mesh_actors_[index]->SetVisibility(visible);
    view_->requestRender();
  }
}

std::optional<FrameView3d::Pick> FrameView3d::pickAt(QPointF widget_pos) const {
  const QPointF d = view_->toDisplay(widget_pos);
  vtkNew<vtkCellPicker> surface;
  surface->SetTolerance(0.0005);
  surface->PickFromListOn();
  for (vtkActor* actor : mesh_actors_) {
    if (actor->GetVisibility()) surface->AddPickList(actor);
  }
  if (surface->Pick(d.x(), d.y(), 0.0, view_->renderer()) != 0 && surface->GetActor() != nullptr) {
    const auto it = std::find(mesh_actors_.begin(), mesh_actors_.end(), surface->GetActor());
    const double* p = surface->GetPickPosition();
    if (it != mesh_actors_.end()) return Pick{{p[0], p[1], p[2]}, static_cast<int>(it - mesh_actors_.begin())};
  }
  if (point_count_ == 0) return std::nullopt;
  vtkNew<vtkPointPicker> point;
  point->SetTolerance(0.004);  // of the window diagonal: a few pixels
  point->PickFromListOn();
  point->AddPickList(cloud_actor_);
  if (point->Pick(d.x(), d.y(), 0.0, view_->renderer()) != 0 && point->GetPointId() >= 0) {
    const double* p = point->GetPickPosition();
    return Pick{{p[0], p[1], p[2]}, -1};
  }
  return std::nullopt;
}

QPointF FrameView3d::widgetPosOf(const Eigen::Vector3d& p) const { return view_->widgetPosOfWorld(p.x(), p.y(), p.z()); }

void FrameView3d::resetView() {
  vtkCamera* camera = view_->renderer()->GetActiveCamera();
  camera->SetPosition(0, 0, 0);
  camera->SetFocalPoint(0, 0, 1000);
  camera->SetViewUp(0, -1, 0);
  // Frame the objects when there are any (a table or a bin would otherwise fill the view and
  // leave the objects tiny), else everything.
  double bounds[6] = {1e30, -1e30, 1e30, -1e30, 1e30, -1e30};
  bool any = false;
  for (vtkActor* actor : mesh_actors_) {
    if (!actor->GetVisibility()) continue;
    const double* b = actor->GetBounds();
    for (int i = 0; i < 3; ++i) {
      bounds[2 * i] = std::min(bounds[2 * i], b[2 * i]);
      bounds[2 * i + 1] = std::max(bounds[2 * i + 1], b[2 * i + 1]);
    }
    any = true;
  }
  if (any) {
    view_->renderer()->ResetCamera(bounds);
  } else {
    view_->renderer()->ResetCamera();
  }
  view_->renderer()->ResetCameraClippingRange();
  view_->requestRender();
}

}  // namespace lchf::widgets
