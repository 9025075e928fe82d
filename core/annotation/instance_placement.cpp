#include "annotation/instance_placement.h"

#include <numeric>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "render/rasterizer.h"

namespace lchf::annotation {

PlacementResult placeFromPointPairs(const std::vector<Eigen::Vector3d>& model_points,
                                    const std::vector<Eigen::Vector3d>& scene_points, const RigidFitOptions& options) {
  PlacementResult result;
  const RigidFitResult fit = fitRigid(model_points, scene_points, options);
  if (!fit.ok()) {
    result.failure = "point pairs: " + fit.failure;
    return result;
  }
  result.world_from_model = fit.target_from_source;
  result.inliers = fit.inliers;
  result.rmse = fit.rmse_mm;
  return result;
}

PlacementResult placeFromImagePoints(const std::vector<Eigen::Vector3d>& model_points,
                                     const std::vector<Eigen::Vector2d>& pixels, const Intrinsics& k,
                                     const Rigid3d& world_from_cam, const PnpOptions& options) {
  PlacementResult result;
  if (model_points.size() != pixels.size()) {
    result.failure = "PnP: different numbers of model points and image points";
    return result;
  }
  if (model_points.size() < 4) {
    result.failure = "PnP: need at least 4 image points, got " + std::to_string(model_points.size());
    return result;
  }
  if (!(k.fx > 0.0) || !(k.fy > 0.0)) {
    result.failure = "PnP: the frame's intrinsics are not valid";
    return result;
  }
  if (const std::string why = degeneracyOf(model_points, 1.0); !why.empty()) {
    result.failure = "PnP: model " + why;
    return result;
  }
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (size_t i = 0; i < pixels.size(); ++i) {
    if (!model_points[i].allFinite() || !pixels[i].allFinite()) {
      result.failure = "PnP: point " + std::to_string(i) + " is not finite";
      return result;
    }
    object.emplace_back(model_points[i].x(), model_points[i].y(), model_points[i].z());
    image.emplace_back(pixels[i].x(), pixels[i].y());
  }
  cv::Mat camera_matrix;
  cv::eigen2cv(k.matrix(), camera_matrix);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  bool solved = false;
  try {
    if (object.size() < 6) {
      // Too few points for RANSAC to mean anything: with 4 OpenCV falls back to P3P on three of
      // them and a fourth to choose among its solutions, which a pixel of click noise sends to
      // the wrong one, centimetres off (docs/annotation.md). SQPnP is the global least-squares
      // optimum over all of them.
      solved = cv::solvePnP(object, image, camera_matrix, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP);
      inliers.resize(object.size());
      std::iota(inliers.begin(), inliers.end(), 0);
    } else {
      solved = cv::solvePnPRansac(object, image, camera_matrix, cv::noArray(), rvec, tvec, false, options.iterations,
                                  static_cast<float>(options.reprojection_threshold_px), options.confidence, inliers,
                                  cv::SOLVEPNP_ITERATIVE);
    }
    if (solved && inliers.size() >= 4) {
      // The minimal-sample pose, polished on all its inliers.
      std::vector<cv::Point3d> inlier_object;
      std::vector<cv::Point2d> inlier_image;
      for (int i : inliers) {
        inlier_object.push_back(object[static_cast<size_t>(i)]);
        inlier_image.push_back(image[static_cast<size_t>(i)]);
      }
      cv::solvePnPRefineLM(inlier_object, inlier_image, camera_matrix, cv::noArray(), rvec, tvec);
    }
  } catch (const cv::Exception& e) {
    result.failure = std::string("PnP failed: ") + e.what();
    return result;
  }
  if (!solved || inliers.size() < 4) {
    result.failure = "PnP: no pose explains 4 or more of the image points within " +
                     std::to_string(options.reprojection_threshold_px) + " px";
    return result;
  }
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(r, rotation);
  cv::cv2eigen(tvec, translation);
  const Rigid3d cam_from_model(nearestRotation(rotation), translation);
  double sum_sq = 0.0;
  for (int i : inliers) {
    const Eigen::Vector3d xc = cam_from_model * model_points[static_cast<size_t>(i)];
    if (!(xc.z() > 0.0)) {
      result.failure = "PnP: the solution puts the object behind the camera";
      return result;
    }
    sum_sq += (k.project(xc) - pixels[static_cast<size_t>(i)]).squaredNorm();
  }
  result.world_from_model = world_from_cam * cam_from_model;
  result.inliers = inliers;
  result.rmse = std::sqrt(sum_sq / static_cast<double>(inliers.size()));
  return result;
}

namespace {

// The model surface that the cameras actually saw: rendered in a few views spread over the
// sequence, minus what the measured depth shows to be hidden behind something else.
std::vector<Eigen::Vector3f> visibleModelPoints(const ObjectModel& model, const Rigid3d& world_from_model,
                                                const std::vector<RegisteredDepth>& views,
                                                const InstanceIcpOptions& options) {
  std::vector<Eigen::Vector3f> model_points;
  const size_t view_count = std::min(views.size(), static_cast<size_t>(std::max(1, options.max_views)));
  for (size_t v = 0; v < view_count; ++v) {
    const RegisteredDepth& view = views[v * views.size() / view_count];
    const Rigid3d cam_from_model = camFromModel(view.world_from_cam, world_from_model);
    const RenderResult r = render(view.intrinsics, {{&model, cam_from_model}});
    if (r.drawn.area() == 0) continue;
    const bool has_depth = !view.depth_mm.empty() && view.depth_mm.type() == CV_32FC1 &&
                           view.depth_mm.size() == r.depth_mm.size();
    const Rigid3d model_from_cam = cam_from_model.inverse();
    for (int y = r.drawn.y; y < r.drawn.y + r.drawn.height; y += options.render_stride_px) {
      for (int x = r.drawn.x; x < r.drawn.x + r.drawn.width; x += options.render_stride_px) {
        const float z = r.depth_mm.at<float>(y, x);
        if (!(z > 0.0f)) continue;
        if (has_depth) {
          const float measured = view.depth_mm.at<float>(y, x);
          if (!(measured > 0.0f) || z - measured > options.visibility_delta_mm) continue;
        }
        model_points.push_back((model_from_cam * view.intrinsics.backProject(x, y, z)).cast<float>());
      }
    }
  }
  return model_points;
}

InstanceFit fitToScene(const Rigid3d& world_from_model, const std::vector<Eigen::Vector3f>& model_points,
                       const std::vector<Eigen::Vector3f>& near, const std::vector<Eigen::Vector3f>* normals,
                       const InstanceIcpOptions& options) {
  InstanceFit fit;
  fit.world_from_model = world_from_model;
  fit.model_points = static_cast<int>(model_points.size());
  fit.scene_points = static_cast<int>(near.size());
  const PointIcpResult icp = alignPoints(model_points, near, world_from_model, options.icp, normals);
  if (!icp.ok()) {
    fit.failure = icp.failure;
    return fit;
  }
  fit.world_from_model = icp.target_from_source;
  fit.rmse_mm = icp.rmse_mm;
  fit.inlier_fraction = icp.inlier_fraction;
  return fit;
}

}  // namespace

InstanceFit refineInstanceWithIcp(const ObjectModel& model, const Rigid3d& world_from_model,
                                  const std::vector<Eigen::Vector3f>& scene_cloud,
                                  const std::vector<RegisteredDepth>& views, const InstanceIcpOptions& options) {
  if (views.empty()) {
    InstanceFit fit;
    fit.world_from_model = world_from_model;
    fit.failure = "ICP: no registered frame to see the model from";
    return fit;
  }
  const std::vector<Eigen::Vector3f> near =
      cropToInstance(scene_cloud, model.bboxMin(), model.bboxSize(), world_from_model, options.crop_margin_mm);
  return fitToScene(world_from_model, visibleModelPoints(model, world_from_model, views, options), near, nullptr, options);
}

InstanceFit refineInstanceWithIcp(const ObjectModel& model, const Rigid3d& world_from_model,
                                  const OrientedCloud& scene_cloud, const std::vector<RegisteredDepth>& views,
                                  const InstanceIcpOptions& options) {
  if (views.empty()) {
    InstanceFit fit;
    fit.world_from_model = world_from_model;
    fit.failure = "ICP: no registered frame to see the model from";
    return fit;
  }
  const OrientedCloud near =
      cropToInstance(scene_cloud, model.bboxMin(), model.bboxSize(), world_from_model, options.crop_margin_mm);
  return fitToScene(world_from_model, visibleModelPoints(model, world_from_model, views, options), near.points,
                    &near.normals, options);
}

cv::Mat depthDifferenceMap(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& measured,
                           const Intrinsics& k) {
  Intrinsics sized = k;
  if (sized.width <= 0 || sized.height <= 0) {
    sized.width = measured.cols;
    sized.height = measured.rows;
  }
  cv::Mat difference(sized.height, sized.width, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const bool usable = !measured.empty() && measured.type() == CV_32FC1 && measured.cols == sized.width &&
                      measured.rows == sized.height;
  if (!usable) return difference;
  const RenderResult r = render(sized, {{&model, cam_from_model}});
  for (int y = r.drawn.y; y < r.drawn.y + r.drawn.height; ++y) {
    for (int x = r.drawn.x; x < r.drawn.x + r.drawn.width; ++x) {
      const float z = r.depth_mm.at<float>(y, x), m = measured.at<float>(y, x);
      if (z > 0.0f && m > 0.0f && std::isfinite(m)) difference.at<float>(y, x) = z - m;
    }
  }
  return difference;
}

}  // namespace lchf::annotation
