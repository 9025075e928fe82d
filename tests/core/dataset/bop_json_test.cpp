#include "dataset/bop_json.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace lchf {

namespace {

Eigen::Matrix3d someRotation(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d(0.2, -1.0, 0.4).normalized()).toRotationMatrix();
}

void expectNear(const Rigid3d& a, const Rigid3d& b) {
  EXPECT_LT((a.rotation - b.rotation).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.translation - b.translation).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace

TEST(BopJson, RoundTripEveryField) {
  test::TempDir dir;
  ModelsInfo models;
  models[1] = {102.099, {-37.9, -38.8, -45.9}, {75.9, 77.6, 91.8}, {}, {}};
  models[10].diameter = 164.6;
  models[10].min = {-75, -53, -34};
  models[10].size = {150, 107, 69};
  models[10].symmetries_discrete.push_back(Rigid3d(someRotation(M_PI), {0.2, 0.7, -0.08}));
  models[11].diameter = 50;
  models[11].size = {10, 10, 50};
  models[11].symmetries_continuous.push_back({{0, 0, 1}, {0, 0, 0}});
  bop::writeModelsInfo(dir / "models_info.json", models);
  const ModelsInfo models2 = bop::readModelsInfo(dir / "models_info.json");
  ASSERT_EQ(models2.size(), 3u);
  for (const auto& [id, info] : models) {
    const ModelInfo& other = models2.at(id);
    EXPECT_EQ(other.diameter, info.diameter);
    EXPECT_EQ(other.min, info.min);
    EXPECT_EQ(other.size, info.size);
    ASSERT_EQ(other.symmetries_discrete.size(), info.symmetries_discrete.size());
    for (size_t i = 0; i < info.symmetries_discrete.size(); ++i) expectNear(other.symmetries_discrete[i], info.symmetries_discrete[i]);
    EXPECT_EQ(other.symmetries_continuous, info.symmetries_continuous);
  }
  EXPECT_TRUE(models2.at(11).isSymmetric());
  EXPECT_FALSE(models2.at(1).isSymmetric());

  SceneCameras cameras;
  cameras[0].intrinsics = {572.4114, 573.57043, 325.2611, 242.04899, 0, 0};
  cameras[0].depth_scale = 0.1;
  cameras[7] = cameras[0];
  cameras[7].cam_from_world = Rigid3d(someRotation(0.4), {100, -200, 900});
  bop::writeSceneCameras(dir / "scene_camera.json", cameras);
  const SceneCameras cameras2 = bop::readSceneCameras(dir / "scene_camera.json");
  ASSERT_EQ(cameras2.size(), 2u);
  EXPECT_EQ(cameras2.at(0).intrinsics, cameras.at(0).intrinsics);
  EXPECT_EQ(cameras2.at(0).depth_scale, 0.1);
  EXPECT_FALSE(cameras2.at(0).cam_from_world.has_value());
  ASSERT_TRUE(cameras2.at(7).cam_from_world.has_value());
  expectNear(*cameras2.at(7).cam_from_world, *cameras.at(7).cam_from_world);

  SceneGt gt;
  gt[0] = {{1, Rigid3d(someRotation(0.1), {-24.9, -15.6, 1097.2})}, {10, Rigid3d(someRotation(2.0), {1, 2, 3})}};
  gt[7] = {{11, Rigid3d(someRotation(-1.0), {0, 0, 500})}};
  bop::writeSceneGt(dir / "scene_gt.json", gt);
  const SceneGt gt2 = bop::readSceneGt(dir / "scene_gt.json");
  ASSERT_EQ(gt2.size(), 2u);
  for (const auto& [im_id, list] : gt) {
    ASSERT_EQ(gt2.at(im_id).size(), list.size());
    for (size_t i = 0; i < list.size(); ++i) {
      EXPECT_EQ(gt2.at(im_id)[i].obj_id, list[i].obj_id);
      expectNear(gt2.at(im_id)[i].cam_from_model, list[i].cam_from_model);
    }
  }

  SceneGtInfo info;
  info[0] = {{{292, 218, 33, 39}, {299, 218, 26, 39}, 1052, 1028, 718, 0.6825095057034221},
             {{-1, -1, -1, -1}, {-1, -1, -1, -1}, 0, 0, 0, 0.0}};
  bop::writeSceneGtInfo(dir / "scene_gt_info.json", info);
  EXPECT_EQ(bop::readSceneGtInfo(dir / "scene_gt_info.json"), info);

  DatasetCamera camera{{572.4114, 573.57043, 325.2611, 242.04899, 640, 480}, 1.0};
  bop::writeDatasetCamera(dir / "camera.json", camera);
  const DatasetCamera camera2 = bop::readDatasetCamera(dir / "camera.json");
  EXPECT_EQ(camera2.intrinsics, camera.intrinsics);
  EXPECT_EQ(camera2.depth_scale, camera.depth_scale);
}

TEST(BopJson, MissingFile) {
  test::TempDir dir;
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "scene_gt.json"), ErrorKind::kMissingFile, "scene_gt.json");
}

