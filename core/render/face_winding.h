#pragma once
// Whether a mesh's back faces can be skipped when it is rendered (ObjectModel::winding), found
// by rendering it. Most faces that reach the rasteriser's set-up in the detector's renders are
// back faces, later hidden by the front ones; skipping them is only right where the mesh is
// closed and wound one way throughout, which scanned and clustered meshes need not be (holes,
// flipped or dropped faces), so it is measured, not assumed.
#include "model/object_model.h"

namespace lchf {

struct WindingCheck {
  ObjectModel::Winding winding = ObjectModel::Winding::kUnknown;
  // Of the pixels the full renders draw, the share that skipping the back faces of an outward
  // (inward) winding changes by more than 1 mm or leaves empty, over all views; the inward
  // share is measured only when the outward one is too large (else 1).
  double outward_changed = 1.0, inward_changed = 1.0;
};

// Renders the mesh from the 42 directions of a once-subdivided icosahedron (its diameter about
// 150 px across, in 320 x 240 images), with every face and with the back faces of an outward,
// then if need be an inward, winding skipped. The winding is the first whose renders change at
// most `max_changed` of the pixels, else kUnknown: an open or inconsistently wound mesh keeps
// every face. The model's own `winding` is ignored. 10-25 ms for a clustered LINEMOD mesh on 2
// cores.
WindingCheck checkWinding(const ObjectModel& model, double max_changed = 0.005);

}  // namespace lchf
