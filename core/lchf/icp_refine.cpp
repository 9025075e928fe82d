#include "lchf/icp_refine.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/common/transforms.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/icp.h>

#include "render/rasterizer.h"

namespace lchf::detector {

IcpResult refineWithIcp(const ObjectModel& model, const Rigid3d& cam_from_model, const cv::Mat& depth_mm,
                        const Intrinsics& k, const cv::Mat& mask, const IcpOptions& options) {
  IcpResult result;
  result.cam_from_model = cam_from_model;
  const RenderResult r = render(k, {{&model, cam_from_model}});
  if (r.drawn.area() == 0) return result;
  const double diameter = model.diameter();
  const Eigen::Vector3d centre = cam_from_model * model.bboxCentre().cast<double>();
  pcl::PointCloud<pcl::PointXYZ>::Ptr source(new pcl::PointCloud<pcl::PointXYZ>), target(new pcl::PointCloud<pcl::PointXYZ>);
  // The search region: the rendered box grown by a third, so a shifted hypothesis still sees
  // the object's points.
  const int gx = r.drawn.width / 3, gy = r.drawn.height / 3;
  const cv::Rect region = cv::Rect(r.drawn.x - gx, r.drawn.y - gy, r.drawn.width + 2 * gx, r.drawn.height + 2 * gy) &
                          cv::Rect(0, 0, depth_mm.cols, depth_mm.rows);
  for (int y = region.y; y < region.y + region.height; y += options.stride_px) {
    for (int x = region.x; x < region.x + region.width; x += options.stride_px) {
      const float zr = r.depth_mm.at<float>(y, x);
      if (zr > 0.0f) {
        const Eigen::Vector3d p = k.backProject(x, y, zr);
        source->push_back(pcl::PointXYZ(float(p.x()), float(p.y()), float(p.z())));
      }
      const float zm = depth_mm.at<float>(y, x);
      if (!(zm > 0.0f) || (!mask.empty() && !mask.at<uint8_t>(y, x))) continue;
      const Eigen::Vector3d q = k.backProject(x, y, zm);
      if ((q - centre).norm() > 0.75 * diameter) continue;
      target->push_back(pcl::PointXYZ(float(q.x()), float(q.y()), float(q.z())));
    }
  }
  if (source->size() < 30 || target->size() < 30) return result;
  Eigen::Matrix4f total = Eigen::Matrix4f::Identity();
  double rmse = -1.0;
  bool converged = false;
  for (double distance : {options.max_correspondence_mm, options.max_correspondence_mm / 3.0}) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    pcl::PointCloud<pcl::PointXYZ>::Ptr moved(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::transformPointCloud(*source, *moved, total);
    icp.setInputSource(moved);
    icp.setInputTarget(target);
    icp.setMaxCorrespondenceDistance(distance);
    icp.setMaximumIterations(options.max_iterations);
    icp.setTransformationEpsilon(1e-8);
    pcl::PointCloud<pcl::PointXYZ> aligned;
    icp.align(aligned);
    if (!icp.hasConverged()) break;
    total = icp.getFinalTransformation() * total;
    rmse = std::sqrt(icp.getFitnessScore(distance));
    converged = true;
  }
  if (!converged) return result;
  // Inliers: source points within 5 mm of a target point after alignment (kd-tree via ICP's
  // correspondence estimation is internal; a brute check on a subsample is enough here).
  pcl::PointCloud<pcl::PointXYZ> final_source;
  pcl::transformPointCloud(*source, final_source, total);
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(target);
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  long inliers = 0;
  for (const auto& p : final_source.points) inliers += tree.nearestKSearch(p, 1, idx, d2) > 0 && d2[0] < 25.0f;
  const Eigen::Matrix4d t = total.cast<double>();
  const Rigid3d cam_delta(t.topLeftCorner<3, 3>(), t.topRightCorner<3, 1>());
  result.cam_from_model = cam_delta * cam_from_model;
  result.cam_from_model.rotation = nearestRotation(result.cam_from_model.rotation);
  result.rmse_mm = rmse;
  result.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(final_source.size());
  result.converged = true;
  return result;
}

}  // namespace lchf::detector
