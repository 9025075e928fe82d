#pragma once
// Drost et al.'s point-pair features (CVPR 2010) through OpenCV contrib's
// cv::ppf_match_3d::PPF3DDetector, the other baseline of the paper: the model's surface sampled
// with normals is hashed into point-pair features once; a frame's depth is back-projected,
// subsampled (matching is quadratic in scene points, so it must be, to finish in seconds),
// given normals, and matched; the best poses are refined by OpenCV's own ICP and verified by
// the same depth-consistency check as LINEMOD.
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <vector>

#include "baselines/baseline_types.h"
#include "geometry/camera.h"
#include "model/object_model.h"

namespace cv::ppf_match_3d {
class PPF3DDetector;
}

namespace lchf::baselines {

struct PpfOptions {
  int model_points = 4000;              // sampled on the mesh surface, area-weighted
  // Of the model diameter: the feature grid. A finer grid takes OpenCV's PPF far longer to
  // train (docs/platform-notes has the times); ICP recovers the accuracy.
  double relative_sampling_step = 0.1;
  double scene_reference_step = 0.2;    // fraction of the sampled scene points used as references
  double max_scene_depth_mm = 3000.0;   // farther points are dropped before matching
  int poses_to_refine = 8;              // best-voted poses refined and checked
  // The table or bin floor, found by RANSAC, is removed before matching: a plane collects
  // most point-pair votes and would crowd out the objects.
  bool remove_dominant_plane = true;
  uint64_t seed = 1;
  std::string validate() const;
};

class PpfBaseline {
 public:
  PpfBaseline(std::shared_ptr<const ObjectModel> model, int obj_id, const PpfOptions& options = {});
  ~PpfBaseline();
  PpfBaseline(const PpfBaseline&) = delete;
  PpfBaseline& operator=(const PpfBaseline&) = delete;

  std::vector<BaselineDetection> detect(const cv::Mat& depth_mm, const Intrinsics& intrinsics,
                                        const BaselineOptions& options = {}) const;
  const cv::Mat& modelCloud() const { return model_cloud_; }  // N x 6 CV_32F: x y z nx ny nz

 private:
  std::shared_ptr<const ObjectModel> model_;
  int obj_id_;
  PpfOptions options_;
  cv::Mat model_cloud_;
  std::unique_ptr<cv::ppf_match_3d::PPF3DDetector> detector_;
};

// Removes the points within tolerance of the plane most points lie on (when it holds a fifth
// of them at least).
void removeDominantPlane(std::vector<cv::Vec3f>* points, double tolerance_mm, uint64_t seed);

// Points with normals sampled uniformly on a mesh's surface (face normals), N x 6 CV_32F.
cv::Mat sampleSurface(const ObjectModel& model, int points, uint64_t seed);

}  // namespace lchf::baselines
