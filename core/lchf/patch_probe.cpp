#include "lchf/patch_probe.h"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace lchf::detector {

namespace {

constexpr int kBlock = PackedTemplate::kLanes;

}  // namespace

int PackedTemplate::appendBlocks(const PatchTemplate& templ, int eighths, std::vector<int32_t>* blocks) {
  const int count = static_cast<int>(templ.features.size());
  const int turn = ((eighths % kBins) + kBins) % kBins;
  const float angle = static_cast<float>(turn * M_PI / 4.0);
  const float c = std::cos(angle), s = std::sin(angle);
  const size_t padded = (templ.features.size() + kBlock - 1) / kBlock * kBlock;
  const size_t start = blocks->size();
  blocks->resize(start + padded * kRows, 0);
  int32_t* out = blocks->data() + start;
  auto set = [&](int i, Row r, int32_t value) { out[offset(i, r)] = value; };
  auto setf = [&](int i, Row r, float value) { set(i, r, std::bit_cast<int32_t>(value)); };
  for (int i = 0; i < count; ++i) {
    const PatchFeature& f = templ.features[i];
    const int m = static_cast<int>(f.modality);
    // Image coordinates (x right, y down): turning by +angle takes x towards y, and the
    // gradient and normal directions turn with it.
    setf(i, kDx, turn == 0 ? f.dx_mm : c * f.dx_mm - s * f.dy_mm);
    setf(i, kDy, turn == 0 ? f.dy_mm : s * f.dx_mm + c * f.dy_mm);
    setf(i, kDz, f.dz_mm);
    const int bin = (f.bin + (f.modality == Modality::kGradient ? 2 * turn : turn)) % kBins;
    set(i, kByteShift, 8 * m);
    set(i, kBinBit, 1 << bin);
    set(i, kNeighbourBits, (1 << ((bin + 1) % kBins)) | (1 << ((bin + kBins - 1) % kBins)));
  }
  return count;
}

PatchProbe::PatchProbe(const Modalities& image, const Intrinsics& k, const PatchOptions& options, bool allow_simd)
    : cols_(image.depth_mm.cols), rows_(image.depth_mm.rows), fx_(static_cast<float>(k.fx)), fy_(static_cast<float>(k.fy)),
      tolerance_(static_cast<float>(options.z_check_mm)) {
  static_assert(sizeof(ResponseTable) == 2 * kBins * 256 * sizeof(float), "the table is read as one array");
  lut_ = &responseTable().gradient[0][0];
  simd_ = allow_simd && __builtin_cpu_supports("avx2");
  cells_.resize(static_cast<size_t>(cols_) * rows_);
  for (int y = 0; y < rows_; ++y) {
    const float* z = image.depth_mm.ptr<float>(y);
    const uint8_t* g = image.gradient_spread.empty() ? nullptr : image.gradient_spread.ptr<uint8_t>(y);
    const uint8_t* n = image.normal_spread.empty() ? nullptr : image.normal_spread.ptr<uint8_t>(y);
    Cell* out = &cells_[static_cast<size_t>(y) * cols_];
    for (int x = 0; x < cols_; ++x) {
      out[x].z = z[x];
      out[x].spread[0] = g ? g[x] : 0;
      out[x].spread[1] = n ? n[x] : 0;
    }
  }
}

bool PatchProbe::exceeds(const PackedTemplate& templ, cv::Point centre, float tau) const {
  if (cells_.empty()) return 0.0f > tau;
  return exceedsAt(templ.blocks.data(), templ.count, centre, cells_[static_cast<size_t>(centre.y) * cols_ + centre.x].z, tau);
}

bool PatchProbe::exceedsAt(const int32_t* blocks, int count, cv::Point centre, float zc, float tau) const {
  if (count == 0 || !(zc > 0.0f)) return 0.0f > tau;  // no depth, no scale (Eq. 5): similarity 0
  return simd_ ? exceedsAvx2(blocks, count, centre, zc, tau) : exceedsScalar(blocks, count, centre, zc, tau);
}

