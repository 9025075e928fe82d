#pragma once
// A coarser copy of a mesh for the detector's many verification renders. Scanned meshes hold
// 12k-46k triangles (the LINEMOD ones), most smaller than a pixel at 0.5-2 m, and rasterising
// them was a large share of the accurate preset's time (docs/detector.md, render_cell); the
// depth tests have a 15 mm tolerance.
#include "model/object_model.h"

namespace lchf {

// Vertex clustering: vertices in one cubic cell of `cell_mm` merge into their mean (position,
// colour, normal), faces whose corners fall into fewer than three cells are dropped, as are
// repeated faces. Every surviving vertex lies within the cell's diagonal of an original one.
// Returns the model unchanged when it has no faces or `cell_mm` is not positive.
// Written by hand: PCL's decimation needs VTK, which core does not link, and OpenCV has none;
// clustering is a few dozen lines and keeps the vertex colours the verification compares.
ObjectModel clusterVertices(const ObjectModel& model, double cell_mm);

}  // namespace lchf
