#pragma once
// A translate/rotate gizmo for one object instance in a VtkView: VTK's box widget around the
// model's bounding box, with scaling and face moves switched off so what the user drags is a
// rigid motion. Drag the centre sphere to translate, a face to rotate. The box starts at the
// instance's pose; each drag reports the new cam_from_model (live while dragging, and once at
// the end, which is the edit to keep).
#include <QObject>
#include <QPointF>
#include <vtkSmartPointer.h>

#include "geometry/rigid3d.h"
#include "model/object_model.h"

class vtkBoxRepresentation;
class vtkBoxWidget2;

namespace lchf::widgets {

class VtkView;

class InstanceGizmo : public QObject {
  Q_OBJECT
 public:
  explicit InstanceGizmo(VtkView* view, QObject* parent = nullptr);
  ~InstanceGizmo() override;

  // Shows the box on the model at cam_from_model; hides it when `model` is null.
  void attach(const ObjectModel* model, const Rigid3d& cam_from_model);
  void detach();
  bool isAttached() const { return attached_; }
  Rigid3d camFromModel() const;  // where the box is now
  // Where the translate handle (the box centre) is drawn, in widget coordinates.
  QPointF centreHandlePos() const;

 signals:
  void moving(const Rigid3d& cam_from_model);
  void moved(const Rigid3d& cam_from_model);  // the drag ended

 private:
  VtkView* view_;
  vtkSmartPointer<vtkBoxRepresentation> representation_;
  vtkSmartPointer<vtkBoxWidget2> widget_;
  bool attached_ = false;
  Eigen::Vector3d box_centre_ = Eigen::Vector3d::Zero();  // model frame
};

}  // namespace lchf::widgets
