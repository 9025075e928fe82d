#include "baselines/ppf_baseline.h"

#include <algorithm>
#include <optional>
#include <random>
#include <stdexcept>

#include <opencv2/surface_matching.hpp>
#include <opencv2/surface_matching/ppf_helpers.hpp>

#include "baselines/depth_consistency.h"
#include "baselines/nms.h"
#include "geometry/plane_fit.h"
#include "lchf/icp_refine.h"

namespace lchf::baselines {

std::string PpfOptions::validate() const {
  if (model_points < 100) return "model_points must be at least 100";
  if (!(relative_sampling_step > 0.005 && relative_sampling_step <= 0.5)) return "relative_sampling_step must be in (0.005, 0.5]";
  if (!(scene_reference_step > 0.0 && scene_reference_step <= 1.0)) return "scene_reference_step must be in (0, 1]";
  if (!(max_scene_depth_mm > 0.0)) return "max_scene_depth_mm must be positive";
  if (poses_to_refine < 1) return "poses_to_refine must be at least 1";
  return {};
}

cv::Mat sampleSurface(const ObjectModel& model, int points, uint64_t seed) {
  std::vector<double> area(model.faces.size());
  std::vector<Eigen::Vector3f> normal(model.faces.size());
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const auto& [a, b, c] = model.faces[f];
    const Eigen::Vector3f n = (model.vertices[b] - model.vertices[a]).cross(model.vertices[c] - model.vertices[a]);
    area[f] = 0.5 * n.norm();
    normal[f] = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
  }
  if (model.faces.empty() || *std::max_element(area.begin(), area.end()) <= 0) {
    throw std::invalid_argument("the model has no surface to sample");
  }
  std::mt19937_64 rng(seed);
  std::discrete_distribution<size_t> pick(area.begin(), area.end());
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  cv::Mat out(points, 6, CV_32F);
  for (int i = 0; i < points; ++i) {
    const size_t f = pick(rng);
    const auto& [a, b, c] = model.faces[f];
    float s = unit(rng), t = unit(rng);
    if (s + t > 1.0f) s = 1.0f - s, t = 1.0f - t;
    const Eigen::Vector3f p = model.vertices[a] + s * (model.vertices[b] - model.vertices[a]) + t * (model.vertices[c] - model.vertices[a]);
    float* row = out.ptr<float>(i);
    for (int k = 0; k < 3; ++k) row[k] = p[k], row[3 + k] = normal[f][k];
  }
  return out;
}

void removeDominantPlane(std::vector<cv::Vec3f>* points, double tolerance_mm, uint64_t seed) {
  std::vector<Eigen::Vector3f> eigen_points;
  eigen_points.reserve(points->size());
  for (const cv::Vec3f& p : *points) eigen_points.emplace_back(p[0], p[1], p[2]);
  // Only a real plane: at least a fifth of the scene.
  const std::optional<Plane> plane = fitDominantPlane(eigen_points, tolerance_mm, seed, 0.2);
  if (!plane) return;
  std::erase_if(*points, [&](const cv::Vec3f& p) {
    return std::abs(plane->signedDistance(Eigen::Vector3f(p[0], p[1], p[2]))) < tolerance_mm;
  });
}

PpfBaseline::PpfBaseline(std::shared_ptr<const ObjectModel> model, int obj_id, const PpfOptions& options)
    : model_(std::move(model)), obj_id_(obj_id), options_(options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  model_cloud_ = sampleSurface(*model_, options.model_points, options.seed);
  detector_ = std::make_unique<cv::ppf_match_3d::PPF3DDetector>(options.relative_sampling_step, 0.05);
  detector_->trainModel(model_cloud_);
}

PpfBaseline::~PpfBaseline() = default;

