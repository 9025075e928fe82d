#pragma once
// The localisation's stages 1 and 3 as functions of the votes alone (internal to the detector):
// the peaks of a 2D vote map with non-maximum suppression, and the rotation modes of a peak's
// supporting votes.
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "lchf/vote_kernels.h"
#include "lchf/votes.h"

namespace lchf::detector::detail {

struct MapPeak {
  cv::Point pixel;
  float mass = 0.0f;       // the smoothed vote map there
  double radius_px = 0.0;  // the suppression disc: the object's half diameter at the peak's depth
};

// The vote-weighted depth of the centres voting at `peak`: the raw mass and weight x depth sums
// (`z_map`) under the Gaussian window of the map's smoothing.
double peakDepth(const cv::Mat& raw_mass, const cv::Mat& z_map, cv::Point peak, double vote_sigma_px);

// Stage 1: the `max_peaks` strongest maxima of `vote_map` (CV_32F), in order of mass, each
// suppressing a disc of `half_diameter_mm` at its depth (focal length `fx`). `scratch` is the
// suppressed copy, kept by the caller between calls.
std::vector<MapPeak> mapPeaks(const cv::Mat& vote_map, const cv::Mat& raw_mass, const cv::Mat& z_map, int max_peaks,
                              double half_diameter_mm, double fx, double vote_sigma_px, cv::Mat* scratch);

// Stage 3: up to `wanted` rotation modes of `support`, the densest first: kernel density over a
// sample of at most 300 votes, each mode the weighted mean of the votes within half the kernel
// width (cos_half_sigma) of the densest sample not yet taken.
std::vector<Eigen::Quaternionf> rotationModes(const std::vector<VoteRef>& support, int wanted, const RotationKernel& kernel,
                                              double cos_half_sigma, std::mt19937_64& rng);

}  // namespace lchf::detector::detail
