#include "lchf/placed_agreement.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace lchf::detector::detail {
namespace {

constexpr size_t kBlock = 8;

struct Projection {
  float fx, fy, cx, cy, cols, rows;
  explicit Projection(const Intrinsics& k, const PoseSearchImage& image)
      : fx(static_cast<float>(k.fx)), fy(static_cast<float>(k.fy)),
        // + 0.5: the truncation then rounds (negative coordinates are rejected before it).
        cx(static_cast<float>(k.cx) + 0.5f), cy(static_cast<float>(k.cy) + 0.5f),
        cols(static_cast<float>(image.cols())), rows(static_cast<float>(image.rows())) {}
};

// The measured cell where camera-frame point p projects (nullptr: none, or outside the image).
const PoseSearchImage::Cell* measuredAt(const Eigen::Vector3f& p, const Projection& k, const PoseSearchImage& image) {
  if (!(p.z() > 1.0f)) return nullptr;
  const float fu = k.fx * p.x() / p.z() + k.cx, fv = k.fy * p.y() / p.z() + k.cy;
  if (!(fu >= 0.0f && fv >= 0.0f && fu < k.cols && fv < k.rows)) return nullptr;
  return image.row(static_cast<int>(fv)) + static_cast<int>(fu);
}

// One surface point's term: -1 when the camera sees through where it should be, its agreement
// when on the measured surface, 0 when occluded or unmeasured.
float surfaceTerm(const Eigen::Vector3f& p, const Eigen::Vector3f& chroma, const Projection& k, const PoseSearchImage& image,
                  float tolerance, float inv_tol2) {
  const PoseSearchImage::Cell* cell = measuredAt(p, k, image);
  if (cell == nullptr || !(cell->z > 0.0f)) return 0.0f;
  const float r = cell->z - p.z();
  if (r > tolerance) return -1.0f;  // seeing through the object
  if (!(r >= -tolerance)) return 0.0f;  // an occluder
  float agreement = 1.0f;
  if (image.hasColour()) {
    // Chromaticity distance (L1) 0 -> 1, 0.15 and more -> 0.
    const float distance = (std::abs(cell->b - chroma.x()) + std::abs(cell->g - chroma.y())) + std::abs(cell->r - chroma.z());
    agreement = std::max(0.0f, 1.0f - distance / 0.15f);
  }
  return (1.0f - r * r * inv_tol2) * (0.2f + 0.8f * agreement);
}

bool ringHit(const Eigen::Vector3f& p, const Projection& k, const PoseSearchImage& image, float tolerance) {
  const PoseSearchImage::Cell* cell = measuredAt(p, k, image);
  return cell != nullptr && cell->z > 0.0f && std::abs(cell->z - p.z()) <= tolerance;
}

// Eight points' projections and cells: the lanes whose point projects into the image with a
// measurement (`valid`), the measured z and (with colour) chromaticity, and the point's z.
struct BlockCells {
  __m256 valid, z, pz, b, g, r;
};

__attribute__((target("avx2"))) inline BlockCells blockCells(const float* xs, const float* ys, const float* zs, size_t n,
                                                             const Eigen::Vector3f& centre, const Projection& k,
                                                             const PoseSearchImage& image, bool colour) {
  // The arrays are padded to whole blocks: the lanes past `n` load zeros and are masked.
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 present = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(static_cast<int>(n)), lanes));
  const __m256 px = _mm256_add_ps(_mm256_loadu_ps(xs), _mm256_set1_ps(centre.x()));
  const __m256 py = _mm256_add_ps(_mm256_loadu_ps(ys), _mm256_set1_ps(centre.y()));
  const __m256 pz = _mm256_add_ps(_mm256_loadu_ps(zs), _mm256_set1_ps(centre.z()));
  const __m256 zero = _mm256_setzero_ps();
  __m256 valid = _mm256_and_ps(present, _mm256_cmp_ps(pz, _mm256_set1_ps(1.0f), _CMP_GT_OQ));
  // As the scalar path: (fx * x) / z + cx. Lanes with z <= 1 may divide by zero: masked.
  const __m256 fu = _mm256_add_ps(_mm256_div_ps(_mm256_mul_ps(_mm256_set1_ps(k.fx), px), pz), _mm256_set1_ps(k.cx));
  const __m256 fv = _mm256_add_ps(_mm256_div_ps(_mm256_mul_ps(_mm256_set1_ps(k.fy), py), pz), _mm256_set1_ps(k.cy));
  valid = _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(fu, zero, _CMP_GE_OQ), _mm256_cmp_ps(fv, zero, _CMP_GE_OQ)));
  valid = _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(fu, _mm256_set1_ps(k.cols), _CMP_LT_OQ),
                                             _mm256_cmp_ps(fv, _mm256_set1_ps(k.rows), _CMP_LT_OQ)));
  const __m256i u = _mm256_cvttps_epi32(_mm256_and_ps(valid, fu)), v = _mm256_cvttps_epi32(_mm256_and_ps(valid, fv));
  // A cell is 4 floats: z, b, g, r.
  const __m256i cell = _mm256_slli_epi32(_mm256_add_epi32(_mm256_mullo_epi32(v, _mm256_set1_epi32(image.cols())), u), 2);
  const __m256i index = _mm256_and_si256(cell, _mm256_castps_si256(valid));
  const float* cells = &image.row(0)->z;
  // Plain loads, not gathers (on this machine's CPU, AMD EPYC, loads beat gathers): with colour
  // each 16-byte cell in one load and the eight cells transposed into z, b, g, r.
  alignas(32) int at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), index);
  BlockCells out;
  __m256 z;
  if (colour) {
    __m128 c0 = _mm_loadu_ps(cells + at[0]), c1 = _mm_loadu_ps(cells + at[1]), c2 = _mm_loadu_ps(cells + at[2]),
           c3 = _mm_loadu_ps(cells + at[3]), c4 = _mm_loadu_ps(cells + at[4]), c5 = _mm_loadu_ps(cells + at[5]),
           c6 = _mm_loadu_ps(cells + at[6]), c7 = _mm_loadu_ps(cells + at[7]);
    _MM_TRANSPOSE4_PS(c0, c1, c2, c3);  // c0: z of cells 0-3, c1: b, c2: g, c3: r
    _MM_TRANSPOSE4_PS(c4, c5, c6, c7);
    z = _mm256_set_m128(c4, c0);
    out.b = _mm256_set_m128(c5, c1), out.g = _mm256_set_m128(c6, c2), out.r = _mm256_set_m128(c7, c3);
  } else {
    z = _mm256_setr_ps(cells[at[0]], cells[at[1]], cells[at[2]], cells[at[3]], cells[at[4]], cells[at[5]], cells[at[6]],
                       cells[at[7]]);
  }
  out.z = _mm256_and_ps(valid, z);
  out.valid = _mm256_and_ps(valid, _mm256_cmp_ps(out.z, zero, _CMP_GT_OQ));
  out.pz = pz;
  return out;
}

