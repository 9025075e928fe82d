// `lchf track`: the cameras of a scene's frames by automatic tracking
// (annotation/camera_tracking.h), written into the scene's annotation project (the file the
// studio's Annotate tab opens), keeping its keypoints, instances and notes.
#include <cstdio>
#include <memory>

#include "annotation/project.h"
#include "annotation/project_registration.h"
#include "commands.h"
#include "progress_bar.h"

namespace lchf::cli {
namespace {

struct TrackCommandOptions {
  std::string dataset;
  int scene = 0;
  int reference = -1;
  std::string project;
};

int runTrack(const TrackCommandOptions& o) {
  const auto dataset = Dataset::open(o.dataset);
  const auto scene = dataset->scene(o.scene);
  const std::filesystem::path project_file =
      o.project.empty() ? annotation::defaultProjectFile(scene->layout.dir) : std::filesystem::path(o.project);
  std::error_code ec;
  annotation::AnnotationProject project;
  const bool existing = std::filesystem::exists(project_file, ec);
  if (existing) {
    project = annotation::loadProject(project_file);
  } else {
    const std::vector<int> ids = scene->imageIds();
    project.dataset_root = std::filesystem::absolute(dataset->root());
    project.split = dataset->split();
    project.scene_id = o.scene;
    project.reference_im_id = ids.empty() ? 0 : ids[ids.size() / 2];  // the middle: the shortest chains to both ends
  }
  if (o.reference >= 0) {
    if (!project.cameras.empty() && o.reference != project.reference_im_id && project.cameras.count(o.reference) == 0) {
      std::fprintf(stderr, "error: --reference %d: the project's world is frame %d's camera; frame %d has no camera to "
                           "anchor a new reference\n", o.reference, project.reference_im_id, o.reference);
      return 2;
    }
    project.reference_im_id = o.reference;
  }
  ProgressBar progress;
  annotation::TrackingResult result;
  try {
    const std::vector<annotation::TrackingFrame> frames = annotation::trackingFramesOf(*dataset, o.scene, &progress);
    result = annotation::trackCameras(frames, project.reference_im_id, annotation::sightingsOf(project), {}, &progress);
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled: the project is as it was\n");
    return 130;
  }
  std::printf("%-6s %-8s %-10s %-9s %-9s %s\n", "image", "tracked", "aligned to", "agreement", "rms (mm)", "");
  for (const auto& [im_id, f] : result.frames) {
    std::printf("%-6d %-8s %-10s %-9.3f %-9s %s\n", im_id, f.tracked ? (f.from_keypoints ? "keypoint" : "yes") : "FAILED",
                f.aligned_to >= 0 ? std::to_string(f.aligned_to).c_str() : "-", f.agreement,
                f.residual_mm >= 0 ? std::to_string(f.residual_mm).substr(0, 5).c_str() : "-", f.failure.c_str());
  }
  annotation::applyTracking(&project, result, annotation::timestampNow());
  annotation::saveProject(project_file, project);
  std::printf("%zu of %zu frame(s) tracked, reference %d; wrote %s%s\n", result.world_from_cam.size(), result.frames.size(),
              project.reference_im_id, project_file.c_str(), existing ? " (its keypoints and instances kept)" : "");
  if (result.failed() > 0)
    std::printf("%d frame(s) failed: click one keypoint in each and in a tracked frame (studio, Keypoints tab), then track again\n",
                result.failed());
  return 0;
}

}  // namespace

std::function<int()> addTrackCommand(CLI::App& app) {
  auto o = std::make_shared<TrackCommandOptions>();
  CLI::App* cmd = app.add_subcommand("track", "Register a scene's cameras by automatic RGB-D tracking, into its annotation project");
  cmd->add_option("--dataset", o->dataset, "BOP dataset")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--scene", o->scene, "scene id")->capture_default_str();
  cmd->add_option("--reference", o->reference,
                  "the image whose camera is the world (default: the project's, or the middle frame for a new project)");
  cmd->add_option("--project", o->project, "annotation project file (default: lchf_annotation.json in the scene folder)");
  return [cmd, o]() { return cmd->parsed() ? runTrack(*o) : -1; };
}

}  // namespace lchf::cli
