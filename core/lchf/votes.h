#pragma once
// The detector's votes and the buffers that hold them (internal to lchf/detector.cpp; a header
// of its own so the inference reads as the algorithm).
#include <Eigen/Geometry>
#include <vector>

#include <opencv2/core.hpp>

#include "util/huge_page_allocator.h"

namespace lchf::detector::detail {

// A vote of one (patch, tree, leaf mode): computed once per frame, as they do not change
// between iterations; only their weights p_fg x mode weight do (Eq. 6-7).
struct Vote {
  Eigen::Vector3f centre;
  Eigen::Quaternionf rotation;  // cam_from_model
  float u = 0.0f, v = 0.0f;     // where the centre projects
  int patch = 0;
  int pixel = 0;                // row-major index of the pixel nearest (u, v)
  int leaf = 0;
  float mode_weight = 0.0f;
};

// A vote with its weight in the current round, as the localisation passes them around.
struct VoteRef {
  const Vote* vote;
  float weight;
  const Vote* operator->() const { return vote; }
};

// A round's 2D vote maps, one per turn of the in-plane search.
struct VoteMaps {
  std::vector<cv::Mat> mass;   // [turn] CV_32F, smoothed
  std::vector<cv::Mat> raw;    // [turn] CV_32F, the unsmoothed sums
  std::vector<cv::Mat> depth;  // [turn] CV_32F, weight x depth sums
  cv::Mat total() const {
    if (mass.size() == 1) return mass.front();
    cv::Mat sum = mass.front().clone();
    for (size_t r = 1; r < mass.size(); ++r) sum += mass[r];
    return sum;
  }
};

// Every vote of a detection, per tree grouped by (in-plane turn, image row) with where each
// group starts, and the current round's weights (lchf/vote_cache.h fills them).
struct VoteCache {
  std::vector<HugePageVector<Vote>> votes;   // [tree] (10-15 MB each with the in-plane search)
  std::vector<std::vector<int>> row_starts;  // [tree][turn x rows + row]: where the group starts (+ 1: the end)
  std::vector<std::vector<float>> weights;   // [tree][vote]
};

// The vote buffers and maps of a detection, kept per thread between detections: a 640x480
// frame's votes are 15 MB (120 MB with the in-plane search) and its maps 2.4 MB per turn, and
// fresh pages cost more than computing the votes (docs/performance.md). The next detection on
// the thread takes them over (an Inference swaps them in and back out, so nested or concurrent
// detections stay independent).
struct Workspace {
  VoteMaps maps;
  VoteCache cache;
};

Workspace& threadWorkspace();

}  // namespace lchf::detector::detail
