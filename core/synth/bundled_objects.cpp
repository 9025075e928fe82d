#include "synth/bundled_objects.h"

#include <cmath>
#include <stdexcept>

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "synth/mesh_builder.h"

namespace lchf::synth {
namespace {

constexpr int kSegments = 48;

// Moves the model so its bounding box is centred at the origin (BOP models are centred).
void centre(ObjectModel* m) {
  const Eigen::Vector3f c = m->bboxCentre();
  for (auto& v : m->vertices) v -= c;
}

ModelInfo infoOf(const ObjectModel& m) {
  ModelInfo info;
  info.diameter = m.diameter();
  info.min = m.bboxMin().cast<double>();
  info.size = m.bboxSize().cast<double>();
  return info;
}

Rgb stripes(float z, float period, Rgb a, Rgb b) { return std::fmod(std::abs(z), period) < period / 2 ? a : b; }

ObjectModel coffeeCup() {
  MeshBuilder b;
  // A hollow cup: outer wall up to the rim, inner wall down to the inner bottom.
  const std::vector<Eigen::Vector2f> profile = {
      {0, 0}, {30, 0}, {33, 3}, {38, 60}, {40, 95}, {36, 95}, {34, 60}, {30, 8}, {0, 8}};
  b.addLathe(profile, kSegments, [](float z) {
    return z > 80 ? Rgb{240, 240, 235} : z > 40 ? Rgb{200, 40, 40} : Rgb{230, 230, 225};
  });
  // Handle: half a torus on the +x side, its ends inside the wall.
  b.addTorus({38, 0, 50}, {1, 0, 0}, {0, 0, 1}, 22, 5, -1.45f, 1.45f, 24, 12, {200, 40, 40});
  ObjectModel m = b.build(1);
  centre(&m);
  return m;
}

ObjectModel juiceCarton() {
  MeshBuilder b;
  // A 70 x 70 mm carton, 180 mm body, gable top of 30 mm and a fin seal on the ridge.
  const float w = 35;
  b.addPrism({{-w, 0}, {w, 0}, {w, 180}, {0, 210}, {-w, 180}}, w, {250, 170, 30});
  b.addBox({0, 0, 212}, {6, 70, 12}, {250, 250, 250});
  b.addBox({w + 1.0f, 0, 90}, {2, 50, 100}, {40, 140, 40});   // front label
  b.addSphere({12, 18, 203}, 7, 16, {30, 90, 200});            // spout cap
  ObjectModel m = b.build(2);
  centre(&m);
  return m;
}

ObjectModel shampooBottle() {
  MeshBuilder b;
  const std::vector<Eigen::Vector2f> profile = {
      {0, 0}, {24, 0}, {28, 6}, {28, 150}, {22, 170}, {10, 178}, {10, 190}, {12, 192}, {12, 215}, {0, 215}};
  b.addLathe(profile, kSegments, [](float z) {
    return z > 178 ? Rgb{250, 250, 250} : stripes(z, 60, Rgb{60, 120, 210}, Rgb{90, 160, 230});
  }, 1.7f);
  ObjectModel m = b.build(3);
  centre(&m);
  return m;
}

ObjectModel joystick() {
  MeshBuilder b;
  b.addBox({0, 0, 15}, {120, 90, 30}, {40, 40, 45});
  b.addBox({38, 22, 32}, {16, 16, 6}, {200, 30, 30});  // fire button
  const std::vector<Eigen::Vector2f> stick = {{0, 28}, {9, 28}, {7, 110}, {0, 110}};
  b.addLathe(stick, 24, [](float) { return Rgb{30, 30, 30}; });
  b.addSphere({0, 0, 118}, 16, 24, {210, 30, 30});
  ObjectModel m = b.build(4);
  centre(&m);
  return m;
}

ObjectModel camera() {
  MeshBuilder b;
  b.addBox({0, 0, 45}, {130, 75, 90}, {35, 35, 38});
  b.addBox({-40, 0, 95}, {40, 60, 12}, {60, 60, 65});  // grip top / flash housing
  // Lens barrel along -y, built about z and then turned.
  const std::vector<Eigen::Vector2f> lens = {{0, 0}, {30, 0}, {30, 40}, {24, 48}, {0, 48}};
  MeshBuilder lens_builder;
  lens_builder.addLathe(lens, kSegments, [](float z) { return z > 40 ? Rgb{20, 30, 60} : Rgb{70, 70, 75}; });
  ObjectModel body = b.build(5);
  ObjectModel lens_model = lens_builder.build(5);
  // Lens axis z -> -y, placed on the front face.
  for (auto& v : lens_model.vertices) v = Eigen::Vector3f(v.x() + 10, -v.z() - 30, v.y() + 42);
  const int base = static_cast<int>(body.vertices.size());
  body.vertices.insert(body.vertices.end(), lens_model.vertices.begin(), lens_model.vertices.end());
  body.colours.insert(body.colours.end(), lens_model.colours.begin(), lens_model.colours.end());
  for (auto f : lens_model.faces) {
    // The axis swap (x, y, z) -> (x, -z, y) is a proper rotation: windings stay outward.
    body.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  body.normals.clear();
  body.computeNormalsIfMissing();
  centre(&body);
  return body;
}

ObjectModel milkCarton() {
  MeshBuilder b;
  const float w = 45;
  b.addPrism({{-w, 0}, {w, 0}, {w, 200}, {0, 235}, {-w, 200}}, w, {245, 245, 250});
  b.addBox({0, 0, 237}, {6, 90, 12}, {245, 245, 250});
  b.addBox({w + 1.0f, 0, 100}, {2, 70, 80}, {30, 80, 200});  // blue label
  ObjectModel m = b.build(6);
  centre(&m);
  return m;
}

}  // namespace

std::vector<BundledObject> bundledObjects() {
  std::vector<BundledObject> objects;
  auto add = [&](int id, const char* name, ObjectModel m) {
    ModelInfo info = infoOf(m);
    objects.push_back({id, name, std::move(m), info});
  };
  add(1, "coffee_cup", coffeeCup());
  add(2, "juice_carton", juiceCarton());
  add(3, "shampoo_bottle", shampooBottle());
  add(4, "joystick", joystick());
  add(5, "camera", camera());
  add(6, "milk_carton", milkCarton());
  // Symmetries. The cup's handle breaks its rotational symmetry: none. The cartons have a
  // 180-degree symmetry about z in shape, broken by their label and cap: none. The shampoo
  // bottle's elliptic section has a 180-degree symmetry about z (its stripes are horizontal).
  ModelInfo& bottle = objects[2].info;
  Rigid3d flip;
  flip.rotation = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  bottle.symmetries_discrete.push_back(flip);
  return objects;
}

BundledObject bundledObject(int obj_id) {
  for (BundledObject& o : bundledObjects()) {
    if (o.obj_id == obj_id) return o;
  }
  throw std::out_of_range("no bundled object with id " + std::to_string(obj_id));
}

std::vector<ObjectModel> distractorShapes() {
  std::vector<ObjectModel> shapes;
  {
    MeshBuilder b;
    b.addBox({0, 0, 0}, {60, 40, 25}, {120, 80, 50});
    shapes.push_back(b.build(0));
  }
  {
    MeshBuilder b;
    b.addSphere({0, 0, 0}, 30, 24, {90, 170, 90});
    shapes.push_back(b.build(0));
  }
  {
    MeshBuilder b;
    b.addLathe({{0, -40}, {18, -40}, {18, 40}, {0, 40}}, 24, [](float) { return Rgb{170, 170, 60}; });
    shapes.push_back(b.build(0));
  }
  {
    MeshBuilder b;
    b.addTorus({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 30, 9, 0, 2.0f * float(M_PI), 32, 12, {150, 60, 150});
    shapes.push_back(b.build(0));
  }
  return shapes;
}

void writeModelsFolder(const std::string& models_dir, const std::vector<BundledObject>& objects) {
  ModelsInfo infos;
  for (const BundledObject& o : objects) {
    saveObjectModelPly(bop::modelFile(models_dir, o.obj_id), o.model);
    infos[o.obj_id] = o.info;
  }
  bop::writeModelsInfo(std::filesystem::path(models_dir) / "models_info.json", infos);
}

}  // namespace lchf::synth