// surfaceTerm of the eight points from `i` into `terms`.
__attribute__((target("avx2"))) void surfaceTermsAvx2(const PlacedPoints& p, size_t i, size_t n, const Eigen::Vector3f& centre,
                                                      const Projection& k, const PoseSearchImage& image, float tolerance,
                                                      float inv_tol2, float* terms) {
  const bool colour = image.hasColour();
  const BlockCells c = blockCells(&p.x[i], &p.y[i], &p.z[i], n, centre, k, image, colour);
  const __m256 r = _mm256_sub_ps(c.z, c.pz);
  const __m256 tol = _mm256_set1_ps(tolerance);
  const __m256 behind = _mm256_cmp_ps(r, tol, _CMP_GT_OQ);
  const __m256 on = _mm256_andnot_ps(behind, _mm256_cmp_ps(r, _mm256_sub_ps(_mm256_setzero_ps(), tol), _CMP_GE_OQ));
  __m256 agreement = _mm256_set1_ps(1.0f);
  if (colour) {
    const __m256 sign = _mm256_set1_ps(-0.0f);
    const __m256 db = _mm256_andnot_ps(sign, _mm256_sub_ps(c.b, _mm256_loadu_ps(&p.b[i])));
    const __m256 dg = _mm256_andnot_ps(sign, _mm256_sub_ps(c.g, _mm256_loadu_ps(&p.g[i])));
    const __m256 dr = _mm256_andnot_ps(sign, _mm256_sub_ps(c.r, _mm256_loadu_ps(&p.r[i])));
    const __m256 distance = _mm256_add_ps(_mm256_add_ps(db, dg), dr);
    // std::max(0, x) is x when 0 < x, else 0: max_ps(x, 0) returns its second operand on ties and NaN.
    agreement = _mm256_max_ps(_mm256_sub_ps(_mm256_set1_ps(1.0f), _mm256_div_ps(distance, _mm256_set1_ps(0.15f))),
                              _mm256_setzero_ps());
  }
  const __m256 closeness = _mm256_sub_ps(_mm256_set1_ps(1.0f), _mm256_mul_ps(_mm256_mul_ps(r, r), _mm256_set1_ps(inv_tol2)));
  const __m256 weight = _mm256_add_ps(_mm256_set1_ps(0.2f), _mm256_mul_ps(_mm256_set1_ps(0.8f), agreement));
  const __m256 term = _mm256_blendv_ps(_mm256_and_ps(on, _mm256_mul_ps(closeness, weight)), _mm256_set1_ps(-1.0f), behind);
  _mm256_storeu_ps(terms, _mm256_and_ps(c.valid, term));
}