float PatchProbe::response(const int32_t* blocks, int i, cv::Point centre, float zc, float sx, float sy) const {
  auto rowf = [&](PackedTemplate::Row r) { return std::bit_cast<float>(blocks[PackedTemplate::offset(i, r)]); };
  auto rowi = [&](PackedTemplate::Row r) { return blocks[PackedTemplate::offset(i, r)]; };
  const int x = centre.x + roundToInt(rowf(PackedTemplate::kDx) * sx);
  const int y = centre.y + roundToInt(rowf(PackedTemplate::kDy) * sy);
  const bool inside = x >= 0 && y >= 0 && x < cols_ && y < rows_;
  const Cell& c = cells_[inside ? static_cast<size_t>(y) * cols_ + x : 0];
  // Eq. 4: the depth profile must agree.
  const bool depth_ok = tolerance_ <= 0.0f || (c.z > 0.0f && std::abs((zc - c.z) - rowf(PackedTemplate::kDz)) < tolerance_);
  if (!(inside && depth_ok)) return 0.0f;
  // The response table's row of the feature's modality and bin (the bin from its bit).
  const int modality = rowi(PackedTemplate::kByteShift) / 8;
  const int bin = std::countr_zero(static_cast<uint32_t>(rowi(PackedTemplate::kBinBit)));
  return lut_[(modality * kBins + bin) * 256 + c.spread[modality]];
}

float PatchProbe::similarity(const PackedTemplate& t, cv::Point centre) const {
  if (t.count == 0 || cells_.empty()) return 0.0f;
  const float zc = cells_[static_cast<size_t>(centre.y) * cols_ + centre.x].z;
  if (!(zc > 0.0f)) return 0.0f;
  if (simd_) return similarityAvx2(t, centre, zc);
  const float sx = fx_ / zc, sy = fy_ / zc;
  float sum = 0.0f;
  for (int i = 0; i < t.count; ++i) sum += response(t.blocks.data(), i, centre, zc, sx, sy);
  return sum / static_cast<float>(t.count);
}

bool PatchProbe::exceedsScalar(const int32_t* blocks, int count, cv::Point centre, float zc, float tau) const {
  // patchSimilarityExceeds's decisions (sum / n against tau +- 1e-4) as sums, tested after
  // each block of 8 so the loads of a block overlap.
  const float nf = static_cast<float>(count);
  const float above = (tau + 1e-4f) * nf, below = (tau - 1e-4f) * nf;
  const float sx = fx_ / zc, sy = fy_ / zc;
  float sum = 0.0f;
  int i = 0;
  while (i < count) {
    const int end = std::min(count, i + kBlock);
    for (; i < end; ++i) sum += response(blocks, i, centre, zc, sx, sy);
    if (sum > above) return true;
    if (sum + static_cast<float>(count - i) < below) return false;
  }
  return sum / nf > tau;
}

// A patch's constants of the AVX2 path: its scale (fx / zc, fy / zc), centre depth, the z-check
// tolerance and its centre pixel, set once per patch.
struct DecisionConstants {
  __m256 sx, sy, zcv, tol;
  __m256i cx, cy;
};

__attribute__((target("avx2"))) static inline DecisionConstants decisionConstants(cv::Point centre, float zc, float fx, float fy,
                                                                                  float tolerance) {
  return {_mm256_set1_ps(fx / zc), _mm256_set1_ps(fy / zc), _mm256_set1_ps(zc), _mm256_set1_ps(tolerance),
          _mm256_set1_epi32(centre.x), _mm256_set1_epi32(centre.y)};
}

