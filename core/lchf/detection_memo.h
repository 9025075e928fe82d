#pragma once
// What one detection has already computed, by its exact inputs. Explaining away (the second
// pass of DetectorOptions::explain_away.explain_away_passes) finds again every peak the first pass left
// invalid, with the same votes: the same mean-shift centre, the same candidates. Their pose
// searches and renders are looked up here instead of being repeated. The keys are the inputs'
// bits, so a detection gives exactly what it gave without the memo.
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include <Eigen/Geometry>

#include "lchf/pose_search.h"
#include "lchf/verification.h"

namespace lchf::detector::detail {

template <class T>
uint64_t bitsOf(T value) {
  static_assert(sizeof(T) <= sizeof(uint64_t));
  uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(T));
  return bits;
}

using CentreKey = std::array<uint64_t, 3>;
using PoseKey = std::array<uint64_t, 7>;

inline CentreKey centreKey(const Eigen::Vector3d& c) { return {bitsOf(c.x()), bitsOf(c.y()), bitsOf(c.z())}; }

inline PoseKey poseKey(const Eigen::Quaternionf& q, const Eigen::Vector3d& c) {
  return {bitsOf(q.w()), bitsOf(q.x()), bitsOf(q.y()), bitsOf(q.z()), bitsOf(c.x()), bitsOf(c.y()), bitsOf(c.z())};
}

// A candidate pose's verification: the depth part always, the whole score once computed.
struct VerifiedPose {
  DepthAgreement depth;
  double score = -1.0;  // -1: only the depth part is known
  long score_explained = 0;
};

struct DetectionMemo {
  std::map<CentreKey, std::vector<SearchedPose>> searched;  // searchPoses by peak centre
  std::map<PoseKey, VerifiedPose> verified;                 // by candidate rotation and centre
};

}  // namespace lchf::detector::detail
