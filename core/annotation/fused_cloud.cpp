#include "annotation/fused_cloud.h"

#include "geometry/depth_cloud.h"

namespace lchf::annotation {

std::vector<Eigen::Vector3f> fuseRegisteredClouds(const std::vector<RegisteredDepth>& frames, int stride_px) {
  std::vector<Eigen::Vector3f> fused;
  for (const RegisteredDepth& f : frames) {
    if (f.depth_mm.empty() || f.depth_mm.type() != CV_32FC1) continue;
    const ColouredCloud cloud = backProjectDepth(f.depth_mm, f.intrinsics, cv::Mat(), stride_px);
    const Eigen::Matrix3f r = f.world_from_cam.rotation.cast<float>();
    const Eigen::Vector3f t = f.world_from_cam.translation.cast<float>();
    fused.reserve(fused.size() + cloud.points.size());
    for (const auto& p : cloud.points) fused.push_back(r * p + t);
  }
  return fused;
}

std::vector<Eigen::Vector3f> cropToInstance(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Vector3f& bbox_min,
                                            const Eigen::Vector3f& bbox_size, const Rigid3d& world_from_model,
                                            double margin_mm) {
  const Rigid3d model_from_world = world_from_model.inverse();
  const Eigen::Matrix3f r = model_from_world.rotation.cast<float>();
  const Eigen::Vector3f t = model_from_world.translation.cast<float>();
  const Eigen::Vector3f lo = bbox_min.array() - static_cast<float>(margin_mm);
  const Eigen::Vector3f hi = (bbox_min + bbox_size).array() + static_cast<float>(margin_mm);
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : cloud) {
    const Eigen::Vector3f m = r * p + t;
    if ((m.array() >= lo.array()).all() && (m.array() <= hi.array()).all()) out.push_back(p);
  }
  return out;
}

}  // namespace lchf::annotation
