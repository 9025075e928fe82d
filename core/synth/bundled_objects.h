#pragma once
// The bundled objects: procedural, watertight, vertex-coloured meshes in millimetres, modelled
// on the objects of the paper's bin-picking and household datasets. The model frame has its
// origin at the object's centre of its bounding box, z up, so "standing" is the identity.
#include <string>
#include <vector>

#include "dataset/bop_types.h"
#include "model/object_model.h"

namespace lchf::synth {

struct BundledObject {
  int obj_id;
  std::string name;
  ObjectModel model;
  ModelInfo info;  // diameter, bounding box, symmetries
};

// 1 coffee cup (with handle), 2 juice carton (gable top), 3 shampoo bottle, 4 joystick,
// 5 camera, 6 milk carton. Ids are stable: datasets and forests refer to them.
std::vector<BundledObject> bundledObjects();
BundledObject bundledObject(int obj_id);  // throws std::out_of_range for an unknown id

// Distractors for clutter: simple shapes that are none of the objects above.
std::vector<ObjectModel> distractorShapes();

// Writes models/obj_XXXXXX.ply and models/models_info.json for `objects`.
void writeModelsFolder(const std::string& models_dir, const std::vector<BundledObject>& objects);

}  // namespace lchf::synth
