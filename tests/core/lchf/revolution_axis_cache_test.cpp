// Revolution axes on disk (lchf/revolution_axis_cache.h): an axis and "no axis" load back
// exactly; another mesh, another version, a cut or altered file or no file are refused without
// a throw; revolutionAxisFor saves what it finds and the next lookup reads it.
#include "lchf/revolution_axis_cache.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "lchf/pose_search_cache.h"
#include "synth/mesh_builder.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::detector {
namespace {

RevolutionAxis someAxis() {
  RevolutionAxis axis;
  axis.point = {1.0 / 3.0, -2.5, 1e-7};
  axis.direction = Eigen::Vector3d(0.2, -0.3, 0.9).normalized();
  axis.surface_fraction = 0.8123456789;
  return axis;
}

TEST(RevolutionAxisCache, AnAxisAndNoAxisLoadBackExactly) {
  test::TempDir dir;
  const auto file = revolutionAxisCacheFile(dir.path(), 0xabc);
  saveRevolutionAxis(file, someAxis(), 0xabc);
  const auto loaded = loadRevolutionAxis(file, 0xabc);
  ASSERT_TRUE(loaded.has_value());
  ASSERT_TRUE(loaded->axis.has_value());
  EXPECT_EQ(loaded->axis->point, someAxis().point);
  EXPECT_EQ(loaded->axis->direction, someAxis().direction);
  EXPECT_EQ(loaded->axis->surface_fraction, someAxis().surface_fraction);
  saveRevolutionAxis(file, std::nullopt, 0xabc);
  const auto none = loadRevolutionAxis(file, 0xabc);
  ASSERT_TRUE(none.has_value());
  EXPECT_FALSE(none->axis.has_value());
}

TEST(RevolutionAxisCache, AnotherMeshAnAlteredOrCutFileOrNoFileIsRefused) {
  test::TempDir dir;
  const auto file = revolutionAxisCacheFile(dir.path(), 0xabc);
  EXPECT_FALSE(loadRevolutionAxis(file, 0xabc).has_value());  // no file
  saveRevolutionAxis(file, someAxis(), 0xabc);
  EXPECT_FALSE(loadRevolutionAxis(file, 0xabd).has_value());  // another mesh
  const std::string text = readFile(file);
  writeFileAtomically(file, text.substr(0, text.size() / 2));  // cut
  EXPECT_FALSE(loadRevolutionAxis(file, 0xabc).has_value());
  std::string altered = text;
  altered.replace(altered.find("\"version\": 1"), 12, "\"version\": 9");
  writeFileAtomically(file, altered);
  EXPECT_FALSE(loadRevolutionAxis(file, 0xabc).has_value());
  altered = text;
  altered.replace(altered.find("\"surface_fraction\""), 18, "\"surface_fractio\"");
  writeFileAtomically(file, altered);
  EXPECT_FALSE(loadRevolutionAxis(file, 0xabc).has_value());
}

TEST(RevolutionAxisCache, TheLookupSavesWhatItFindsAndReadsItBack) {
  // The test main points LCHF_CACHE_DIR at a folder of this process.
  const std::filesystem::path dir = poseSearchCacheDir();
  ASSERT_FALSE(dir.empty());
  // A lathe of its own (the process keeps what it looked up: no other test's mesh).
  synth::MeshBuilder b;
  b.addLathe({{0, 0}, {31, 0}, {33, 55}, {0, 55}}, 36, [](float) { return synth::Rgb{90, 120, 200}; });
  const ObjectModel cylinder = b.build(7);
  const auto file = revolutionAxisCacheFile(dir, meshFingerprint(cylinder));
  std::filesystem::remove(file);
  const std::optional<RevolutionAxis> found = revolutionAxisFor(cylinder);
  ASSERT_TRUE(found.has_value());
  const auto saved = loadRevolutionAxis(file, meshFingerprint(cylinder));
  ASSERT_TRUE(saved.has_value() && saved->axis.has_value());
  EXPECT_EQ(saved->axis->direction, found->direction);
  EXPECT_EQ(saved->axis->point, found->point);
}

}  // namespace
}  // namespace lchf::detector
