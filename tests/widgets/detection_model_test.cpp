// The studio's detection state (widgets/detection_model.h): one forest per object, results of
// an older generation dropped, the prepared objects kept only for the generation they were
// prepared in, and the signals the windows observe.
#include <gtest/gtest.h>

#include <QSignalSpy>

#include "detection_model.h"

namespace lchf::widgets {
namespace {

std::shared_ptr<const detector::Forest> forestFor(int obj_id, int trees) {
  auto f = std::make_shared<detector::Forest>();
  f->obj_id = obj_id;
  f->trees.resize(trees);
  return f;
}

TEST(DetectionModel, OneForestPerObject) {
  DetectionModel model;
  QSignalSpy changed(&model, &DetectionModel::forestsChanged);
  model.setForest(forestFor(1, 10), "a.lchf");
  model.setForest(forestFor(2, 4), "b.lchf");
  model.setForest(forestFor(1, 6), "c.lchf");  // replaces object 1's
  ASSERT_EQ(model.forests().size(), 2u);
  EXPECT_EQ(model.forests()[0].forest->obj_id, 2);
  EXPECT_EQ(model.forests()[1].path, "c.lchf");
  EXPECT_EQ(changed.count(), 3);
  // Every loaded forest votes as it is (DescentOptions::trees trims them when they are prepared).
  const auto voting = model.votingForests();
  ASSERT_EQ(voting.size(), 2u);
  EXPECT_EQ(voting[0], model.forests()[0].forest);
  EXPECT_EQ(voting[1], model.forests()[1].forest);
  model.removeForest(5);  // no such row: nothing
  model.removeForest(0);
  ASSERT_EQ(model.forests().size(), 1u);
  EXPECT_EQ(changed.count(), 4);
}

TEST(DetectionModel, ResultsOfAnOlderGenerationAreDropped) {
  DetectionModel model;
  QSignalSpy stored(&model, &DetectionModel::detectionStored);
  const int started = model.generation();
  auto detection = std::make_shared<const detector::FrameDetection>();
  EXPECT_TRUE(model.store(started, 3, 7, detection));
  EXPECT_EQ(model.detection(3, 7), detection);
  EXPECT_EQ(model.detection(3, 8), nullptr);
  ASSERT_EQ(stored.count(), 1);
  EXPECT_EQ(stored.at(0).at(1).toInt(), 7);

  auto prepared = std::make_shared<const std::vector<detector::DetectorModel>>();
  model.keepPrepared(prepared, started);
  EXPECT_EQ(model.prepared(), prepared);

  model.clear();  // the options changed: a new generation
  EXPECT_EQ(model.detection(3, 7), nullptr);
  EXPECT_EQ(model.prepared(), nullptr);
  EXPECT_FALSE(model.store(started, 3, 9, detection));  // a run started before the change
  EXPECT_EQ(model.detection(3, 9), nullptr);
  model.keepPrepared(prepared, started);
  EXPECT_EQ(model.prepared(), nullptr);
  EXPECT_EQ(stored.count(), 1);
  // A new forest is a new generation too.
  const int before = model.generation();
  model.setForest(forestFor(1, 2), "f.lchf");
  EXPECT_GT(model.generation(), before);
}

}  // namespace
}  // namespace lchf::widgets
