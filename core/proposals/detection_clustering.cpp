#include "proposals/detection_clustering.h"

#include <algorithm>
#include <numeric>

#include "proposals/symmetric_pose.h"

namespace lchf::proposals {
namespace {

// How far a detection lies from a cluster's mean, in units of the options' reach (<= 1: within),
// the larger of the translation and the rotation part.
double reachOf(const WorldDetection& d, const Rigid3d& mean, const ModelInfo& info, const ClusterOptions& options) {
  const double t = (centreOf(d.world_from_model, info) - centreOf(mean, info)).norm() / (options.translation_fraction * info.diameter);
  const double r = symmetricRotationDistanceDeg(mean, d.world_from_model, info) / options.rotation_deg;
  return std::max(t, r);
}

bool hasFrame(const std::vector<WorldDetection>& detections, const std::vector<int>& members, int im_id) {
  return std::any_of(members.begin(), members.end(), [&](int m) { return detections[m].im_id == im_id; });
}

// Each detection (in `order`) to the nearest cluster within reach with no detection of its
// frame, or a new cluster seeded by it when `may_seed`; means kept current as members join.
std::vector<DetectionCluster> assign(const std::vector<WorldDetection>& detections, const std::vector<int>& order,
                                     std::vector<DetectionCluster> clusters, bool may_seed, const ModelsInfo& infos,
                                     const ClusterOptions& options) {
  for (DetectionCluster& c : clusters) c.members.clear();
  for (int i : order) {
    const WorldDetection& d = detections[i];
    const ModelInfo& info = infos.at(d.obj_id);
    DetectionCluster* nearest = nullptr;
    double nearest_reach = 1.0;
    for (DetectionCluster& c : clusters) {
      if (c.obj_id != d.obj_id || hasFrame(detections, c.members, d.im_id)) continue;
      const double reach = reachOf(d, c.world_from_model, info, options);
      if (reach <= nearest_reach) {
        nearest_reach = reach;
        nearest = &c;
      }
    }
    if (nearest == nullptr) {
      if (may_seed) clusters.push_back({d.obj_id, d.world_from_model, {i}, 0.0});
      continue;
    }
    nearest->members.push_back(i);
    if (may_seed) nearest->world_from_model = meanPose(detections, nearest->members, info);
  }
  std::erase_if(clusters, [](const DetectionCluster& c) { return c.members.empty(); });
  for (DetectionCluster& c : clusters) {
    c.world_from_model = meanPose(detections, c.members, infos.at(c.obj_id));
    c.score_sum = 0.0;
    for (int m : c.members) c.score_sum += detections[m].score;
  }
  return clusters;
}

}  // namespace

Rigid3d meanPose(const std::vector<WorldDetection>& detections, const std::vector<int>& members, const ModelInfo& info) {
  const Rigid3d& first = detections.at(members.front()).world_from_model;
  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d translation_sum = Eigen::Vector3d::Zero();
  double weight_sum = 0.0;
  for (int m : members) {
    // Scores can be zero or tiny: every member counts a little.
    const double w = std::max(detections[m].score, 1e-6);
    const Rigid3d aligned = closestSymmetricPose(first, detections[m].world_from_model, info);
    rotation_sum += w * aligned.rotation;
    translation_sum += w * aligned.translation;
    weight_sum += w;
  }
  return {nearestRotation(rotation_sum / weight_sum), translation_sum / weight_sum};
}

std::vector<DetectionCluster> clusterDetections(const std::vector<WorldDetection>& detections, const ModelsInfo& infos,
                                                const ClusterOptions& options) {
  std::vector<int> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return detections[a].score > detections[b].score; });
  std::vector<DetectionCluster> clusters = assign(detections, order, {}, true, infos, options);
  // One more pass against the settled means; detections that now reach none are dropped
  // (their own cluster, had they seeded one, would have been a single-frame one).
  clusters = assign(detections, order, std::move(clusters), false, infos, options);
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const DetectionCluster& a, const DetectionCluster& b) { return a.score_sum > b.score_sum; });
  return clusters;
}

}  // namespace lchf::proposals