// ringHit of the eight ring points from `i`, as a lane mask.
__attribute__((target("avx2"))) int ringHitsAvx2(const PlacedPoints& p, size_t i, size_t n, const Eigen::Vector3f& centre,
                                                 const Projection& k, const PoseSearchImage& image, float tolerance) {
  const BlockCells c = blockCells(&p.ring_x[i], &p.ring_y[i], &p.ring_z[i], n, centre, k, image, false);
  const __m256 diff = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), _mm256_sub_ps(c.z, c.pz));
  return _mm256_movemask_ps(_mm256_and_ps(c.valid, _mm256_cmp_ps(diff, _mm256_set1_ps(tolerance), _CMP_LE_OQ)));
}

}  // namespace

void PlacedPoints::resize(size_t points, size_t ring) {
  count = points, ring_count = ring;
  const size_t padded = (points + kBlock - 1) / kBlock * kBlock, ring_padded = (ring + kBlock - 1) / kBlock * kBlock;
  for (std::vector<float>* v : {&x, &y, &z, &b, &g, &r}) v->assign(padded, 0.0f);
  for (std::vector<float>* v : {&ring_x, &ring_y, &ring_z}) v->assign(ring_padded, 0.0f);
}

double placedAgreement(const PlacedPoints& p, const Eigen::Vector3f& centre, const PoseSearchImage& image,
                       const Intrinsics& intrinsics, float tolerance, double beat, bool allow_simd) {
  const size_t count = p.count;
  if (count == 0) return 0.0;
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  const bool simd = allow_simd && has_avx2;
  const float needed = static_cast<float>(beat * static_cast<double>(count));
  const Projection k(intrinsics, image);
  const float inv_tol2 = 1.0f / (tolerance * tolerance);
  float sum = 0.0f;
  float terms[kBlock];
  for (size_t start = 0; start < count; start += kBlock) {
    // Given up before the block is computed: +1 for every point left can no longer reach
    // `beat`. (sum + points left never grows, as no term exceeds 1: once it falls short it stays
    // short, so checking per block gives up on the same placements as checking per point did,
    // only without computing the block that was then thrown away.)
    if (sum + static_cast<float>(count - start) < needed) return -2.0;
    const size_t n = std::min(kBlock, count - start);
    if (simd) {
      surfaceTermsAvx2(p, start, n, centre, k, image, tolerance, inv_tol2, terms);
    } else {
      for (size_t j = 0; j < n; ++j) {
        const size_t i = start + j;
        terms[j] = surfaceTerm(Eigen::Vector3f(p.x[i], p.y[i], p.z[i]) + centre, Eigen::Vector3f(p.b[i], p.g[i], p.r[i]), k,
                               image, tolerance, inv_tol2);
      }
    }
    for (size_t j = 0; j < n; ++j) sum += terms[j];  // one by one, in point order
  }
  // The ring only takes away: a placement already short of `beat` stays short.
  if (sum < needed) return -2.0;
  // The ring: a surface measured right beside the silhouette, at the object's depth, is
  // something the pose leaves unexplained (the cup's handle where the pose has none).
  for (size_t start = 0; start < p.ring_count; start += kBlock) {
    const size_t n = std::min(kBlock, p.ring_count - start);
    int hits = 0;
    if (simd) {
      hits = ringHitsAvx2(p, start, n, centre, k, image, tolerance);
    } else {
      for (size_t j = 0; j < n; ++j) {
        const size_t i = start + j;
        hits |= ringHit(Eigen::Vector3f(p.ring_x[i], p.ring_y[i], p.ring_z[i]) + centre, k, image, tolerance) ? 1 << j : 0;
      }
    }
    for (size_t j = 0; j < n; ++j)
      if (hits & (1 << j)) sum -= kRingWeight;
  }
  return sum / static_cast<float>(count);
}

}  // namespace lchf::detector::detail
