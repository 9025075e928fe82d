// Writes the valid seeds the generated dataset does not give (scripts/fuzz.sh runs it): an
// annotation project with a keypoint in two frames, two cameras and an instance.
#include <cstdio>
#include <filesystem>

#include "annotation/project.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR\n");
    return 2;
  }
  using namespace lchf::annotation;
  AnnotationProject p;
  p.dataset_root = "../data";
  p.scene_id = 1;
  p.reference_im_id = 0;
  Keypoint k;
  k.label = "corner";
  k.observations[0] = {{320.5, 240.25}, LiftedPoint{{10, -20, 800}, {0.5, -0.25}, 0.8}};
  k.observations[4] = {{300.0, 250.0}, std::nullopt};
  p.keypoints[1] = k;
  p.cameras[0] = {lchf::Rigid3d(), Provenance::kReference, "2026-12-17T18:00:00Z"};
  p.cameras[4] = {lchf::Rigid3d(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix(), {5, 0, 3}),
                  Provenance::kKeypoints, "2026-12-17T18:01:00Z"};
  p.instances[1] = {2, lchf::Rigid3d(Eigen::Matrix3d::Identity(), {0, 0, 800}), Provenance::kIcp, "2026-12-17T18:02:00Z"};
  p.notes = "seed";
  saveProject(std::filesystem::path(argv[1]) / "project.json", p);
  return 0;
}
