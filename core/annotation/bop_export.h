#pragma once
// A project to a complete BOP scene, and existing BOP annotations into a project.
#include <filesystem>
#include <vector>

#include "annotation/project.h"
#include "dataset/dataset.h"

namespace lchf::annotation {

struct ExportOptions {
  double visibility_delta_mm = 15.0;  // BOP's tolerance for mask_visib
  // When the target folder is not the dataset's own scene folder, copy rgb/ and depth/ so the
  // result is a complete scene.
  bool copy_images = true;
};

struct ExportSummary {
  int frames = 0;              // frames with a camera pose and ground truth
  int instances = 0;           // ground-truth entries over all frames
  std::vector<int> unregistered;  // frames written without pose and without ground truth
};

// Writes scene_camera.json (the dataset's intrinsics and depth_scale, with the registered
// cam_R_w2c / cam_t_w2c), scene_gt.json (cam_from_model = cam_from_world * world_from_model of
// every instance, in instance-id order), scene_gt_info.json and mask/, mask_visib/ (rendered
// against the measured depth) into `scene_dir`. Throws DataError for a missing model or frame
// and on write failures.
ExportSummary exportBopScene(const AnnotationProject& project, const Dataset& dataset,
                             const std::filesystem::path& scene_dir, const ExportOptions& options = {});

// A project for a scene of `dataset`. With camera poses in scene_camera.json the world is the
// dataset's and every posed frame is registered (provenance imported); without, the reference
// frame's camera is the world and only it is registered. Instances: the ground truth of the
// reference frame, moved to the world. `reference_im_id` < 0 picks the first image. Throws
// DataError for an unknown scene or reference frame.
AnnotationProject importBopScene(const Dataset& dataset, int scene_id, int reference_im_id = -1);

}  // namespace lchf::annotation
