#include "eval/pose_error.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <limits>

namespace lchf::eval {

double addError(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : points) sum += (estimate * p.cast<double>() - truth * p.cast<double>()).norm();
  return sum / static_cast<double>(points.size());
}

double adiError(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth) {
  if (points.empty()) return 0.0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) {
    const Eigen::Vector3d q = truth * p.cast<double>();
    cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<int> index(1);
  std::vector<float> sq_dist(1);
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector3d e = estimate * p.cast<double>();
    tree.nearestKSearch(pcl::PointXYZ(static_cast<float>(e.x()), static_cast<float>(e.y()), static_cast<float>(e.z())), 1,
                        index, sq_dist);
    sum += std::sqrt(static_cast<double>(sq_dist[0]));
  }
  return sum / static_cast<double>(points.size());
}

double adiErrorBruteForce(const std::vector<Eigen::Vector3f>& points, const Rigid3d& estimate, const Rigid3d& truth) {
  if (points.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector3d e = estimate * p.cast<double>();
    double best = std::numeric_limits<double>::max();
    for (const auto& q : points) best = std::min(best, (e - truth * q.cast<double>()).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(points.size());
}

std::vector<Eigen::Vector3f> evaluationPoints(const ObjectModel& model, size_t max_points) {
  if (model.vertices.size() <= max_points) return model.vertices;
  std::vector<Eigen::Vector3f> out;
  const double step = static_cast<double>(model.vertices.size()) / max_points;
  for (size_t i = 0; i < max_points; ++i) out.push_back(model.vertices[static_cast<size_t>(i * step)]);
  return out;
}

double poseError(const std::vector<Eigen::Vector3f>& points, bool symmetric, const Rigid3d& estimate,
                 const Rigid3d& truth) {
  return symmetric ? adiError(points, estimate, truth) : addError(points, estimate, truth);
}

}  // namespace lchf::eval