TEST(BopJson, MalformedJson) {
  test::TempDir dir;
  test::writeText(dir / "scene_gt.json", "{\"0\": [ {\"obj_id\": 1, } ");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "scene_gt.json"), ErrorKind::kMalformedJson, "scene_gt.json");
}

TEST(BopJson, WrongTypeAndCountNameTheEntry) {
  test::TempDir dir;
  const std::string r = "[1,0,0,0,1,0,0,0,1]";
  test::writeText(dir / "a.json", R"({"3": [{"obj_id": 1, "cam_R_m2c": )" + r + R"(, "cam_t_m2c": [1,2,3]},
                                          {"obj_id": 1, "cam_R_m2c": [1,0,0,0,1,0], "cam_t_m2c": [1,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "a.json"), ErrorKind::kWrongCount, "'3'[1].cam_R_m2c: expected 9 numbers, got 6");
  test::writeText(dir / "b.json", R"({"3": [{"obj_id": "one", "cam_R_m2c": )" + r + R"(, "cam_t_m2c": [1,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "b.json"), ErrorKind::kWrongType, "'3'[0].obj_id");
  test::writeText(dir / "c.json", R"({"3": [{"obj_id": 1, "cam_R_m2c": )" + r + R"(}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "c.json"), ErrorKind::kMissingField, "'3'[0].cam_t_m2c");
  test::writeText(dir / "d.json", R"({"x3": []})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "d.json"), ErrorKind::kInvalidValue, "'x3'");
  test::writeText(dir / "e.json", R"([1, 2])");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "e.json"), ErrorKind::kWrongType, "e.json");
  test::writeText(dir / "f.json", R"({"0": {"cam_K": [1,0,0,0,1,0,0,0,1], "depth_scale": "1"}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(dir / "f.json"), ErrorKind::kWrongType, "'0'.depth_scale");
}

TEST(BopJson, NotARotation) {
  test::TempDir dir;
  test::writeText(dir / "gt.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [2,0,0,0,2,0,0,0,2], "cam_t_m2c": [1,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "gt.json"), ErrorKind::kNotARotation, "'0'[0].cam_R_m2c");
  test::writeText(dir / "mirror.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [-1,0,0,0,1,0,0,0,1], "cam_t_m2c": [1,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "mirror.json"), ErrorKind::kNotARotation, "cam_R_m2c");
}

TEST(BopJson, NaNsAreRejected) {
  test::TempDir dir;
  // JSON has no NaN literal; Python's json writes NaN, nlohmann rejects it as malformed, and a
  // null (what many writers emit for NaN) is reported as a non-finite number.
  test::writeText(dir / "nan.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [NaN,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "nan.json"), ErrorKind::kMalformedJson, "nan.json");
  test::writeText(dir / "null.json", R"({"0": [{"obj_id": 1, "cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [null,2,3]}]})");
  EXPECT_DATA_ERROR(bop::readSceneGt(dir / "null.json"), ErrorKind::kNonFinite, "'0'[0].cam_t_m2c[0]");
  test::writeText(dir / "big.json", R"({"1": {"diameter": 1e999, "min_x":0,"min_y":0,"min_z":0,"size_x":1,"size_y":1,"size_z":1}})");
  EXPECT_DATA_ERROR(bop::readModelsInfo(dir / "big.json"), ErrorKind::kNonFinite, "big.json");
}

TEST(BopJson, InvalidValues) {
  test::TempDir dir;
  test::writeText(dir / "mi.json", R"({"1": {"diameter": -5, "min_x":0,"min_y":0,"min_z":0,"size_x":1,"size_y":1,"size_z":1}})");
  EXPECT_DATA_ERROR(bop::readModelsInfo(dir / "mi.json"), ErrorKind::kInvalidValue, "'1'.diameter");
  test::writeText(dir / "cam.json", R"({"0": {"cam_K": [0,0,320,0,500,240,0,0,1], "depth_scale": 1}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(dir / "cam.json"), ErrorKind::kInvalidValue, "'0'.cam_K");
  test::writeText(dir / "info.json", R"({"0": [{"bbox_obj": [1,2,3,4], "bbox_visib": [1,2,3,4], "px_count_all": 1,
      "px_count_valid": 1, "px_count_visib": 1, "visib_fract": 1.5}]})");
  EXPECT_DATA_ERROR(bop::readSceneGtInfo(dir / "info.json"), ErrorKind::kInvalidValue, "'0'[0].visib_fract");
  test::writeText(dir / "half.json", R"({"0": {"cam_K": [500,0,320,0,500,240,0,0,1], "depth_scale": 1, "cam_R_w2c": [1,0,0,0,1,0,0,0,1]}})");
  EXPECT_DATA_ERROR(bop::readSceneCameras(dir / "half.json"), ErrorKind::kMissingField, "'0'");
}

}  // namespace lchf