// Eight features at a time: offsets scaled and rounded exactly as the scalar path (separate
// multiply and add, no fused multiply-add), the cells gathered, the responses by bit tests.
// The responses of one block of a template (its rows of 8 lanes from `block`, PackedTemplate's
// layout), of which the first `lanes_left` lanes hold features (0 in the padding lanes).
__attribute__((target("avx2"))) static inline __m256 responsesAvx2(const int32_t* block, int lanes_left, const DecisionConstants& d,
                                                                   bool check_depth, int cols_, int rows_, const float* cell_floats) {
  auto rowf = [&](PackedTemplate::Row r) { return reinterpret_cast<const float*>(block + r * kBlock); };
  auto rowi = [&](PackedTemplate::Row r) { return reinterpret_cast<const __m256i*>(block + r * kBlock); };
  const __m256 sx = d.sx, sy = d.sy, zcv = d.zcv, tol = d.tol;
  const __m256i cx = d.cx, cy = d.cy;
  const __m256 half = _mm256_set1_ps(0.5f), minus_half = _mm256_set1_ps(-0.5f), zero = _mm256_setzero_ps();
  const __m256i cols = _mm256_set1_epi32(cols_), rows = _mm256_set1_epi32(rows_), minus_one = _mm256_set1_epi32(-1);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), byte_mask = _mm256_set1_epi32(0xFF);
  const __m256 sign = _mm256_set1_ps(-0.0f), one = _mm256_set1_ps(1.0f), quarter = _mm256_set1_ps(0.25f);
  const __m256 rx = _mm256_mul_ps(_mm256_loadu_ps(rowf(PackedTemplate::kDx)), sx);
  const __m256 ry = _mm256_mul_ps(_mm256_loadu_ps(rowf(PackedTemplate::kDy)), sy);
  const __m256i x = _mm256_add_epi32(cx, _mm256_cvttps_epi32(_mm256_add_ps(rx, _mm256_blendv_ps(minus_half, half, _mm256_cmp_ps(rx, zero, _CMP_GE_OQ)))));
  const __m256i y = _mm256_add_epi32(cy, _mm256_cvttps_epi32(_mm256_add_ps(ry, _mm256_blendv_ps(minus_half, half, _mm256_cmp_ps(ry, zero, _CMP_GE_OQ)))));
  __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi32(x, minus_one), _mm256_cmpgt_epi32(y, minus_one));
  inside = _mm256_and_si256(inside, _mm256_and_si256(_mm256_cmpgt_epi32(cols, x), _mm256_cmpgt_epi32(rows, y)));
  inside = _mm256_and_si256(inside, _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes_left), lanes));  // padding lanes
  const __m256i cell = _mm256_and_si256(inside, _mm256_add_epi32(_mm256_mullo_epi32(y, cols), x));
  // Each cell (depth and spread bytes, 8 bytes) read by one 64-bit load, then the depths (even
  // words) and the bytes (odd words) taken apart in lane order: two 32-bit gathers of eight
  // read each cell twice, and on this machine's CPU (AMD EPYC) plain loads beat gathers (the
  // descent 0.8x the time of the two gathers; one 64-bit gather per four lanes was as fast).
  const auto* cell_quads = reinterpret_cast<const long long*>(cell_floats);
  alignas(32) int idx[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(idx), cell);
  const __m256 low = _mm256_castsi256_ps(_mm256_setr_epi64x(cell_quads[idx[0]], cell_quads[idx[1]], cell_quads[idx[2]], cell_quads[idx[3]]));
  const __m256 high = _mm256_castsi256_ps(_mm256_setr_epi64x(cell_quads[idx[4]], cell_quads[idx[5]], cell_quads[idx[6]], cell_quads[idx[7]]));
  // shuffle_ps takes lanes (0, 1, 4, 5 | 2, 3, 6, 7); the 64-bit permute puts them in order.
  const __m256 z = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(2, 0, 2, 0))), _MM_SHUFFLE(3, 1, 2, 0)));
  const __m256i spread = _mm256_castpd_si256(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(low, high, _MM_SHUFFLE(3, 1, 3, 1))), _MM_SHUFFLE(3, 1, 2, 0)));
  __m256 valid = _mm256_castsi256_ps(inside);
  if (check_depth) {
    const __m256 diff = _mm256_sub_ps(_mm256_sub_ps(zcv, z), _mm256_loadu_ps(rowf(PackedTemplate::kDz)));
    const __m256 ok = _mm256_and_ps(_mm256_cmp_ps(z, zero, _CMP_GT_OQ), _mm256_cmp_ps(_mm256_andnot_ps(sign, diff), tol, _CMP_LT_OQ));
    valid = _mm256_and_ps(valid, ok);
  }
  const __m256i byte = _mm256_and_si256(_mm256_srlv_epi32(spread, _mm256_loadu_si256(rowi(PackedTemplate::kByteShift))), byte_mask);
  // The table's values by bit tests (one gather fewer than reading the table).
  const __m256i zero_i = _mm256_setzero_si256();
  const __m256i exact = _mm256_cmpgt_epi32(_mm256_and_si256(byte, _mm256_loadu_si256(rowi(PackedTemplate::kBinBit))), zero_i);
  const __m256i near = _mm256_cmpgt_epi32(_mm256_and_si256(byte, _mm256_loadu_si256(rowi(PackedTemplate::kNeighbourBits))), zero_i);
  const __m256 table_value = _mm256_blendv_ps(_mm256_and_ps(_mm256_castsi256_ps(near), quarter), one, _mm256_castsi256_ps(exact));
  return _mm256_and_ps(valid, table_value);
}

