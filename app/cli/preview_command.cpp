// `lchf preview`: one frame of a dataset as a PNG, colour with ground-truth overlays beside the
// colour-mapped depth: a quick look without the studio (and the README's pictures).
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "dataset/dataset.h"
#include "dataset/images.h"
#include "render/gt_overlay.h"
#include "render/overlay.h"
#include "util/atomic_file.h"

namespace lchf::cli {
namespace {

struct PreviewOptions {
  std::string dataset;
  int scene_id = -1;  // -1: the first scene
  int frame_index = 0;
  std::string out;
};

int runPreview(const PreviewOptions& options) {
  const auto dataset = Dataset::open(options.dataset);
  if (dataset->sceneIds().empty()) {
    std::fprintf(stderr, "error: %s has no scenes\n", options.dataset.c_str());
    return 2;
  }
  const int scene_id = options.scene_id >= 0 ? options.scene_id : dataset->sceneIds().front();
  const auto ids = dataset->scene(scene_id)->imageIds();
  if (ids.empty()) {
    std::fprintf(stderr, "error: scene %d has no images (its scene_camera.json lists none)\n", scene_id);
    return 2;
  }
  if (options.frame_index < 0 || options.frame_index >= static_cast<int>(ids.size())) {
    std::fprintf(stderr, "error: scene %d has %zu frames; --frame must be 0 to %zu\n", scene_id, ids.size(), ids.size() - 1);
    return 2;
  }
  const Frame frame = dataset->loadFrame(scene_id, ids[options.frame_index]);
  std::vector<PosedModel> posed;
  std::vector<cv::Vec3b> colours;
  const std::vector<int> object_ids = dataset->objectIds();
  for (const GtInstance& g : frame.gt) {
    posed.push_back({dataset->model(g.obj_id), g.cam_from_model});
    colours.push_back(objectColour(object_ids, g.obj_id));
  }
  const cv::Mat overlay = blendInstances(frame.colour, renderInstanceIds(frame.camera.intrinsics, posed), colours, {});
  cv::Mat depth = cv::Mat::zeros(frame.colour.size(), CV_8UC3);
  if (frame.hasDepth()) {
    const auto [low, high] = robustDepthRange(frame.depth_mm);
    depth = colouriseDepth(frame.depth_mm, low, high);
    cv::putText(depth, cv::format("%.0f-%.0f mm", low, high), {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {255, 255, 255}, 2);
  }
  cv::Mat both;
  cv::hconcat(std::vector<cv::Mat>{frame.colour, overlay, depth}, both);
  writeColourImage(options.out, both);
  std::printf("wrote %s (scene %d, image %d: colour, ground-truth overlay, depth)\n", options.out.c_str(), scene_id,
              frame.im_id);
  return 0;
}

}  // namespace

std::function<int()> addPreviewCommand(CLI::App& app) {
  auto options = std::make_shared<PreviewOptions>();
  CLI::App* cmd = app.add_subcommand("preview", "Write one frame as a PNG: colour, ground-truth overlay and depth side by side");
  cmd->add_option("dataset", options->dataset, "BOP dataset folder")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--scene", options->scene_id, "scene id (default: the first)");
  cmd->add_option("--frame", options->frame_index, "frame index within the scene")->capture_default_str();
  cmd->add_option("--out", options->out, "output PNG")->required();
  return [cmd, options]() { return cmd->parsed() ? runPreview(*options) : -1; };
}

}  // namespace lchf::cli
