#include "lchf/training_data.h"

#include <opencv2/imgproc.hpp>

#include <random>

#include "lchf/train_option_table.h"
#include "render/rasterizer.h"
#include "synth/sensor_model.h"

namespace lchf::detector {

std::string TrainingDataOptions::validate() const {
  if (std::string e = viewpoints.validate(); !e.empty()) return "viewpoints." + e;
  if (std::string e = validateByTable(trainingDataOptionTable(), *this); !e.empty()) return e;
  if (camera.width < 64 || camera.height < 64 || camera.fx <= 0) return "camera: at least 64x64, positive focal";
  if (std::string e = modalities.validate(); !e.empty()) return "modalities." + e;
  return "";
}

Eigen::Quaternionf rayFrame(const Eigen::Vector3f& p) {
  return Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), p.normalized());
}

TrainingData buildTrainingData(const ObjectModel& model, const TrainingDataOptions& options,
                               const PatchOptions& patch_options, ProgressSink* progress) {
  const std::vector<Rigid3d> views = sampleViewpoints(options.viewpoints);
  TrainingData data;
  RenderOptions render_options;
  render_options.want_colour = true;
  render_options.want_normals = options.simulate_sensor;  // for the grazing-angle dropout
  std::mt19937_64 sensor_rng(options.sensor_seed);
  synth::SensorOptions sensor;
  sensor.lighting_changes = false;  // per-frame lighting is the generator's, not the sensor's
  render_options.background = cv::Vec3b(0, 0, 0);
  const Eigen::Vector3f centre_in_model = model.bboxCentre();
  RenderResult r;
  for (size_t v = 0; v < views.size(); ++v) {
    const Rigid3d& cam_from_model = views[v];
    renderInto(options.camera, {{&model, cam_from_model}}, render_options, &r);
    if (r.drawn.area() == 0) continue;
    // Crop with a margin of half the largest patch so every feature lookup stays inside.
    const float z_min = static_cast<float>(cam_from_model.translation.z() - model.diameter() / 2.0);
    const int margin = static_cast<int>(patchSidePx(patch_options.side_mm, options.camera.fx, std::max(50.0f, z_min)) / 2) + 4;
    const cv::Rect crop = cv::Rect(r.drawn.x - margin, r.drawn.y - margin, r.drawn.width + 2 * margin,
                                   r.drawn.height + 2 * margin) & cv::Rect(0, 0, options.camera.width, options.camera.height);
    TrainingView view;
    view.intrinsics = options.camera;
    view.intrinsics.cx -= crop.x;
    view.intrinsics.cy -= crop.y;
    view.intrinsics.width = crop.width;
    view.intrinsics.height = crop.height;
    cv::Mat colour = r.colour(crop).clone(), depth = r.depth_mm(crop).clone();
    if (options.simulate_sensor) {
      synth::applyDepthSensorModel(sensor, view.intrinsics, r.normals(crop).clone(), sensor_rng, &depth);
      synth::applyColourNoise(sensor, sensor_rng, &colour);
    }
    view.modalities = computeModalities(colour, depth, view.intrinsics, options.modalities);
    const cv::Mat mask = r.instance_id(crop) > 0;
    const Eigen::Vector3f centre_in_cam = (cam_from_model * centre_in_model.cast<double>()).cast<float>();
    const Eigen::Quaternionf cam_from_model_q(cam_from_model.rotation.cast<float>());
    const int view_index = static_cast<int>(data.views.size());
    for (int y = options.patch_stride_px / 2; y < crop.height; y += options.patch_stride_px) {
      for (int x = options.patch_stride_px / 2; x < crop.width; x += options.patch_stride_px) {
        if (!mask.at<uint8_t>(y, x)) continue;
        TrainingPatch patch;
        patch.view = view_index;
        patch.centre = {x, y};
        patch.templ = extractTemplate(view.modalities, mask, view.intrinsics, patch.centre, patch_options);
        if (patch.templ.features.size() < 4) continue;  // featureless: would match anything
        const float z = depth.at<float>(y, x);
        if (!(z > 0.0f)) continue;  // a sensor hole at the centre
        const Eigen::Vector3f point = view.intrinsics.backProject(x, y, z).cast<float>();
        const Eigen::Quaternionf ray = rayFrame(point);
        patch.offset_in_ray = ray.conjugate() * (centre_in_cam - point);
        patch.rotation_in_ray = ray.conjugate() * cam_from_model_q;
        data.patches.push_back(std::move(patch));
      }
    }
    data.views.push_back(std::move(view));
    reportProgress(progress, "rendering training views", static_cast<long>(v + 1), static_cast<long>(views.size()));
  }
  return data;
}

}  // namespace lchf::detector
