#include "dataset/add_model.h"

#include <gtest/gtest.h>

#include <fstream>

#include "dataset/bop_json.h"
#include "synth/scene_generator.h"
#include "test_support.h"
#include "util/error.h"

namespace lchf {
namespace {

std::filesystem::path smallDataset(const test::TempDir& dir) {
  synth::SceneGeneratorOptions options;
  options.object_ids = {1};
  options.instances_per_object = 1;
  options.distractors = 0;
  options.foreground_occluders = 0;
  options.frames_per_scene = 1;
  synth::generateDataset(dir / "data", options);
  return dir / "data";
}

// An OBJ box in metres, as meshes often come.
void writeObjBox(const std::filesystem::path& path, double side_m) {
  std::ofstream out(path);
  const double h = side_m / 2;
  for (int i = 0; i < 8; ++i) out << "v " << ((i & 1) ? h : -h) << ' ' << ((i & 2) ? h : -h) << ' ' << ((i & 4) ? h : -h) << '\n';
  out << "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\nf 3 5 7\nf 2 4 6\nf 4 8 6\n";
}

TEST(AddModel, AnObjInMetresBecomesTheNextObjectInMillimetres) {
  test::TempDir dir;
  const auto root = smallDataset(dir);
  writeObjBox(dir / "box.obj", 0.1);
  const auto dataset = Dataset::open(root);
  const int id = addModelToDataset(*dataset, dir / "box.obj", {0, 1000.0});
  EXPECT_EQ(id, 2);
  const auto reopened = Dataset::open(root);
  ASSERT_TRUE(reopened->modelsInfo().contains(2));
  EXPECT_NEAR(reopened->modelsInfo().at(2).diameter, 100.0 * std::sqrt(3.0), 1e-3);
  EXPECT_NEAR(reopened->modelsInfo().at(2).min.x(), -50.0, 1e-4);
  EXPECT_EQ(reopened->model(2)->faces.size(), 12u);
  EXPECT_TRUE(reopened->modelsInfo().contains(1));  // the others stay
  EXPECT_TRUE(reopened->validate().empty());
}

TEST(AddModel, BadMeshesAndTakenIdsChangeNothing) {
  test::TempDir dir;
  const auto root = smallDataset(dir);
  const auto dataset = Dataset::open(root);
  const auto info_before = bop::readModelsInfo(dataset->modelsDir() / "models_info.json");
  {
    std::ofstream truncated(dir / "broken.ply");
    truncated << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n";
  }
  EXPECT_THROW(addModelToDataset(*dataset, dir / "broken.ply"), DataError);
  EXPECT_THROW(addModelToDataset(*dataset, dir / "missing.obj"), DataError);
  writeObjBox(dir / "box.obj", 0.1);
  EXPECT_THROW(addModelToDataset(*dataset, dir / "box.obj", {1, 1.0}), DataError);  // id 1 is taken
  EXPECT_THROW(addModelToDataset(*dataset, dir / "box.obj", {0, -1.0}), DataError);
  try {
    addModelToDataset(*dataset, dir / "broken.ply");
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.ply"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bop::readModelsInfo(dataset->modelsDir() / "models_info.json").size(), info_before.size());
  EXPECT_FALSE(std::filesystem::exists(bop::modelFile(dataset->modelsDir(), 2)));
}

}  // namespace
}  // namespace lchf
