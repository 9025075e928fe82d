#pragma once
// Helpers shared by the core tests: temporary folders, the shared real data, small meshes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "model/object_model.h"
#include "util/error.h"

namespace lchf::test {

// A fresh folder under the system temp dir, removed when the object goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// ../shared/data/lmo_scene2_rgb, or empty when absent (tests then GTEST_SKIP).
std::filesystem::path lmoDataset();

void writeText(const std::filesystem::path& path, const std::string& text);

// An axis-aligned box centred at the origin, 12 outward-facing triangles.
ObjectModel makeBox(float sx, float sy, float sz);

}  // namespace lchf::test

// Expects `statement` to throw DataError of `expected_kind` whose message names `file_part`.
#define EXPECT_DATA_ERROR(statement, expected_kind, file_part)                            \
  do {                                                                                    \
    try {                                                                                 \
      statement;                                                                          \
      ADD_FAILURE() << "expected a DataError from: " #statement;                          \
    } catch (const ::lchf::DataError& e) {                                                \
      EXPECT_EQ(e.kind(), expected_kind) << e.what();                                     \
      EXPECT_NE(std::string(e.what()).find(file_part), std::string::npos) << e.what();    \
    }                                                                                     \
  } while (0)
