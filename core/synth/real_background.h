#pragma once
// Real RGB-D frames as the backgrounds of generated scenes (`lchf synth --backgrounds`): the
// objects are placed on the frame's dominant plane (its table top or floor), rendered with the
// frame's own intrinsics and composited by depth, so the real surfaces around and in front of
// them stay as the sensor measured them. Real clutter, real sensor noise, real colours; only
// the objects are ours.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "geometry/plane_fit.h"
#include "geometry/rigid3d.h"
#include "synth/scene_generator.h"

namespace lchf::synth {

struct RealBackground {
  int scene_id = 0;
  int im_id = 0;
  Intrinsics intrinsics;  // the frame's own (scene_camera.json), with the image size
  cv::Mat colour;         // CV_8UC3 BGR
  cv::Mat depth_mm;       // CV_32F, 0 = no measurement
  // The support: the dominant plane, its normal towards the camera, as a frame whose z is that
  // normal, x the camera's x along the plane, origin where the optical axis meets it.
  Rigid3d cam_from_support;
  // Where the plane is seen, in support coordinates: the central 70% of its inliers along x
  // and y. Objects are placed in this box.
  Eigen::Vector2d area_min = Eigen::Vector2d::Zero(), area_max = Eigen::Vector2d::Zero();

  // True when the point (x, y) of the plane projects inside the image, at least `margin_px`
  // from its border, onto a pixel whose measured depth lies on the plane (within 30 mm): the
  // plane itself is seen there, not a real object standing on it.
  bool showsPlaneAt(const Eigen::Vector2d& xy, int margin_px = 20) const;
};

// Parses "SCENE:IMAGE" (e.g. "900:4"). Throws std::invalid_argument naming the text otherwise.
std::pair<int, int> parseFrameRef(const std::string& text);
// Each of `texts` through parseFrameRef (the CLI's --background-images of synth and train).
std::vector<std::pair<int, int>> parseFrameRefs(const std::vector<std::string>& texts);

// The frames `frames` (scene, image) of the BOP dataset at `dataset_root` (all its frames when
// empty), each with its support plane. Throws DataError naming the file for a missing or bad
// dataset, frame, image or a frame without depth, and kInvalidValue for a frame in which no
// plane covers a tenth of the depth (nothing to stand the objects on).
std::vector<RealBackground> loadRealBackgrounds(const std::filesystem::path& dataset_root,
                                                const std::vector<std::pair<int, int>>& frames);

// The frames `frames` (all when empty) of a BOP dataset of real RGB-D frames as background
// frames for the forest's background priors (`lchf train --background-dataset`). Throws
// DataError as loadRealBackgrounds does, without the plane's requirement.
std::vector<BackgroundFrame> loadBackgroundFrames(const std::filesystem::path& dataset_root,
                                                  const std::vector<std::pair<int, int>>& frames);

// The support of a depth image: the plane frame and seen area described above, or nothing
// when no plane holds a tenth of the measured points.
struct SupportPlane {
  Rigid3d cam_from_support;
  Eigen::Vector2d area_min, area_max;
};
std::optional<SupportPlane> findSupportPlane(const cv::Mat& depth_mm, const Intrinsics& intrinsics, uint64_t seed = 1);

// Composites rendered objects over a real frame, per pixel: where the render drew a surface
// (`clean_depth_mm` > 0) in front of the real measurement, or where the real frame has no
// measurement, the pixel takes the render's colour and the sensor-model depth of the render
// (`sensed_depth_mm`, which may be 0: a hole the sensor would have had); everywhere else the
// real colour and depth stay untouched (a real surface in front of an object occludes it).
// All images share one size; colours CV_8UC3, depths CV_32F.
void compositeOverReal(const cv::Mat& real_colour, const cv::Mat& real_depth_mm, const cv::Mat& render_colour,
                       const cv::Mat& clean_depth_mm, const cv::Mat& sensed_depth_mm, cv::Mat* colour,
                       cv::Mat* depth_mm);

}  // namespace lchf::synth
