// Silhouette evidence (lchf/verification.h): a pose must stand out of the measured depth. The
// false detections on real clutter were meshes laid into continuous surfaces (boxes, heaps,
// walls); these scenes make each case by rendering.
#include <gtest/gtest.h>

#include "lchf/verification.h"
#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf::detector {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

// Depth of the given instances rendered together (0 where nothing is).
cv::Mat depthOf(const std::vector<RenderInstance>& instances) { return render(kCamera, instances).depth_mm.clone(); }

Rigid3d at(const ObjectModel& model, double x, double y, double z) {
  return test::poseAt(model, Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z));
}

TEST(SilhouetteEvidence, AnObjectBeforeAWallStandsOutAndIsExplained) {
  const ObjectModel box = test::makeBox(80, 80, 80);
  const ObjectModel wall = test::makeBox(3000, 3000, 10);
  const Rigid3d truth = at(box, 0, 0, 1000);
  const cv::Mat depth = depthOf({{&box, truth}, {&wall, at(wall, 0, 0, 1400)}});
  RenderResult buffer;
  const SilhouetteEvidence e = silhouetteEvidence(box, truth, depth, kCamera, 15.0, &buffer);
  EXPECT_GT(e.contrast, 0.95);
  EXPECT_GT(e.explained, 0.95);
}

TEST(SilhouetteEvidence, AMeshLaidIntoAContinuousSurfaceDoesNotStandOut) {
  // A slab whose front face is where the box's front face would be: inside the silhouette the
  // depth agrees everywhere (what the depth verification sees), outside it continues.
  const ObjectModel box = test::makeBox(80, 80, 80);
  const ObjectModel slab = test::makeBox(600, 600, 80);
  const Rigid3d laid_in = at(box, 40, -30, 1000);
  const cv::Mat depth = depthOf({{&slab, at(slab, 0, 0, 1000)}});
  RenderResult buffer;
  const SilhouetteEvidence e = silhouetteEvidence(box, laid_in, depth, kCamera, 15.0, &buffer);
  EXPECT_GT(e.explained, 0.95);
  EXPECT_GE(e.contrast, 0.0);
  EXPECT_LT(e.contrast, 0.05);
}

TEST(SilhouetteEvidence, AnOccluderAroundTheObjectCountsForNeither) {
  // A nearer board hides the box's left half and the ring beside it: the rest of the ring
  // still sees the wall behind, so the box stands out as much as before; half of it is explained.
  const ObjectModel box = test::makeBox(80, 80, 80);
  const ObjectModel wall = test::makeBox(3000, 3000, 10);
  const ObjectModel board = test::makeBox(400, 400, 10);
  const Rigid3d truth = at(box, 0, 0, 1000);
  const cv::Mat depth = depthOf({{&box, truth}, {&wall, at(wall, 0, 0, 1400)}, {&board, at(board, -200, 0, 700)}});
  RenderResult buffer;
  const SilhouetteEvidence e = silhouetteEvidence(box, truth, depth, kCamera, 15.0, &buffer);
  EXPECT_GT(e.contrast, 0.95);
  EXPECT_NEAR(e.explained, 0.5, 0.1);
}

TEST(SilhouetteEvidence, WithoutDepthAroundItThereIsNothingToSay) {
  const ObjectModel box = test::makeBox(80, 80, 80);
  const Rigid3d truth = at(box, 0, 0, 1000);
  const cv::Mat depth = depthOf({{&box, truth}});  // nothing measured outside the box
  RenderResult buffer;
  const SilhouetteEvidence e = silhouetteEvidence(box, truth, depth, kCamera, 15.0, &buffer);
  EXPECT_EQ(e.contrast, -1.0);
  EXPECT_GT(e.explained, 0.95);
  // And a pose nowhere in view explains nothing.
  const SilhouetteEvidence away = silhouetteEvidence(box, at(box, 0, 0, -1000), depth, kCamera, 15.0, &buffer);
  EXPECT_EQ(away.contrast, -1.0);
  EXPECT_EQ(away.explained, 0.0);
}

}  // namespace
}  // namespace lchf::detector
