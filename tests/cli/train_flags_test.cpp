// The training options' table (lchf/train_option_table.h) walked end to end, as the detector's
// is: the defaults validate, every limit is enforced by TrainRequest::validate() with the
// member's full name (forest.trees, training.viewpoints.level), every option can be set from
// `lchf train`'s flags and reaches the member of the part it belongs to (the studio's Train
// Forest form is walked in tests/widgets/train_dialog_test.cpp).
#include <gtest/gtest.h>

#include "cli_runner.h"
#include "lchf/train_option_table.h"
#include "option_table_checks.h"
#include "test_support.h"
#include "train_flags.h"

namespace lchf::cli {
namespace {

using detector::TrainRequest;
using detector::trainOptionTable;

TrainRequest oneObject() {
  TrainRequest r;
  r.obj_id = 1;
  return r;
}

TrainRequest parse(std::vector<std::string> args) {
  std::string features = "rgbd";
  return test::parseFlags<TrainRequest>([&](CLI::App* app, TrainRequest* r) { addTrainFlags(app, r, &features); },
                                        oneObject(), std::move(args));
}

TEST(TrainOptionTable, DefaultsValidateAndEveryPartIsLiftedOnce) {
  EXPECT_EQ(oneObject().validate(), "");
  // The request's own 2 rows, the forest's 10, the viewpoints' 3, the training data's 3, the patch's 3.
  EXPECT_EQ(test::expectWellFormed(trainOptionTable()), 21u);
  EXPECT_EQ(trainOptionTable().size(), detector::trainRequestOwnOptionTable().size() +
                                           detector::forestOptionTable().size() + detector::trainingDataOptionTable().size() +
                                           detector::patchOptionTable().size() + 3u);
}

TEST(TrainOptionTable, ValidateEnforcesEveryLimitAndNamesTheMember) {
  test::expectValidateEnforcesEveryLimit(trainOptionTable(), oneObject());
}

TEST(TrainOptionTable, LiftedRowsReachTheirPartsMembers) {
  TrainRequest r = oneObject();
  for (const auto& spec : trainOptionTable()) {
    if (spec.member == "forest.trees") spec.set(&r, 7);
    if (spec.member == "training.viewpoints.level") spec.set(&r, 3);
    if (spec.member == "training.viewpoints.upper_hemisphere_only") spec.set(&r, 1);
    if (spec.member == "training.patch_stride_px") spec.set(&r, 5);
    if (spec.member == "patch.z_check_mm") spec.set(&r, 12.5);
  }
  EXPECT_EQ(r.forest.trees, 7);
  EXPECT_EQ(r.training.viewpoints.level, 3);
  EXPECT_TRUE(r.training.viewpoints.upper_hemisphere_only);
  EXPECT_EQ(r.training.patch_stride_px, 5);
  EXPECT_EQ(r.patch.z_check_mm, 12.5);
  // The parts' own validate() names the member without the prefix.
  detector::ForestOptions forest;
  forest.trees = 0;
  EXPECT_EQ(forest.validate(), "trees: must be 1 to 64 (got 0)");
}

TEST(TrainFlags, EveryOptionIsSettableFromTheCommandLine) {
  test::expectEverySettableFromItsFlag<TrainRequest>(trainOptionTable(), oneObject(), parse);
  EXPECT_EQ(parse({"--radius", "500", "800"}).training.viewpoints.radii_mm, (std::vector<double>{500.0, 800.0}));
}

TEST(TrainFlags, LchfTrainTakesEveryFlagOfTheTable) {
  const test::TempDir dir;
  std::string help;
  ASSERT_EQ(test::runLchf("train --help", dir / "help.log", &help), 0) << help;
  for (const auto& spec : trainOptionTable()) {
    EXPECT_NE(help.find("--" + spec.flag), std::string::npos) << spec.flag;
    EXPECT_NE(help.find(spec.help.substr(0, 30)), std::string::npos) << spec.flag;
  }
}

}  // namespace
}  // namespace lchf::cli
