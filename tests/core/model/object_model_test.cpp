#include "model/object_model.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"
#include "util/atomic_file.h"

namespace lchf {

TEST(ObjectModel, BoxDiameterBBoxAndNormals) {
  ObjectModel box = test::makeBox(30, 40, 120);
  EXPECT_NEAR(box.diameter(), std::sqrt(30.0 * 30 + 40 * 40 + 120 * 120), 1e-4);
  EXPECT_TRUE(box.bboxMin().isApprox(Eigen::Vector3f(-15, -20, -60)));
  EXPECT_TRUE(box.bboxSize().isApprox(Eigen::Vector3f(30, 40, 120)));
  box.computeNormalsIfMissing();
  ASSERT_EQ(box.normals.size(), 8u);
  // Corner normals point outward, along the corner's diagonal direction.
  for (size_t i = 0; i < 8; ++i) EXPECT_GT(box.normals[i].dot(box.vertices[i]), 0.0f);
}

TEST(ObjectModel, DiameterMatchesBruteForce) {
  std::mt19937 rng(7);
  std::normal_distribution<float> n(0.0f, 50.0f);
  std::vector<Eigen::Vector3f> pts(700);
  for (auto& p : pts) p = {n(rng), 0.5f * n(rng), 2.0f * n(rng)};
  double brute = 0;
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j) brute = std::max(brute, double((pts[i] - pts[j]).norm()));
  EXPECT_NEAR(pointSetDiameter(pts), brute, 1e-3);
}

TEST(ObjectModel, PlyRoundTripKeepsNormalsAndColours) {
  test::TempDir dir;
  ObjectModel box = test::makeBox(10, 20, 30);
  box.computeNormalsIfMissing();
  for (size_t i = 0; i < box.vertices.size(); ++i) box.colours.push_back({uint8_t(i * 30), 100, 200});
  saveObjectModelPly(dir / "box.ply", box);
  const ObjectModel loaded = loadObjectModel(dir / "box.ply", 4);
  EXPECT_EQ(loaded.obj_id, 4);
  ASSERT_EQ(loaded.vertices.size(), box.vertices.size());
  ASSERT_EQ(loaded.faces.size(), box.faces.size());
  ASSERT_EQ(loaded.colours.size(), box.colours.size());
  for (size_t i = 0; i < box.vertices.size(); ++i) {
    EXPECT_TRUE(loaded.vertices[i].isApprox(box.vertices[i]));
    EXPECT_NEAR(loaded.normals[i].dot(box.normals[i]), 1.0f, 1e-5);
    EXPECT_EQ(loaded.colours[i], box.colours[i]);
  }
  EXPECT_NEAR(loaded.diameter(), box.diameter(), 1e-4);
}

TEST(ObjectModel, LoadsObjAndStl) {
  test::TempDir dir;
  test::writeText(dir / "tri.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 2 3\nf 1 2 4\n");
  const ObjectModel obj = loadObjectModel(dir / "tri.obj");
  EXPECT_EQ(obj.faces.size(), 2u);
  EXPECT_NEAR(obj.diameter(), std::sqrt(200.0), 1e-4);
  test::writeText(dir / "tri.stl",
                  "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 5 0 0\nvertex 0 5 0\n"
                  "endloop\nendfacet\nendsolid t\n");
  const ObjectModel stl = loadObjectModel(dir / "tri.stl");
  EXPECT_EQ(stl.faces.size(), 1u);
}

// Polygons are fanned into triangles by the loader itself (not by assimp's triangulation,
// which aborted on malformed files): a quad becomes two triangles covering it, and points and
// lines give none.
TEST(ObjectModel, PolygonsBecomeTrianglesPointsAndLinesNone) {
  test::TempDir dir;
  test::writeText(dir / "quad.obj", "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nf 1 2 3 4\nl 1 3\n");
  const ObjectModel obj = loadObjectModel(dir / "quad.obj");
  ASSERT_EQ(obj.faces.size(), 2u);
  double area = 0.0;
  for (const auto& f : obj.faces) {
    area += 0.5 * (obj.vertices[f[1]] - obj.vertices[f[0]]).cross(obj.vertices[f[2]] - obj.vertices[f[0]]).norm();
  }
  EXPECT_NEAR(area, 100.0, 1e-4);
  test::writeText(dir / "pentagon.ply",
                  "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                  "0 0 0\n2 0 0\n3 1 0\n1 2 0\n-1 1 0\n5 0 1 2 3 4\n");
  const ObjectModel ply = loadObjectModel(dir / "pentagon.ply");
  EXPECT_EQ(ply.faces.size(), 3u);
  EXPECT_EQ(ply.vertices.size(), 5u);
}

TEST(ObjectModel, BadFilesGiveClearErrors) {
  test::TempDir dir;
  EXPECT_DATA_ERROR(loadObjectModel(dir / "none.ply"), ErrorKind::kMissingFile, "none.ply");
  test::writeText(dir / "garbage.ply", "this is not a mesh");
  EXPECT_DATA_ERROR(loadObjectModel(dir / "garbage.ply"), ErrorKind::kBadModel, "garbage.ply");
  // Points only, no faces.
  test::writeText(dir / "points.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
                  "0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_DATA_ERROR(loadObjectModel(dir / "points.ply"), ErrorKind::kBadModel, "points.ply");
  // Truncated binary PLY: header promises more than the file holds.
  ObjectModel box = test::makeBox(10, 10, 10);
  saveObjectModelPly(dir / "full.ply", box);
  std::string bytes = readFile(dir / "full.ply");
  test::writeText(dir / "truncated.ply", bytes.substr(0, bytes.size() - 40));
  EXPECT_DATA_ERROR(loadObjectModel(dir / "truncated.ply"), ErrorKind::kBadModel, "truncated");
  test::writeText(dir / "cut_header.ply", bytes.substr(0, 60));
  EXPECT_DATA_ERROR(loadObjectModel(dir / "cut_header.ply"), ErrorKind::kBadModel, "cut_header.ply");
  test::writeText(dir / "cut_ascii.ply",
                  "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                  "0 0 0\n1 0 0\n");
  EXPECT_DATA_ERROR(loadObjectModel(dir / "cut_ascii.ply"), ErrorKind::kBadModel, "truncated");
}

}  // namespace lchf
