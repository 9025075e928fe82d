#include "instance_gizmo.h"

#include <Eigen/SVD>
#include <vtkBoxRepresentation.h>
#include <vtkBoxWidget2.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkMatrix4x4.h>
#include <vtkObjectFactory.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTransform.h>

#include "vtk_view.h"

namespace lchf::widgets {
namespace {

// The box representation with its six face handles hidden: with face moves off they would do
// nothing, and a handle that does nothing is a bug to the user. (They are protected members.)
class RigidBoxRepresentation : public vtkBoxRepresentation {
 public:
  static RigidBoxRepresentation* New();
  vtkTypeMacro(RigidBoxRepresentation, vtkBoxRepresentation)
  void hideFaceHandles() {
    for (int i = 0; i < 6; ++i) Handle[i]->VisibilityOff();
  }
};
vtkStandardNewMacro(RigidBoxRepresentation);

// The box's transform as a rigid motion: the rotation part is made orthonormal (the widget
// accumulates rounding over a drag) and any scale dropped.
Rigid3d rigidOf(vtkTransform* transform) {
  vtkMatrix4x4* m = transform->GetMatrix();
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m->GetElement(i, j);
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
  if (rotation.determinant() < 0.0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1.0;
    rotation = u * svd.matrixV().transpose();
  }
  return {rotation, Eigen::Vector3d(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3))};
}

}  // namespace

InstanceGizmo::InstanceGizmo(VtkView* view, QObject* parent) : QObject(parent), view_(view) {
  auto representation = vtkSmartPointer<RigidBoxRepresentation>::New();
  representation->hideFaceHandles();
  representation_ = representation;
  representation_->SetPlaceFactor(1.0);
  representation_->SetHandleSize(6.0);
  representation_->GetOutlineProperty()->SetColor(1.0, 1.0, 1.0);
  representation_->GetOutlineProperty()->SetLineWidth(1.5);
  representation_->GetFaceProperty()->SetOpacity(0.0);
  representation_->GetSelectedFaceProperty()->SetColor(1.0, 1.0, 0.3);
  representation_->GetSelectedFaceProperty()->SetOpacity(0.15);
  widget_ = vtkSmartPointer<vtkBoxWidget2>::New();
  widget_->SetInteractor(view->interactor());
  widget_->SetRepresentation(representation_);
  widget_->ScalingEnabledOff();
  widget_->MoveFacesEnabledOff();
  widget_->TranslationEnabledOn();
  widget_->RotationEnabledOn();

  auto forward = [](vtkObject*, unsigned long event_id, void* client_data, void*) {
    auto* self = static_cast<InstanceGizmo*>(client_data);
    const Rigid3d pose = self->camFromModel();
    if (event_id == vtkCommand::InteractionEvent) emit self->moving(pose);
    if (event_id == vtkCommand::EndInteractionEvent) emit self->moved(pose);
  };
  vtkNew<vtkCallbackCommand> callback;
  callback->SetClientData(this);
  callback->SetCallback(forward);
  widget_->AddObserver(vtkCommand::InteractionEvent, callback);
  widget_->AddObserver(vtkCommand::EndInteractionEvent, callback);
}

InstanceGizmo::~InstanceGizmo() { widget_->Off(); }

void InstanceGizmo::attach(const ObjectModel* model, const Rigid3d& cam_from_model) {
  if (model == nullptr || model->vertices.empty()) {
    detach();
    return;
  }
  const Eigen::Vector3f lo = model->bboxMin(), size = model->bboxSize();
  double bounds[6] = {lo.x(), lo.x() + size.x(), lo.y(), lo.y() + size.y(), lo.z(), lo.z() + size.z()};
  box_centre_ = model->bboxCentre().cast<double>();
  widget_->SetCurrentRenderer(view_->renderer());
  representation_->SetRenderer(view_->renderer());
  representation_->PlaceWidget(bounds);
  vtkNew<vtkTransform> transform;
  vtkNew<vtkMatrix4x4> m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m->SetElement(i, j, cam_from_model.rotation(i, j));
    m->SetElement(i, 3, cam_from_model.translation(i));
  }
  transform->SetMatrix(m);
  representation_->SetTransform(transform);
  if (!attached_) widget_->On();
  attached_ = true;
  view_->requestRender();
}

void InstanceGizmo::detach() {
  if (attached_) widget_->Off();
  attached_ = false;
  view_->requestRender();
}

Rigid3d InstanceGizmo::camFromModel() const {
  vtkNew<vtkTransform> transform;
  representation_->GetTransform(transform);
  return rigidOf(transform);
}

QPointF InstanceGizmo::centreHandlePos() const {
  const Eigen::Vector3d centre = camFromModel() * box_centre_;
  return view_->widgetPosOfWorld(centre.x(), centre.y(), centre.z());
}

}  // namespace lchf::widgets