std::vector<BaselineDetection> PpfBaseline::detect(const cv::Mat& depth_mm, const Intrinsics& k,
                                                   const BaselineOptions& options) const {
  if (depth_mm.type() != CV_32FC1) throw std::invalid_argument("PPF needs a float depth image in millimetres");
  // The scene at about the model's feature spacing: a grid of that size in the image at the
  // median depth, so matching stays in seconds.
  const double spacing_mm = options_.relative_sampling_step * model_->diameter();
  std::vector<float> depths;
  for (int y = 0; y < depth_mm.rows; y += 8)
    for (int x = 0; x < depth_mm.cols; x += 8)
      if (const float d = depth_mm.at<float>(y, x); d > 0 && d < options_.max_scene_depth_mm) depths.push_back(d);
  if (depths.size() < 20) return {};
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const int stride = std::max(1, static_cast<int>(spacing_mm * k.fx / depths[depths.size() / 2] / 2.0));
  std::vector<cv::Vec3f> points;
  for (int y = 0; y < depth_mm.rows; y += stride) {
    for (int x = 0; x < depth_mm.cols; x += stride) {
      const float z = depth_mm.at<float>(y, x);
      if (z <= 0 || z > options_.max_scene_depth_mm) continue;
      points.emplace_back(static_cast<float>((x - k.cx) / k.fx * z), static_cast<float>((y - k.cy) / k.fy * z), z);
    }
  }
  if (options_.remove_dominant_plane) removeDominantPlane(&points, 0.04 * model_->diameter(), options_.seed);
  if (points.size() < 50) return {};
  cv::Mat scene_xyz(static_cast<int>(points.size()), 3, CV_32F, points.data());
  cv::Mat scene;
  // Normals by local plane fits, turned towards the camera at the origin.
  cv::ppf_match_3d::computeNormalsPC3d(scene_xyz, scene, 12, true, cv::Vec3f(0, 0, 0));
  // relativeSceneDistance is relative to the scene's extent: give the model's spacing.
  cv::Vec3f low = points.front(), high = points.front();
  for (const cv::Vec3f& p : points) {
    for (int i = 0; i < 3; ++i) low[i] = std::min(low[i], p[i]), high[i] = std::max(high[i], p[i]);
  }
  const double extent = cv::norm(high - low);
  std::vector<cv::ppf_match_3d::Pose3DPtr> results;
  detector_->match(scene, results, options_.scene_reference_step, std::clamp(spacing_mm / std::max(1.0, extent), 0.001, 0.5));
  if (results.empty()) return {};
  if (static_cast<int>(results.size()) > options_.poses_to_refine) results.resize(options_.poses_to_refine);
  const double best_votes = static_cast<double>(std::max<size_t>(1, results.front()->numVotes));
  std::vector<BaselineDetection> out;
  for (const auto& pose : results) {
    BaselineDetection d;
    d.obj_id = obj_id_;
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r(i, j) = pose->pose(i, j);
      t[i] = pose->pose(i, 3);
    }
    d.cam_from_model = Rigid3d(nearestRotation(r), t);
    // OpenCV's own ppf_match_3d::ICP diverged here (translations of 1e6 mm from poses 10 mm
    // off), so the refinement is the same PCL ICP the LINEMOD baseline and LCHF use.
    if (options.icp_refine) {
      const detector::IcpResult icp = detector::refineWithIcp(*model_, d.cam_from_model, depth_mm, k, cv::Mat());
      if (icp.converged) d.cam_from_model = icp.cam_from_model;
    }
    t = d.cam_from_model.translation;
    d.native_score = std::min(1.0, pose->numVotes / best_votes);
    d.depth_consistency = depthConsistency(*model_, d.cam_from_model, depth_mm, k).score;
    if (d.depth_consistency < options.min_consistency || t.z() <= 0) continue;
    d.score = d.native_score * d.depth_consistency;
    out.push_back(d);
  }
  return suppressNonMaxima(std::move(out), model_->diameter() * options.nms_fraction,
                           [](const BaselineDetection& d) { return d.score; }, options.max_detections);
}

}  // namespace lchf::baselines
