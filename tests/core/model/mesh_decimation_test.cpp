// The verification's coarse mesh (model/mesh_decimation.h): far fewer triangles, the same
// depth (5 mm), silhouette and colours, well within the verification's 15 mm tolerance.
#include "model/mesh_decimation.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "dataset/dataset.h"
#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf {
namespace {

const Intrinsics kCamera{575.0, 575.0, 319.5, 239.5, 640, 480};

struct Comparison {
  double iou = 0.0;             // of the two silhouettes
  double depth_within_5mm = 0;  // share of the common pixels
  double colour_within_24 = 0;  // share of the common pixels whose colour differs by at most 24 per channel
};

Comparison compareRenders(const ObjectModel& a, const ObjectModel& b, const Rigid3d& pose) {
  RenderOptions options;
  options.want_colour = true;
  const RenderResult ra = render(kCamera, {{&a, pose}}, options), rb = render(kCamera, {{&b, pose}}, options);
  long both = 0, either = 0, close = 0, same_colour = 0;
  for (int y = 0; y < kCamera.height; ++y) {
    for (int x = 0; x < kCamera.width; ++x) {
      const float za = ra.depth_mm.at<float>(y, x), zb = rb.depth_mm.at<float>(y, x);
      either += za > 0 || zb > 0;
      if (!(za > 0 && zb > 0)) continue;
      ++both;
      close += std::abs(za - zb) <= 5.0f;
      const cv::Vec3b ca = ra.colour.at<cv::Vec3b>(y, x), cb = rb.colour.at<cv::Vec3b>(y, x);
      same_colour += std::abs(ca[0] - cb[0]) <= 24 && std::abs(ca[1] - cb[1]) <= 24 && std::abs(ca[2] - cb[2]) <= 24;
    }
  }
  Comparison c;
  c.iou = either > 0 ? static_cast<double>(both) / either : 0.0;
  c.depth_within_5mm = both > 0 ? static_cast<double>(close) / both : 0.0;
  c.colour_within_24 = both > 0 ? static_cast<double>(same_colour) / both : 0.0;
  return c;
}

void expectCoarseButFaithful(const ObjectModel& model, double cell_fraction, double at_most_faces_share) {
  const double diameter = model.diameter();
  const ObjectModel coarse = clusterVertices(model, cell_fraction * diameter);
  EXPECT_LT(coarse.faces.size(), at_most_faces_share * model.faces.size()) << model.faces.size() << " faces";
  EXPECT_EQ(coarse.colours.size(), coarse.vertices.size());
  EXPECT_EQ(coarse.normals.size(), coarse.vertices.size());
  for (const Eigen::Matrix3d& rotation : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), test::awkwardRotation()}) {
    // At the distance where the object spans about 150 pixels.
    const Rigid3d pose = test::poseAt(model, rotation, Eigen::Vector3d(20, -10, 575.0 * diameter / 150.0));
    const Comparison c = compareRenders(model, coarse, pose);
    EXPECT_GT(c.iou, 0.95);
    EXPECT_GT(c.depth_within_5mm, 0.95);
    EXPECT_GT(c.colour_within_24, 0.85);
  }
}

TEST(MeshDecimation, AScannedLinemodMeshLosesMostOfItsTriangles) {
  // Needs ../shared/data/real_rgbd (the LINEMOD meshes); skipped when absent.
  const auto root = test::realRgbdDataset();
  if (root.empty()) GTEST_SKIP() << "../shared/data/real_rgbd is absent";
  const auto dataset = Dataset::open(root);
  for (int obj_id : {1, 5, 8}) {  // the ape (11,678 triangles), the can (45,666), the driller (25,306)
    SCOPED_TRACE(obj_id);
    expectCoarseButFaithful(*dataset->model(obj_id), 0.04, 0.3);
  }
}

TEST(MeshDecimation, NoCellOrACellLargerThanTheMeshLeavesItAsItIs) {
  const ObjectModel box = test::makeBox(50, 60, 70);
  EXPECT_EQ(clusterVertices(box, 0.0).faces.size(), box.faces.size());
  EXPECT_EQ(clusterVertices(box, -1.0).faces.size(), box.faces.size());
  EXPECT_EQ(clusterVertices(box, 1000.0).faces.size(), box.faces.size());  // everything in one cell
  ObjectModel empty;
  EXPECT_TRUE(clusterVertices(empty, 1.0).faces.empty());
}

}  // namespace
}  // namespace lchf
