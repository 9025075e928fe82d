#include "util/error.h"

#include <gtest/gtest.h>

namespace lchf {

TEST(DataError, MessageNamesFileEntryAndProblem) {
  const DataError e(ErrorKind::kWrongCount, "/d/scene_gt.json", "'3'[1].cam_R_m2c", "expected 9 numbers, got 6");
  EXPECT_STREQ(e.what(), "/d/scene_gt.json: '3'[1].cam_R_m2c: expected 9 numbers, got 6");
  EXPECT_EQ(e.kind(), ErrorKind::kWrongCount);
  EXPECT_EQ(e.entry(), "'3'[1].cam_R_m2c");
}

TEST(DataError, MessageWithoutEntry) {
  const DataError e(ErrorKind::kMissingFile, "/d/a.json", "", "file not found");
  EXPECT_STREQ(e.what(), "/d/a.json: file not found");
  EXPECT_STREQ(errorKindName(e.kind()), "missing file");
}

}  // namespace lchf
