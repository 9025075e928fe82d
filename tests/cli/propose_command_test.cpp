// `lchf propose` (app/cli/propose_command.cpp): proposals written into a scene's annotation
// project, accepted with --accept-all; refused with a clear message without a project or
// without the model of a forest's object.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <fstream>

#include "annotation/project.h"
#include "dataset/dataset.h"
#include "eval/pose_error.h"
#include "lchf/forest_io.h"
#include "lchf/train_object.h"
#include "synth/scene_generator.h"
#include "cli_runner.h"
#include "test_support.h"

namespace lchf::proposals {
namespace {
namespace fs = std::filesystem;

int run(const std::string& arguments, const fs::path& log, std::string* text) { return test::runLchf(arguments, log, text); }

// A generated 6-frame sequence of objects 1 and 2 whose project has the true cameras (world =
// the first camera), and a forest of each object.
struct Scene {
  test::TempDir dir;
  std::shared_ptr<Dataset> dataset;
  fs::path project_file;
  std::vector<fs::path> forests;
};
Scene& scene() {
  static Scene s = [] {
    Scene scene;
    synth::SceneGeneratorOptions options;
    options.object_ids = {1, 2};
    options.instances_per_object = 1;
    options.frames_per_scene = 6;
    options.seed = 12;
    synth::generateDataset(scene.dir / "data", options);
    scene.dataset = Dataset::open(scene.dir / "data");
    annotation::AnnotationProject project;
    project.dataset_root = scene.dataset->root();
    const std::vector<int> ids = scene.dataset->scene(0)->imageIds();
    project.reference_im_id = ids.front();
    const Rigid3d first = *scene.dataset->loadFrame(0, ids.front()).camera.cam_from_world;
    for (int im_id : ids) {
      const Rigid3d world_from_cam = first * scene.dataset->loadFrame(0, im_id).camera.cam_from_world->inverse();
      project.cameras[im_id] = {world_from_cam, annotation::Provenance::kTracked, "t"};
    }
    scene.project_file = annotation::defaultProjectFile(scene.dataset->scene(0)->layout.dir);
    annotation::saveProject(scene.project_file, project);
    for (int obj_id : options.object_ids) {
      scene.forests.push_back(scene.dir / ("obj" + std::to_string(obj_id) + ".lchf"));
      detector::saveForest(scene.forests.back(), test::annotationForest(*scene.dataset->model(obj_id), obj_id, options.intrinsics));
    }
    return scene;
  }();
  return s;
}

TEST(ProposeCommand, ProposesAndAcceptsTheInstancesOfAScene) {
  Scene& s = scene();
  test::TempDir dir;
  std::string out;
  const std::string args = "propose --dataset " + s.dataset->root().string() + " --forest " + s.forests[0].string() + " " +
                           s.forests[1].string() + " --max-frames 3 --project " + (dir / "p.json").string();
  fs::copy_file(s.project_file, dir / "p.json");
  ASSERT_EQ(run(args, dir / "propose.log", &out), 0) << out;
  annotation::AnnotationProject pending = annotation::loadProject(dir / "p.json");
  EXPECT_EQ(pending.proposals.size(), 2u) << out;
  EXPECT_TRUE(pending.instances.empty());
  EXPECT_NE(out.find("accept or reject the proposals"), std::string::npos) << out;

  ASSERT_EQ(run(args + " --accept-all", dir / "accept.log", &out), 0) << out;
  const annotation::AnnotationProject accepted = annotation::loadProject(dir / "p.json");
  EXPECT_TRUE(accepted.proposals.empty());
  ASSERT_EQ(accepted.instances.size(), 2u) << out;
  EXPECT_EQ(accepted.cameras, pending.cameras);  // the rest of the project kept
  const Frame first = s.dataset->loadFrame(0, accepted.reference_im_id);
  for (const auto& [id, instance] : accepted.instances) {
    EXPECT_EQ(instance.provenance, annotation::Provenance::kProposed);
    double best = 1e9;
    for (const GtInstance& g : first.gt) {
      if (g.obj_id != instance.obj_id) continue;
      const ModelInfo& info = s.dataset->modelsInfo().at(g.obj_id);
      best = std::min(best, eval::poseError(eval::evaluationPoints(*s.dataset->model(g.obj_id)), info.isSymmetric(),
                                            instance.world_from_model, g.cam_from_model) / info.diameter);
    }
    EXPECT_LT(best, 0.1) << "object " << instance.obj_id << " (before any ICP)";
  }
}

TEST(ProposeCommand, RefusesWithoutAProjectOrWithoutTheModelOfAForestsObject) {
  Scene& s = scene();
  test::TempDir dir;
  std::string out;
  EXPECT_EQ(run("propose --dataset " + s.dataset->root().string() + " --forest " + s.forests[0].string() + " --project " +
                    (dir / "none.json").string(),
                dir / "none.log", &out),
            2);
  EXPECT_NE(out.find("none.json: no annotation project"), std::string::npos) << out;
  // A dataset without object 1's model (a new one made by lchf import has an empty models/).
  synth::SceneGeneratorOptions other;
  other.object_ids = {3};
  other.frames_per_scene = 1;
  synth::generateDataset(dir / "other", other);
  fs::copy_file(s.project_file, dir / "p.json");
  EXPECT_EQ(run("propose --dataset " + (dir / "other").string() + " --forest " + s.forests[0].string() + " --project " +
                    (dir / "p.json").string(),
                dir / "model.log", &out),
            2);
  EXPECT_NE(out.find("no model of object(s) 1"), std::string::npos) << out;
}

}  // namespace
}  // namespace lchf::proposals
