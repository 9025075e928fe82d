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

// readFileBytes gives readFile's bytes (a small file, an empty one, one of 5 MB that takes the
// huge-page buffer) and its errors, naming the file.
TEST(AtomicFile, FileBytesAreTheFilesBytes) {
  test::TempDir dir;
  std::string large(5 << 20, '\0');
  for (size_t i = 0; i < large.size(); ++i) large[i] = static_cast<char>((i * 2654435761u) >> 13);
  for (const std::string& content : {std::string("ply\nformat ascii 1.0\n"), std::string(), large}) {
    const fs::path file = dir.path() / "f.bin";
    writeFileAtomically(file, content);
    const FileBytes bytes = readFileBytes(file);
    EXPECT_EQ(bytes.view().size(), content.size());
    EXPECT_TRUE(bytes.view() == content);
    EXPECT_EQ(readFile(file), content);
  }
  EXPECT_DATA_ERROR(readFileBytes(dir / "missing.lchf"), ErrorKind::kMissingFile, "missing.lchf");
  EXPECT_DATA_ERROR(readFileBytes(dir.path()), ErrorKind::kUnreadable, dir.path().string());
}

}  // namespace lchf
