// The Train Forest dialog, made from the core's training option table: every option has a field
// with the table's limits, the dialog starts at the core's defaults exactly (2/3 stays 2/3, not
// the 0.667 its field shows), shows a request it is given, and refuses an output folder that does
// not exist with a message instead of closing.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>

#include "lchf/train_option_table.h"
#include "option_fields_checks.h"
#include "test_support.h"
#include "train_dialog.h"

namespace lchf::widgets {
namespace {

detector::TrainRequest requestFor(int obj_id) {
  detector::TrainRequest r;
  r.obj_id = obj_id;
  return r;
}

TEST(TrainDialog, HasAFieldWithTheTablesLimitsForEveryOption) {
  const test::TempDir dir;
  TrainDialog dialog({3, 5}, QString::fromStdString(dir.path().string()));
  test::expectFieldsFollowTheTable<detector::TrainRequest>(&dialog, detector::trainOptionTable(),
                                                           [&] { return dialog.request(); }, requestFor(3));
}

TEST(TrainDialog, StartsAtTheCoresDefaultsAndShowsARequestItIsGiven) {
  const test::TempDir dir;
  TrainDialog dialog({3, 5}, QString::fromStdString(dir.path().string()));
  const detector::TrainRequest shown = dialog.request(), defaults = requestFor(3);
  EXPECT_EQ(shown.obj_id, 3);
  for (const auto& spec : detector::trainOptionTable()) EXPECT_EQ(spec.get(shown), spec.get(defaults)) << spec.member;
  EXPECT_EQ(shown.patch_fraction, 2.0 / 3.0);  // exactly, though the field shows 0.667
  EXPECT_EQ(shown.patch.feature_set, defaults.patch.feature_set);
  EXPECT_EQ(dialog.validationError(), "");
  EXPECT_EQ(dialog.outputPath().toStdString(), (dir / "obj_000003.lchf").string());

  detector::TrainRequest wanted = requestFor(5);
  wanted.forest.trees = 4;
  wanted.training.viewpoints.level = 1;
  wanted.training.simulate_sensor = true;
  wanted.patch_fraction = 0.5;
  wanted.patch.feature_set = detector::FeatureSet::kDepthOnly;
  dialog.setRequest(wanted);
  const detector::TrainRequest again = dialog.request();
  EXPECT_EQ(again.obj_id, 5);
  for (const auto& spec : detector::trainOptionTable()) EXPECT_EQ(spec.get(again), spec.get(wanted)) << spec.member;
  EXPECT_EQ(again.patch.feature_set, detector::FeatureSet::kDepthOnly);
  EXPECT_EQ(dialog.outputPath().toStdString(), (dir / "obj_000005.lchf").string());  // follows the object
}

TEST(TrainDialog, RefusesAMissingOutputFolderWithAMessage) {
  const test::TempDir dir;
  TrainDialog dialog({3}, QString::fromStdString(dir.path().string()));
  dialog.setOutputPath(QString::fromStdString((dir / "no_such_folder" / "f.lchf").string()));
  dialog.accept();
  EXPECT_NE(dialog.errorLabel()->text().indexOf("does not exist"), -1) << dialog.errorLabel()->text().toStdString();
  EXPECT_NE(dialog.result(), QDialog::Accepted);
}

}  // namespace
}  // namespace lchf::widgets
