#pragma once
// Core data to VTK objects. Kept out of the view classes so other views can share them.
#include <vtkMatrix4x4.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "geometry/depth_cloud.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"


namespace lchf::widgets {

vtkSmartPointer<vtkPolyData> toPolyData(const ObjectModel& model);
vtkSmartPointer<vtkPolyData> toPolyData(const ColouredCloud& cloud);
vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Rigid3d& transform);

}  // namespace lchf::widgets
