#pragma once
// The tree descent's patch test, S(X, T) > tau (Eq. 1 with Eq. 4-5), for many patches of one
// image: what inference asks 30 million times per frame, so it is laid out for speed.
//  - The image: each pixel's depth and both spread bytes packed into one 8-byte cell.
//  - A template: its features as arrays (structure of arrays), padded to blocks of 8, so eight
//    features are evaluated at once with AVX2 gathers where the CPU has them (checked at run
//    time; the scalar path computes the same).
// Decisions are exactly patchSimilarityExceeds()'s (tested on every pixel and threshold):
// the early exits are taken only when certain, and an undecided patch ends with the sum in
// feature order, as patchSimilarity() adds it. Hand-written because no library evaluates
// LINEMOD features at per-patch scales.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "geometry/camera.h"
#include "lchf/modalities.h"
#include "lchf/patch.h"

namespace lchf::detector {

struct PackedTemplate {
  int count = 0;  // features; padded to a multiple of 8
  // Per block of 8 features, one row of 8 lanes per field, the blocks one after another in one
  // allocation: a node's test reads its template in one sweep of memory (one vector per field
  // spread a template over six places of the heap).
  //   kDx, kDy, kDz: offsets in mm (float bits); kByteShift: 8 x modality, which spread byte
  //   of the cell; kBinBit, kNeighbourBits: the response table's rule without the table, 1
  //   when the spread byte holds the feature's bin, 0.25 when it holds a neighbouring bin
  //   (circular), else 0.
  enum Row { kDx, kDy, kDz, kByteShift, kBinBit, kNeighbourBits, kRows };
  static constexpr int kLanes = 8;
  std::vector<int32_t> blocks;  // [block][row][lane]
  // Where feature i's entry of a row lies in a template's blocks; from a multiple of 8, the
  // block's row of 8 lanes.
  static size_t offset(int i, Row r) { return (static_cast<size_t>(i / kLanes) * kRows + r) * kLanes + i % kLanes; }
  // `eighths` turns the template in the image plane by eighths x 45 degrees: offsets rotated,
  // gradient bins shifted by 2 per eighth (8 bins over 180 degrees) and normal bins by 1 (8
  // azimuths over 360 degrees), so the turned template is exactly the template of the turned
  // image. What DetectorOptions::descent.in_plane_search evaluates.
  explicit PackedTemplate(const PatchTemplate& templ, int eighths = 0) { count = appendBlocks(templ, eighths, &blocks); }
  PackedTemplate() = default;
  // The same blocks appended to `blocks` (a tree's templates in one array, lchf/packed_tree.h);
  // returns the feature count.
  static int appendBlocks(const PatchTemplate& templ, int eighths, std::vector<int32_t>* blocks);
};

// A split node as the descent reads it (lchf/packed_tree.h keeps them beside their templates).
struct PackedNode {
  int left = -1, right = -1;
  int leaf = -1;  // >= 0 at leaves
  float tau = 0.0f;
  int count = 0;          // the template's features
  int blocks_offset = 0;  // where its blocks start in the tree's array of all blocks
};

class PatchProbe {
 public:
  // `allow_simd` false forces the scalar path (the tests compare both).
  PatchProbe(const Modalities& image, const Intrinsics& intrinsics, const PatchOptions& options, bool allow_simd = true);
  bool exceeds(const PackedTemplate& templ, cv::Point centre, float tau) const;
  // The leaf index (PackedNode::leaf) a patch centred at `centre` reaches from nodes[0], taking
  // the same decisions as exceeds() at every node, with the patch's scale worked out once.
  // `blocks` holds every template's blocks one after another, node n's from
  // nodes[n].blocks_offset (PackedTree).
  int leafOf(const PackedNode* nodes, const int32_t* blocks, cv::Point centre) const;
  // The leaves of `count` patches, leaves[i] = leafOf(..., centres[i]): several patches go
  // down in step (faster than one after another; the same decisions). What the descent asks
  // of every patch, tree and turn.
  void leavesOf(const PackedNode* nodes, const int32_t* blocks, const cv::Point* centres, size_t count, int* leaves) const;
  // S(X, T) itself: bit for bit patchSimilarity()'s value for an unturned template (what
  // training evaluates for every patch at every node).
  float similarity(const PackedTemplate& templ, cv::Point centre) const;
  bool usesSimd() const { return simd_; }

 private:
  struct Cell {
    float z = 0.0f;
    uint8_t spread[4] = {0, 0, 0, 0};  // [Modality]: gradient, normal; 2 bytes of padding
  };
  static_assert(sizeof(Cell) == 8);
  // exceeds() for a template's blocks and a centre depth already read: 0 > tau without features
  // or depth (Eq. 5), else the AVX2 or the scalar test.
  bool exceedsAt(const int32_t* blocks, int count, cv::Point centre, float zc, float tau) const;
  bool exceedsScalar(const int32_t* blocks, int count, cv::Point centre, float zc, float tau) const;
  float response(const int32_t* blocks, int i, cv::Point centre, float zc, float sx, float sy) const;
  bool exceedsAvx2(const int32_t* blocks, int count, cv::Point centre, float zc, float tau) const;
  static constexpr int kInStep = 4;  // patches descending together in leavesOf
  template <int kPatches>
  void descendAvx2(const PackedNode* nodes, const int32_t* blocks, const cv::Point* centres, const float* zc,
                   int* leaves) const;
  float similarityAvx2(const PackedTemplate& templ, cv::Point centre, float zc) const;

  std::vector<Cell> cells_;
  int cols_ = 0, rows_ = 0;
  float fx_ = 0.0f, fy_ = 0.0f, tolerance_ = 0.0f;
  const float* lut_ = nullptr;  // ResponseTable as one array: gradient rows, then normal rows
  bool simd_ = false;
};

}  // namespace lchf::detector
