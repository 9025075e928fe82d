#pragma once
// The fused point cloud of all registered frames, in the world frame.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3d.h"

namespace lchf::annotation {

// One registered frame's depth: what fusion, instance ICP and export need of it.
struct RegisteredDepth {
  int im_id = 0;
  cv::Mat depth_mm;  // CV_32F millimetres, 0 = no measurement
  Intrinsics intrinsics;
  Rigid3d world_from_cam;
};

// Every `stride_px`-th pixel of every frame, transformed to the world. Frames whose depth is
// empty or not CV_32F are skipped.
std::vector<Eigen::Vector3f> fuseRegisteredClouds(const std::vector<RegisteredDepth>& frames, int stride_px = 2);

// Points with unit surface normals (pointing towards the camera that saw them).
struct OrientedCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // one per point
};

// Camera-frame points and normals of a depth image (CV_32FC3 each, NaN where undefined: no
// depth, or a depth jump within the +-step_px central differences, i.e. an edge).
void depthSurfaceMaps(const cv::Mat& depth_mm, const Intrinsics& intrinsics, int step_px, cv::Mat* points,
                      cv::Mat* normals);

// As fuseRegisteredClouds, with normals; pixels without a normal are left out.
OrientedCloud fuseRegisteredOrientedClouds(const std::vector<RegisteredDepth>& frames, int stride_px = 2,
                                           int normal_step_px = 2);

// The points of `cloud` (world frame) inside the model's bounding box grown by `margin_mm`,
// with the model at `world_from_model`: the scene points near one instance.
std::vector<Eigen::Vector3f> cropToInstance(const std::vector<Eigen::Vector3f>& cloud, const Eigen::Vector3f& bbox_min,
                                            const Eigen::Vector3f& bbox_size, const Rigid3d& world_from_model,
                                            double margin_mm);
OrientedCloud cropToInstance(const OrientedCloud& cloud, const Eigen::Vector3f& bbox_min, const Eigen::Vector3f& bbox_size,
                             const Rigid3d& world_from_model, double margin_mm);

}  // namespace lchf::annotation
