#include "synth/bundled_objects.h"

#include <gtest/gtest.h>

#include <map>

#include "dataset/bop_json.h"
#include "dataset/bop_layout.h"
#include "test_support.h"

namespace lchf::synth {
namespace {

// Every edge of a closed, consistently oriented surface is used once in each direction.
int badEdges(const ObjectModel& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) ++directed[{f[k], f[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad;
  }
  return bad;
}

double signedVolume(const ObjectModel& m) {
  double v = 0;
  for (const auto& f : m.faces) {
    v += m.vertices[f[0]].cast<double>().dot(m.vertices[f[1]].cast<double>().cross(m.vertices[f[2]].cast<double>())) / 6.0;
  }
  return v;
}

}  // namespace

TEST(BundledObjects, WatertightOutwardFacingColouredMillimetres) {
  const auto objects = bundledObjects();
  ASSERT_EQ(objects.size(), 6u);
  for (const BundledObject& o : objects) {
    SCOPED_TRACE(o.name);
    EXPECT_EQ(badEdges(o.model), 0);
    EXPECT_GT(signedVolume(o.model), 0.0);  // outward normals
    EXPECT_EQ(o.model.colours.size(), o.model.vertices.size());
    EXPECT_GT(o.info.diameter, 80.0);   // everyday objects, in millimetres
    EXPECT_LT(o.info.diameter, 300.0);
    EXPECT_NEAR(o.info.diameter, o.model.diameter(), 1e-9);
    // Centred: the bounding box is symmetric about the origin.
    EXPECT_LT(o.model.bboxCentre().norm(), 1e-3);
  }
  EXPECT_FALSE(bundledObject(1).info.isSymmetric());  // the handle breaks the cup's symmetry
  EXPECT_TRUE(bundledObject(3).info.isSymmetric());
  EXPECT_THROW(bundledObject(42), std::out_of_range);
}

TEST(BundledObjects, DistractorsAreClosedToo) {
  for (const ObjectModel& m : distractorShapes()) {
    EXPECT_EQ(badEdges(m), 0);
    EXPECT_GT(signedVolume(m), 0.0);
  }
}

TEST(BundledObjects, ModelsFolderLoadsBack) {
  test::TempDir dir;
  writeModelsFolder((dir / "models").string(), bundledObjects());
  for (const BundledObject& o : bundledObjects()) {
    const ObjectModel m = loadObjectModel(dir / ("models/obj_00000" + std::to_string(o.obj_id) + ".ply"), o.obj_id);
    EXPECT_EQ(m.faces.size(), o.model.faces.size());
    EXPECT_NEAR(m.diameter(), o.info.diameter, 1e-3);
  }
}

// resources/models is what `lchf models --out resources/models` writes: it must load through the
// BOP reader and stay in step with the generator.
TEST(BundledObjects, ShippedResourcesMatchTheGenerator) {
  const std::filesystem::path dir = std::filesystem::path(LCHF_SOURCE_DIR) / "resources" / "models";
  const ModelsInfo shipped = bop::readModelsInfo(dir / "models_info.json");
  ASSERT_EQ(shipped.size(), 6u);
  for (const BundledObject& o : bundledObjects()) {
    SCOPED_TRACE(o.name);
    const ObjectModel m = loadObjectModel(bop::modelFile(dir, o.obj_id), o.obj_id);
    EXPECT_EQ(m.faces.size(), o.model.faces.size());
    EXPECT_EQ(m.colours.size(), m.vertices.size());
    EXPECT_NEAR(shipped.at(o.obj_id).diameter, o.info.diameter, 1e-3);
    EXPECT_EQ(shipped.at(o.obj_id).isSymmetric(), o.info.isSymmetric());
  }
}

}  // namespace lchf::synth