__attribute__((target("avx2"))) static inline float laneSumAvx2(__m256 v) {
  __m128 s4 = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s4 = _mm_add_ps(s4, _mm_movehl_ps(s4, s4));
  s4 = _mm_add_ss(s4, _mm_shuffle_ps(s4, s4, 1));
  return _mm_cvtss_f32(s4);
}

// Writes the responses of features [i, i + 8) of a template of `count` to `out` and returns
// their sum.
__attribute__((target("avx2"))) static inline float responseBlockAvx2(const int32_t* blocks, int count, int i,
                                                                      const DecisionConstants& d, bool check_depth, int cols_,
                                                                      int rows_, const float* cell_floats, float* out) {
  const __m256 response = responsesAvx2(blocks + PackedTemplate::offset(i, PackedTemplate::kDx), count - i, d, check_depth,
                                        cols_, rows_, cell_floats);
  _mm256_storeu_ps(out, response);
  return laneSumAvx2(response);
}

// Every response is 0, 1/4 or 1, so every partial sum of at most 128 of them is exact in float:
// the running sum over blocks is the sum in feature order, bit for bit, and an undecided patch
// needs no second pass. The early exits are patchSimilarityExceeds's (sum / n against tau
// +- 1e-4, as sums).
__attribute__((target("avx2"))) bool PatchProbe::exceedsAvx2(const int32_t* blocks, int count, cv::Point centre, float zc,
                                                               float tau) const {
  const DecisionConstants d = decisionConstants(centre, zc, fx_, fy_, tolerance_);
  const float* cell_floats = reinterpret_cast<const float*>(cells_.data());
  const float nf = static_cast<float>(count);
  const float above = (tau + 1e-4f) * nf, below = (tau - 1e-4f) * nf;
  alignas(32) float responses[kBlock];
  float sum = 0.0f;
  for (int i = 0; i < count; i += kBlock) {
    sum += responseBlockAvx2(blocks, count, i, d, tolerance_ > 0.0f, cols_, rows_, cell_floats, responses);
    const int remaining = std::max(0, count - i - kBlock);
    if (sum > above) return true;
    if (sum + static_cast<float>(remaining) < below) return false;
  }
  return sum / nf > tau;
}

