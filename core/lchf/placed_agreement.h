#pragma once
// The pose search's inner score (lchf/pose_search.h, poseAgreement) for points already turned
// into the camera frame: what the search evaluates millions of times per peak. Eight points at
// a time with AVX2 where the CPU has it (checked at run time); the scalar path computes the
// same, bit for bit: each point's term is computed with the same operations in the same order,
// and the terms are summed one by one in point order, with the same early exit.
#include <cstddef>

#include <Eigen/Core>

#include "geometry/camera.h"
#include "lchf/pose_search.h"

namespace lchf::detector::detail {

inline constexpr float kRingWeight = 0.5f;  // per ring point, against +1 per surface point

// `turned`/`chroma`: `count` surface points (minus the centre) and their chromaticities;
// `ring`: `ring_count` points just outside the silhouette. Placed about `centre`. With `beat`
// > -1 it gives up (returns -2) once even +1 for every point left could not reach `beat`.
// `allow_simd` false forces the scalar path (the tests compare both).
double placedAgreement(const Eigen::Vector3f* turned, const Eigen::Vector3f* chroma, size_t count,
                       const Eigen::Vector3f* ring, size_t ring_count, const Eigen::Vector3f& centre,
                       const PoseSearchImage& image, const Intrinsics& k, float tolerance, double beat = -2.0,
                       bool allow_simd = true);

}  // namespace lchf::detector::detail
