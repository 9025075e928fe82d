#pragma once
// The pose search's inner score (lchf/pose_search.h, poseAgreement) for points already turned
// into the camera frame: what the search evaluates millions of times per peak. Eight points at
// a time with AVX2 where the CPU has it (checked at run time); the scalar path computes the
// same, bit for bit: each point's term is computed with the same operations in the same order,
// and the terms are summed one by one in point order, with the same early exit.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "geometry/camera.h"
#include "lchf/pose_search.h"

namespace lchf::detector::detail {

inline constexpr float kRingWeight = 0.5f;  // per ring point, against +1 per surface point

// Points placed by a pose, as the score reads them: `count` surface points (minus the centre,
// camera frame) with their chromaticities, and `ring_count` points just outside the
// silhouette. Structure of arrays, each padded with zeros to a multiple of 8, so the AVX2 path
// loads eight coordinates where it gathered them from packed vectors (six gathers fewer per
// eight points: a fifth of the accurate preset's time was this score).
struct PlacedPoints {
  std::vector<float> x, y, z, b, g, r;
  std::vector<float> ring_x, ring_y, ring_z;
  size_t count = 0, ring_count = 0;

  void resize(size_t count, size_t ring_count);
  void setPoint(size_t i, const Eigen::Vector3f& p, const Eigen::Vector3f& chroma) {
    x[i] = p.x(), y[i] = p.y(), z[i] = p.z(), b[i] = chroma.x(), g[i] = chroma.y(), r[i] = chroma.z();
  }
  void setRing(size_t i, const Eigen::Vector3f& p) { ring_x[i] = p.x(), ring_y[i] = p.y(), ring_z[i] = p.z(); }
};

// The points placed about `centre`. With `beat` > -1 it gives up (returns -2) before a block
// of eight points once even +1 for every point left could not reach `beat`; a score below
// `beat` may also come back as itself (when only the last block fell short). `allow_simd` false forces the scalar path (the tests
// compare both).
double placedAgreement(const PlacedPoints& points, const Eigen::Vector3f& centre, const PoseSearchImage& image,
                       const Intrinsics& k, float tolerance, double beat = -2.0, bool allow_simd = true);

}  // namespace lchf::detector::detail
