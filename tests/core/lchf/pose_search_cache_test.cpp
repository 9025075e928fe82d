// The pose search's tables on disk (lchf/pose_search_cache.h): what is saved loads back equal,
// and anything else (another mesh, a cut or altered file, no file) is refused without a throw.
#include "lchf/pose_search_cache.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::detector {
namespace {

PoseSearchTable smallTable() {
  PoseSearchOptions options;
  options.view_level = 1;  // 42 views: quick
  options.coarse_view_level = 0;
  options.fine_points = 60;
  return buildPoseSearchTable(test::makeBox(60, 40, 30), options);
}

TEST(PoseSearchCache, WhatIsSavedLoadsBackEqual) {
  test::TempDir dir;
  const PoseSearchTable table = smallTable();
  const auto file = poseSearchCacheFile(dir.path(), 0x1234);
  savePoseSearchTable(file, table, 0x1234);
  const std::optional<PoseSearchTable> loaded = loadPoseSearchTable(file, 0x1234);
  ASSERT_TRUE(loaded.has_value());
  ASSERT_EQ(loaded->views.size(), table.views.size());
  EXPECT_EQ(loaded->coarse_views, table.coarse_views);
  EXPECT_EQ(loaded->diameter_mm, table.diameter_mm);
  EXPECT_EQ(loaded->centre_in_model, table.centre_in_model);
  for (size_t v = 0; v < table.views.size(); ++v) {
    EXPECT_EQ(loaded->views[v].cam_from_model, table.views[v].cam_from_model);
    EXPECT_EQ(loaded->views[v].points, table.views[v].points);
    EXPECT_EQ(loaded->views[v].chroma, table.views[v].chroma);
    EXPECT_EQ(loaded->views[v].ring, table.views[v].ring);
  }
}

TEST(PoseSearchCache, AnotherMeshACutOrAlteredFileOrNoFileIsRefused) {
  test::TempDir dir;
  const auto file = poseSearchCacheFile(dir.path(), 7);
  EXPECT_FALSE(loadPoseSearchTable(file, 7).has_value());  // no file
  savePoseSearchTable(file, smallTable(), 7);
  EXPECT_FALSE(loadPoseSearchTable(file, 8).has_value());  // another mesh's
  const std::string bytes = readFile(file);
  writeFileAtomically(file, bytes.substr(0, bytes.size() / 2));
  EXPECT_FALSE(loadPoseSearchTable(file, 7).has_value());  // cut
  std::string altered = bytes;
  altered[altered.size() / 2] ^= 0x40;
  writeFileAtomically(file, altered);
  EXPECT_FALSE(loadPoseSearchTable(file, 7).has_value());  // one bit changed
  writeFileAtomically(file, "not a table");
  EXPECT_FALSE(loadPoseSearchTable(file, 7).has_value());
  writeFileAtomically(file, bytes);
  EXPECT_TRUE(loadPoseSearchTable(file, 7).has_value());
}

TEST(PoseSearchCache, TheFolderFollowsTheEnvironment) {
  // The test main points LCHF_CACHE_DIR at a folder of this process.
  const char* dir = std::getenv("LCHF_CACHE_DIR");
  ASSERT_NE(dir, nullptr);
  EXPECT_EQ(poseSearchCacheDir(), std::filesystem::path(dir));
  EXPECT_EQ(poseSearchCacheFile("/c", 0xabc).filename(), "0000000000000abc.table");
}

}  // namespace
}  // namespace lchf::detector
