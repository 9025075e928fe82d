#include "vtk_conversions.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

namespace lchf::widgets {

vtkSmartPointer<vtkPolyData> toPolyData(const ObjectModel& model) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(model.vertices.size()));
  for (size_t i = 0; i < model.vertices.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), model.vertices[i].x(), model.vertices[i].y(), model.vertices[i].z());
  }
  vtkNew<vtkCellArray> polys;
  for (const auto& f : model.faces) {
    const vtkIdType ids[3] = {f[0], f[1], f[2]};
    polys->InsertNextCell(3, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  if (model.normals.size() == model.vertices.size()) {
    vtkNew<vtkFloatArray> normals;
    normals->SetNumberOfComponents(3);
    normals->SetNumberOfTuples(static_cast<vtkIdType>(model.normals.size()));
    for (size_t i = 0; i < model.normals.size(); ++i) normals->SetTypedTuple(static_cast<vtkIdType>(i), model.normals[i].data());
    poly->GetPointData()->SetNormals(normals);
  }
  return poly;
}

vtkSmartPointer<vtkPolyData> toPolyData(const ColouredCloud& cloud) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(cloud.points.size()));
  vtkNew<vtkCellArray> verts;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z());
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetVerts(verts);
  if (cloud.colours.size() == cloud.points.size()) {
    vtkNew<vtkUnsignedCharArray> colours;
    colours->SetName("rgb");
    colours->SetNumberOfComponents(3);
    colours->SetNumberOfTuples(static_cast<vtkIdType>(cloud.colours.size()));
    for (size_t i = 0; i < cloud.colours.size(); ++i) colours->SetTypedTuple(static_cast<vtkIdType>(i), cloud.colours[i].data());
    poly->GetPointData()->SetScalars(colours);
  }
  return poly;
}

vtkSmartPointer<vtkMatrix4x4> toVtkMatrix(const Rigid3d& transform) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  const Eigen::Matrix4d e = transform.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, e(r, c));
  return m;
}

}  // namespace lchf::widgets
