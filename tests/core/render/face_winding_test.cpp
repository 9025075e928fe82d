// Skipping back faces (ObjectModel::winding, render/face_winding.h): the rasteriser skips the
// faces turned away from the camera only for a mesh whose winding is known, and checkWinding
// knows it only for meshes whose renders it leaves unchanged (closed, wound one way).
#include "render/face_winding.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "render/rasterizer.h"
#include "test_support.h"

namespace lchf {
namespace {

const Intrinsics kCamera{500.0, 500.0, 319.5, 239.5, 640, 480};

ObjectModel flipped(ObjectModel m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  return m;
}

}  // namespace

TEST(FaceWinding, TheRasteriserSkipsOnlyTheFacesTurnedAwayOfAKnownWinding) {
  // One square, wound counter-clockwise seen from -z: it faces a camera looking along +z.
  ObjectModel square;
  square.vertices = {{-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}};
  square.faces = {{0, 3, 2}, {0, 2, 1}};
  const Rigid3d facing(Eigen::Matrix3d::Identity(), {0, 0, 1000});
  const Rigid3d turned_away(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix(), {0, 0, 1000});
  for (ObjectModel::Winding w : {ObjectModel::Winding::kUnknown, ObjectModel::Winding::kOutward, ObjectModel::Winding::kInward}) {
    square.winding = w;
    const int front = cv::countNonZero(render(kCamera, {{&square, facing}}).depth_mm > 0.0f);
    const int back = cv::countNonZero(render(kCamera, {{&square, turned_away}}).depth_mm > 0.0f);
    EXPECT_EQ(front > 0, w != ObjectModel::Winding::kInward) << static_cast<int>(w);
    EXPECT_EQ(back > 0, w != ObjectModel::Winding::kOutward) << static_cast<int>(w);
  }
}

TEST(FaceWinding, AClosedMeshRendersTheSameWithoutItsBackFaces) {
  ObjectModel box = test::makeBox(120, 80, 50);  // wound outwards
  const WindingCheck check = checkWinding(box);
  EXPECT_EQ(check.winding, ObjectModel::Winding::kOutward);
  EXPECT_EQ(check.outward_changed, 0.0);
  const WindingCheck inward = checkWinding(flipped(box));
  EXPECT_EQ(inward.winding, ObjectModel::Winding::kInward);
  EXPECT_GT(inward.outward_changed, 0.9);  // skipping its front faces leaves the insides
  EXPECT_EQ(inward.inward_changed, 0.0);
  // From an awkward pose, bit for bit the render with every face.
  const Rigid3d pose = test::poseAt(box, test::awkwardRotation(), {30, -20, 700});
  const RenderResult all = render(kCamera, {{&box, pose}});
  box.winding = check.winding;
  const RenderResult skipped = render(kCamera, {{&box, pose}});
  ASSERT_GT(cv::countNonZero(all.depth_mm > 0.0f), 1000);
  EXPECT_EQ(cv::countNonZero(all.depth_mm != skipped.depth_mm), 0);
  EXPECT_EQ(cv::countNonZero(all.instance_id != skipped.instance_id), 0);
  EXPECT_EQ(all.drawn, skipped.drawn);
}

TEST(FaceWinding, AnOpenOrMixedMeshKeepsEveryFace) {
  // A box without its lid (a bin): looking in, the inner walls are back faces.
  ObjectModel bin = test::makeBox(120, 80, 50);
  bin.faces.erase(bin.faces.begin() + 2, bin.faces.begin() + 4);  // the +z side
  const WindingCheck open = checkWinding(bin);
  EXPECT_EQ(open.winding, ObjectModel::Winding::kUnknown);
  EXPECT_GT(open.outward_changed, 0.005);
  // Half the faces wound one way, half the other.
  ObjectModel mixed = test::makeBox(120, 80, 50);
  for (size_t f = 0; f < mixed.faces.size(); f += 2) std::swap(mixed.faces[f][1], mixed.faces[f][2]);
  EXPECT_EQ(checkWinding(mixed).winding, ObjectModel::Winding::kUnknown);
  // Nothing to render: unknown, no throw.
  EXPECT_EQ(checkWinding(ObjectModel{}).winding, ObjectModel::Winding::kUnknown);
}

}  // namespace lchf
