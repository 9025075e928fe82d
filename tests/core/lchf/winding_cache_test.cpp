// Measured windings on disk (lchf/winding_cache.h): each winding loads back; another mesh,
// another criterion, another version, a cut or altered file or no file are refused without a
// throw; measuredWinding saves what checkWinding finds and the next lookup reads the file (an
// entry planted there is what it returns).
#include "lchf/winding_cache.h"

#include <gtest/gtest.h>

#include "lchf/pose_search_cache.h"
#include "render/face_winding.h"
#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf::detector {
namespace {

using Winding = ObjectModel::Winding;

TEST(WindingCache, EachWindingLoadsBack) {
  test::TempDir dir;
  const auto file = windingCacheFile(dir.path(), 0xabc);
  for (Winding w : {Winding::kOutward, Winding::kInward, Winding::kUnknown}) {
    saveWinding(file, w, 0xabc, 0.005);
    const std::optional<Winding> loaded = loadWinding(file, 0xabc, 0.005);
    ASSERT_TRUE(loaded.has_value());
    EXPECT_EQ(*loaded, w);
  }
}

TEST(WindingCache, AnotherMeshOrCriterionAnAlteredOrCutFileOrNoFileIsRefused) {
  test::TempDir dir;
  const auto file = windingCacheFile(dir.path(), 0xabc);
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.005).has_value());  // no file
  saveWinding(file, Winding::kOutward, 0xabc, 0.005);
  EXPECT_FALSE(loadWinding(file, 0xabd, 0.005).has_value());  // another mesh
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.01).has_value());   // another criterion
  const std::string text = readFile(file);
  writeFileAtomically(file, text.substr(0, text.size() / 2));  // cut
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.005).has_value());
  std::string altered = text;
  altered.replace(altered.find("\"version\": 1"), 12, "\"version\": 9");
  writeFileAtomically(file, altered);
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.005).has_value());
  altered = text;
  altered.replace(altered.find("\"outward\""), 9, "\"sideways\"");
  writeFileAtomically(file, altered);
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.005).has_value());
  writeFileAtomically(file, "[1, 2]\n");  // JSON, not an entry
  EXPECT_FALSE(loadWinding(file, 0xabc, 0.005).has_value());
}

TEST(WindingCache, TheLookupSavesWhatItMeasuresAndReadsItBack) {
  // The test main points LCHF_CACHE_DIR at a folder of this process.
  const std::filesystem::path dir = poseSearchCacheDir();
  ASSERT_FALSE(dir.empty());
  const ObjectModel box = test::makeBox(41, 67, 23);  // a size of its own: no other test's entry
  const auto file = windingCacheFile(dir, meshFingerprint(box));
  std::filesystem::remove(file);
  const Winding measured = measuredWinding(box);
  EXPECT_EQ(measured, checkWinding(box).winding);
  EXPECT_EQ(measured, Winding::kOutward);  // closed, wound outwards
  const std::optional<Winding> saved = loadWinding(file, meshFingerprint(box), 0.005);
  ASSERT_TRUE(saved.has_value());
  EXPECT_EQ(*saved, measured);
  // The next lookup reads the file: an entry planted there is what it returns.
  saveWinding(file, Winding::kUnknown, meshFingerprint(box), 0.005);
  EXPECT_EQ(measuredWinding(box), Winding::kUnknown);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace lchf::detector