// Patches down one tree in step, for the descent over a whole image. One patch's descent is a
// chain: a node's test must end before the next node's template is known, and its outcome
// (right or left) is a coin toss to the branch predictor. Patches side by side share nothing,
// so each round takes one node of each: their tests overlap in the CPU, and each test is the
// whole sum (every block, no early exit) with the child chosen by index, not by a branch. The
// decisions are exceeds()'s: the sum is exact in any order (responses 0, 1/4 or 1), and the
// early exits only ever anticipated the final `sum / n > tau`. One patch alone (kPatches 1)
// goes down the same way.
template <int kPatches>
__attribute__((target("avx2"))) void PatchProbe::descendAvx2(const PackedNode* nodes, const int32_t* blocks,
                                                             const cv::Point* centres, const float* zc, int* leaves) const {
  const float* cell_floats = reinterpret_cast<const float*>(cells_.data());
  const bool check_depth = tolerance_ > 0.0f;
  DecisionConstants d[kPatches];
  int at[kPatches];
  for (int k = 0; k < kPatches; ++k) d[k] = decisionConstants(centres[k], zc[k], fx_, fy_, tolerance_), at[k] = 0;
  for (bool moving = true; moving;) {
    moving = false;
    for (int k = 0; k < kPatches; ++k) {
      const PackedNode& node = nodes[at[k]];
      if (node.leaf >= 0) continue;
      moving = true;
      const int32_t* block = blocks + node.blocks_offset;
      __m256 sum = _mm256_setzero_ps();
      for (int i = 0; i < node.count; i += kBlock, block += PackedTemplate::kRows * kBlock)
        sum = _mm256_add_ps(sum, responsesAvx2(block, node.count - i, d[k], check_depth, cols_, rows_, cell_floats));
      const bool right = node.count == 0 ? 0.0f > node.tau : laneSumAvx2(sum) / static_cast<float>(node.count) > node.tau;
      at[k] = right ? node.right : node.left;
    }
  }
  for (int k = 0; k < kPatches; ++k) leaves[k] = nodes[at[k]].leaf;
}

void PatchProbe::leavesOf(const PackedNode* nodes, const int32_t* blocks, const cv::Point* centres, size_t count,
                          int* leaves) const {
  size_t i = 0;
  if (simd_) {
    for (; i + kInStep <= count; i += kInStep) {
      float zc[kInStep];
      bool all_deep = true;
      for (int k = 0; k < kInStep; ++k) {
        zc[k] = cells_[static_cast<size_t>(centres[i + k].y) * cols_ + centres[i + k].x].z;
        all_deep = all_deep && zc[k] > 0.0f;
      }
      if (!all_deep) break;  // the rest one by one (the descent samples only pixels with depth)
      descendAvx2<kInStep>(nodes, blocks, centres + i, zc, leaves + i);
    }
  }
  for (; i < count; ++i) leaves[i] = leafOf(nodes, blocks, centres[i]);
}

int PatchProbe::leafOf(const PackedNode* nodes, const int32_t* blocks, cv::Point centre) const {
  const float zc = cells_.empty() ? 0.0f : cells_[static_cast<size_t>(centre.y) * cols_ + centre.x].z;
  if (simd_ && zc > 0.0f) {
    int leaf = -1;
    descendAvx2<1>(nodes, blocks, &centre, &zc, &leaf);
    return leaf;
  }
  // The scalar path, or a centre without depth (every similarity 0, Eq. 5).
  int n = 0;
  while (nodes[n].leaf < 0) {
    const PackedNode& node = nodes[n];
    n = exceedsAt(blocks + node.blocks_offset, node.count, centre, zc, node.tau) ? node.right : node.left;
  }
  return nodes[n].leaf;
}

__attribute__((target("avx2"))) float PatchProbe::similarityAvx2(const PackedTemplate& t, cv::Point centre, float zc) const {
  const int n = t.count;
  const DecisionConstants d = decisionConstants(centre, zc, fx_, fy_, tolerance_);
  const float* cell_floats = reinterpret_cast<const float*>(cells_.data());
  alignas(32) float responses[128];
  for (int i = 0; i < n; i += kBlock)
    responseBlockAvx2(t.blocks.data(), n, i, d, tolerance_ > 0.0f, cols_, rows_, cell_floats, &responses[i]);
  float sum = 0.0f;  // in feature order, as patchSimilarity adds them
  for (int i = 0; i < n; ++i) sum += responses[i];
  return sum / static_cast<float>(n);
}

}  // namespace lchf::detector
