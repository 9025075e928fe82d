#include "util/atomic_file.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lchf {
namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndCreatesParents) {
  test::TempDir dir;
  writeFileAtomically(dir / "a/b/c.txt", "hello");
  EXPECT_EQ(readFile(dir / "a/b/c.txt"), "hello");
}

TEST(AtomicFile, FailedWriteKeepsOldFileAndLeavesNoTemporary) {
  test::TempDir dir;
  writeFileAtomically(dir / "x.txt", "old");
  EXPECT_THROW(writeFileAtomicallyWith(dir / "x.txt", [](const fs::path&) { return false; }), DataError);
  EXPECT_THROW(writeFileAtomicallyWith(dir / "x.txt",
                                       [](const fs::path&) -> bool { throw std::runtime_error("boom"); }),
               std::runtime_error);
  EXPECT_EQ(readFile(dir / "x.txt"), "old");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, ReadErrorsNameTheFile) {
  test::TempDir dir;
  EXPECT_DATA_ERROR(readFile(dir / "missing.txt"), ErrorKind::kMissingFile, "missing.txt");
  EXPECT_DATA_ERROR(readFile(dir.path()), ErrorKind::kUnreadable, dir.path().string());
}

TEST(AtomicFile, UnwritableTargetIsAnError) {
  test::TempDir dir;
  test::writeText(dir / "file", "x");
  // A regular file where a folder should be.
  EXPECT_DATA_ERROR(writeFileAtomically(dir / "file/sub.txt", "y"), ErrorKind::kWriteFailed, "sub.txt");
}

}  // namespace lchf
