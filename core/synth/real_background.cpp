#include "synth/real_background.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dataset/dataset.h"
#include "geometry/depth_cloud.h"
#include "util/error.h"

namespace lchf::synth {
namespace fs = std::filesystem;
namespace {

constexpr double kPlaneToleranceMm = 12.0;
constexpr double kOnPlaneMm = 30.0;

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace

bool RealBackground::showsPlaneAt(const Eigen::Vector2d& xy, int margin_px) const {
  const Eigen::Vector3d p = cam_from_support * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
  if (p.z() <= 1.0) return false;
  const Eigen::Vector2d uv = intrinsics.project(p);
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  if (u < margin_px || v < margin_px || u >= depth_mm.cols - margin_px || v >= depth_mm.rows - margin_px) return false;
  const float measured = depth_mm.at<float>(v, u);
  return measured > 0 && std::abs(measured - p.z()) < kOnPlaneMm;
}

std::pair<int, int> parseFrameRef(const std::string& text) {
  const size_t colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    size_t used_scene = 0, used_image = 0;
    const int scene = std::stoi(text.substr(0, colon), &used_scene);
    const int image = std::stoi(text.substr(colon + 1), &used_image);
    if (used_scene != colon || used_image != text.size() - colon - 1 || scene < 0 || image < 0) {
      throw std::invalid_argument("trailing text");
    }
    return {scene, image};
  } catch (const std::logic_error&) {
    throw std::invalid_argument("'" + text + "' is not a frame SCENE:IMAGE (e.g. 900:4)");
  }
}

std::vector<std::pair<int, int>> parseFrameRefs(const std::vector<std::string>& texts) {
  std::vector<std::pair<int, int>> refs;
  for (const std::string& text : texts) refs.push_back(parseFrameRef(text));
  return refs;
}

std::optional<SupportPlane> findSupportPlane(const cv::Mat& depth_mm, const Intrinsics& intrinsics, uint64_t seed) {
  const ColouredCloud cloud = backProjectDepth(depth_mm, intrinsics, cv::Mat(), 4);
  std::optional<Plane> plane = fitDominantPlane(cloud.points, kPlaneToleranceMm, seed, 0.1);
  if (!plane) return std::nullopt;
  // The camera (the origin) on the positive side: the normal points up, out of the table.
  if (plane->offset < 0) plane->normal = -plane->normal, plane->offset = -plane->offset;
  const Eigen::Vector3d z = plane->normal.cast<double>();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - z * z.x();
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitY() - z * z.y();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d cam_r_support;
  cam_r_support << x, y, z;
  // The origin where the optical axis meets the plane, else the inliers' centroid.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const double along = -plane->offset / z.z();
  if (z.z() < -1e-3 && along > 0 && along < 10000) {
    origin = Eigen::Vector3d(0, 0, along);
  } else {
    int n = 0;
    for (const auto& p : cloud.points) {
      if (std::abs(plane->signedDistance(p)) < kPlaneToleranceMm) origin += p.cast<double>(), ++n;
    }
    origin /= std::max(1, n);
  }
  SupportPlane support{Rigid3d(cam_r_support, origin), {}, {}};
  const Rigid3d support_from_cam = support.cam_from_support.inverse();
  std::vector<double> xs, ys;
  for (const auto& p : cloud.points) {
    if (std::abs(plane->signedDistance(p)) >= kPlaneToleranceMm) continue;
    const Eigen::Vector3d q = support_from_cam * p.cast<double>();
    xs.push_back(q.x());
    ys.push_back(q.y());
  }
  support.area_min = {percentile(xs, 0.15), percentile(ys, 0.15)};
  support.area_max = {percentile(xs, 0.85), percentile(ys, 0.85)};
  return support;
}

namespace {

std::vector<std::pair<int, int>> framesOrAll(const Dataset& dataset, const std::vector<std::pair<int, int>>& frames) {
  if (!frames.empty()) return frames;
  std::vector<std::pair<int, int>> all;
  for (int scene_id : dataset.sceneIds()) {
    for (int im_id : dataset.scene(scene_id)->imageIds()) all.emplace_back(scene_id, im_id);
  }
  return all;
}

// The frame with its image size in its intrinsics; DataError when it is not there or has no depth.
Frame loadDepthFrame(const Dataset& dataset, int scene_id, int im_id) {
  const auto scene = dataset.scene(scene_id);
  if (!scene->cameras.count(im_id)) {
    throw DataError(ErrorKind::kInvalidValue, scene->layout.sceneCamera(), std::to_string(im_id),
                    "no such image in scene " + std::to_string(scene_id));
  }
  Frame frame = dataset.loadFrame(scene_id, im_id);
  if (!frame.hasDepth()) throw DataError(ErrorKind::kMissingFile, scene->layout.depth(im_id), "", "a background frame needs depth");
  frame.camera.intrinsics.width = frame.colour.cols;
  frame.camera.intrinsics.height = frame.colour.rows;
  return frame;
}

}  // namespace

std::vector<RealBackground> loadRealBackgrounds(const fs::path& dataset_root, const std::vector<std::pair<int, int>>& frames) {
  const auto dataset = Dataset::open(dataset_root);
  std::vector<RealBackground> out;
  for (const auto& [scene_id, im_id] : framesOrAll(*dataset, frames)) {
    const Frame frame = loadDepthFrame(*dataset, scene_id, im_id);
    const auto support = findSupportPlane(frame.depth_mm, frame.camera.intrinsics);
    if (!support) {
      throw DataError(ErrorKind::kInvalidValue, dataset->scene(scene_id)->layout.depth(im_id), "",
                      "no plane (table top or floor) covers a tenth of the depth: nothing to place the objects on");
    }
    out.push_back({scene_id, im_id, frame.camera.intrinsics, frame.colour, frame.depth_mm, support->cam_from_support,
                   support->area_min, support->area_max});
  }
  return out;
}

std::vector<BackgroundFrame> loadBackgroundFrames(const fs::path& dataset_root, const std::vector<std::pair<int, int>>& frames) {
  const auto dataset = Dataset::open(dataset_root);
  std::vector<BackgroundFrame> out;
  for (const auto& [scene_id, im_id] : framesOrAll(*dataset, frames)) {
    const Frame frame = loadDepthFrame(*dataset, scene_id, im_id);
    out.push_back({frame.camera.intrinsics, frame.colour, frame.depth_mm});
  }
  return out;
}

void compositeOverReal(const cv::Mat& real_colour, const cv::Mat& real_depth_mm, const cv::Mat& render_colour,
                       const cv::Mat& clean_depth_mm, const cv::Mat& sensed_depth_mm, cv::Mat* colour, cv::Mat* depth_mm) {
  const cv::Size size = real_colour.size();
  for (const cv::Mat* m : {&real_depth_mm, &render_colour, &clean_depth_mm, &sensed_depth_mm}) {
    if (m->size() != size) throw std::invalid_argument("compositeOverReal: images of different sizes");
  }
  if (real_colour.type() != CV_8UC3 || render_colour.type() != CV_8UC3 || real_depth_mm.type() != CV_32F ||
      clean_depth_mm.type() != CV_32F || sensed_depth_mm.type() != CV_32F) {
    throw std::invalid_argument("compositeOverReal: colours must be CV_8UC3 and depths CV_32F");
  }
  *colour = real_colour.clone();
  *depth_mm = real_depth_mm.clone();
  for (int v = 0; v < size.height; ++v) {
    const float* clean = clean_depth_mm.ptr<float>(v);
    const float* real = real_depth_mm.ptr<float>(v);
    const float* sensed = sensed_depth_mm.ptr<float>(v);
    const cv::Vec3b* rendered = render_colour.ptr<cv::Vec3b>(v);
    cv::Vec3b* out_colour = colour->ptr<cv::Vec3b>(v);
    float* out_depth = depth_mm->ptr<float>(v);
    for (int u = 0; u < size.width; ++u) {
      if (clean[u] <= 0.0f) continue;
      if (real[u] > 0.0f && real[u] <= clean[u]) continue;  // the real surface is in front
      out_colour[u] = rendered[u];
      out_depth[u] = sensed[u];
    }
  }
}

}  // namespace lchf::synth
