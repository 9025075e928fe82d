#include "annotation/point_icp.h"

#include <pcl/common/transforms.h>
#include <pcl/search/kdtree.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "annotation/fused_cloud.h"
#include "geometry/depth_cloud.h"

namespace lchf::annotation {
namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>* normals) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    pcl::PointNormal p;
    p.x = points[i].x();
    p.y = points[i].y();
    p.z = points[i].z();
    const Eigen::Vector3f n = normals != nullptr ? (*normals)[i] : Eigen::Vector3f::Zero();
    p.normal_x = n.x();
    p.normal_y = n.y();
    p.normal_z = n.z();
    cloud->push_back(p);
  }
  return cloud;
}

// The coarse-to-fine runs, with one ICP object for all distances: its kd-tree over the target
// is built once. Returns false when ICP did not converge at the first distance.
template <typename Icp>
bool runStages(Icp& icp, const Cloud::Ptr& source, const Cloud::Ptr& target, const PointIcpOptions& options,
               Eigen::Matrix4f* total, double* rmse, pcl::search::KdTree<pcl::PointNormal>::Ptr* tree) {
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaximumIterations(options.max_iterations);
  icp.setTransformationEpsilon(1e-9);
  icp.setEuclideanFitnessEpsilon(1e-9);
  bool converged = false;
  for (double distance : options.max_correspondence_mm) {
    icp.setMaxCorrespondenceDistance(distance);
    Cloud aligned;
    icp.align(aligned, *total);
    if (!icp.hasConverged()) break;
    *total = icp.getFinalTransformation();
    *rmse = std::sqrt(icp.getFitnessScore(distance));
    converged = true;
  }
  *tree = icp.getSearchMethodTarget();
  return converged;
}

}  // namespace

PointIcpResult alignPoints(const std::vector<Eigen::Vector3f>& source, const std::vector<Eigen::Vector3f>& target,
                           const Rigid3d& initial, const PointIcpOptions& options,
                           const std::vector<Eigen::Vector3f>* target_normals) {
  PointIcpResult result;
  result.target_from_source = initial;
  if (source.size() < 10 || target.size() < 10) {
    result.failure = "too few points for ICP (" + std::to_string(source.size()) + " model/source, " +
                     std::to_string(target.size()) + " scene/target; need 10 each)";
    return result;
  }
  if (target_normals != nullptr && target_normals->size() != target.size()) {
    result.failure = "ICP: need one normal per target point";
    return result;
  }
  // PCL works in float: express both sets about the target's centroid so that large world
  // coordinates do not eat the precision of the increments.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : target) centre += p.cast<double>();
  centre /= static_cast<double>(target.size());
  std::vector<Eigen::Vector3f> moved, shifted_target;
  moved.reserve(source.size());
  for (const auto& p : source) moved.push_back((initial * p.cast<double>() - centre).cast<float>());
  for (const auto& p : target) shifted_target.push_back((p.cast<double>() - centre).cast<float>());
  const Cloud::Ptr source_cloud = toPcl(moved, nullptr);
  const Cloud::Ptr target_cloud = toPcl(shifted_target, target_normals);
  Eigen::Matrix4f total = Eigen::Matrix4f::Identity();
  double rmse = -1.0;
  pcl::search::KdTree<pcl::PointNormal>::Ptr tree;
  if (target_normals != nullptr) {
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;  // point-to-plane
    result.converged = runStages(icp, source_cloud, target_cloud, options, &total, &rmse, &tree);
  } else {
    pcl::IterativeClosestPoint<pcl::PointNormal, pcl::PointNormal> icp;
    result.converged = runStages(icp, source_cloud, target_cloud, options, &total, &rmse, &tree);
  }
  if (!result.converged) {
    result.failure = "ICP did not converge (no correspondences within " +
                     std::to_string(options.max_correspondence_mm.front()) + " mm?)";
    return result;
  }
  Cloud final_source;
  pcl::transformPointCloud(*source_cloud, final_source, total);
  pcl::Indices index(1);
  std::vector<float> d2(1);
  const float inlier_sq = static_cast<float>(options.inlier_distance_mm * options.inlier_distance_mm);
  long inliers = 0;
  for (const auto& p : final_source.points) inliers += tree->nearestKSearch(p, 1, index, d2) > 0 && d2[0] < inlier_sq;
  // delta acts in the shifted frame: x' = delta (x - c) + c.
  const Eigen::Matrix4d d = total.cast<double>();
  const Rigid3d delta_shifted(d.topLeftCorner<3, 3>(), d.topRightCorner<3, 1>());
  const Rigid3d to_centre(Eigen::Matrix3d::Identity(), -centre), from_centre(Eigen::Matrix3d::Identity(), centre);
  result.target_from_source = from_centre * delta_shifted * to_centre * initial;
  result.target_from_source.rotation = nearestRotation(result.target_from_source.rotation);
  result.rmse_mm = rmse;
  result.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(final_source.size());
  return result;
}

PointIcpResult refineFramePairWithIcp(const cv::Mat& depth_a, const Intrinsics& k_a, const cv::Mat& depth_b,
                                      const Intrinsics& k_b, const Rigid3d& initial, int stride_px,
                                      const PointIcpOptions& options) {
  if (depth_a.empty() || depth_b.empty() || depth_a.type() != CV_32FC1 || depth_b.type() != CV_32FC1) {
    PointIcpResult result;
    result.target_from_source = initial;
    result.failure = "both frames need a CV_32F depth image";
    return result;
  }
  // Point-to-plane against frame a's surface: views of a table top are mostly planes, along
  // which point-to-point ICP barely moves.
  const OrientedCloud target = fuseRegisteredOrientedClouds({{0, depth_a, k_a, Rigid3d()}}, stride_px);
  return alignPoints(backProjectDepth(depth_b, k_b, cv::Mat(), stride_px).points, target.points, initial, options,
                     &target.normals);
}

}  // namespace lchf::annotation
