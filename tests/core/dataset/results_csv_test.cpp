#include "dataset/results_csv.h"

#include <gtest/gtest.h>

#include "test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {

TEST(ResultsCsv, RoundTrip) {
  test::TempDir dir;
  std::vector<ResultRow> rows(2);
  rows[0] = {2, 8, 1, 0.93, Rigid3d(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix(), {1.5, -2, 900}), 0.12};
  rows[1] = {2, 58, 12, 0.25, Rigid3d(), -1};
  writeResultsCsv(dir / "r.csv", rows);
  EXPECT_EQ(readFile(dir / "r.csv").substr(0, 38), "scene_id,im_id,obj_id,score,R,t,time\n2");
  const auto back = readResultsCsv(dir / "r.csv");
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(back[i].scene_id, rows[i].scene_id);
    EXPECT_EQ(back[i].im_id, rows[i].im_id);
    EXPECT_EQ(back[i].obj_id, rows[i].obj_id);
    EXPECT_EQ(back[i].score, rows[i].score);
    EXPECT_LT((back[i].cam_from_model.rotation - rows[i].cam_from_model.rotation).norm(), 1e-12);
    EXPECT_EQ(back[i].cam_from_model.translation, rows[i].cam_from_model.translation);
    EXPECT_EQ(back[i].time_s, rows[i].time_s);
  }
}

TEST(ResultsCsv, BadRowsNameTheLine) {
  test::TempDir dir;
  test::writeText(dir / "a.csv", "scene_id,im_id,obj_id,score,R,t,time\n1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2,0.1\n");
  EXPECT_DATA_ERROR(readResultsCsv(dir / "a.csv"), ErrorKind::kWrongCount, "line 2 t");
  test::writeText(dir / "b.csv", "1,2,3,high,1 0 0 0 1 0 0 0 1,1 2 3,0.1\n");
  EXPECT_DATA_ERROR(readResultsCsv(dir / "b.csv"), ErrorKind::kWrongType, "line 1 score");
  test::writeText(dir / "c.csv", "1,2,3,0.5,1 0 0 0 1 0 0 0 1,1 2 3\n");
  EXPECT_DATA_ERROR(readResultsCsv(dir / "c.csv"), ErrorKind::kWrongCount, "line 1");
  test::writeText(dir / "d.csv", "1,2,3,nan,1 0 0 0 1 0 0 0 1,1 2 3,0\n");
  EXPECT_DATA_ERROR(readResultsCsv(dir / "d.csv"), ErrorKind::kNonFinite, "line 1 score");
  test::writeText(dir / "e.csv", "1,2,3,0.5,3 0 0 0 1 0 0 0 1,1 2 3,0\n");
  EXPECT_DATA_ERROR(readResultsCsv(dir / "e.csv"), ErrorKind::kNotARotation, "line 1 R");
}

// A header is the BOP one or an error: columns in another order would be read as the wrong
// fields. A byte-order mark before it is not part of it.
TEST(ResultsCsv, AHeaderOtherThanBopsIsRefusedAndAByteOrderMarkIgnored) {
  test::TempDir dir;
  const std::string row = "2,8,1,0.5,1 0 0 0 1 0 0 0 1,0 0 900,0.1\n";
  writeFileAtomically(dir / "swapped.csv", "scene_id,obj_id,im_id,score,R,t,time\n" + row);
  try {
    readResultsCsv(dir / "swapped.csv");
    ADD_FAILURE() << "a swapped header was accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInvalidValue);
    EXPECT_NE(std::string(e.what()).find("swapped.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the header must be"), std::string::npos) << e.what();
  }
  writeFileAtomically(dir / "bom.csv", "\xEF\xBB\xBFscene_id,im_id,obj_id,score,R,t,time\r\n" + row);
  const auto rows = readResultsCsv(dir / "bom.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].im_id, 8);
  // Ids that are not whole numbers an int holds (2.2e23 was cast to int: found by tests/fuzz).
  for (const std::string bad : {"0.5", "2.2e23", "-1"}) {
    writeFileAtomically(dir / "ids.csv", bad + ",8,1,0.5,1 0 0 0 1 0 0 0 1,0 0 900,0.1\n");
    EXPECT_THROW(readResultsCsv(dir / "ids.csv"), DataError) << bad;
  }
  // No header at all is fine (the rows start with a number).
  writeFileAtomically(dir / "bare.csv", row);
  EXPECT_EQ(readResultsCsv(dir / "bare.csv").size(), 1u);
}

}  // namespace lchf
