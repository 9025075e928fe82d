#include "lchf/forest.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <random>

#include "geometry/quaternions.h"
#include "lchf/patch_probe.h"
#include "lchf/train_option_table.h"

namespace lchf::detector {

std::string ForestOptions::validate() const { return validateByTable(forestOptionTable(), *this); }

namespace {

double offsetSpread(const std::vector<const TrainingPatch*>& set) {
  if (set.empty()) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const TrainingPatch* p : set) mean += p->offset_in_ray.cast<double>();
  mean /= static_cast<double>(set.size());
  double sum = 0.0;
  for (const TrainingPatch* p : set) sum += (p->offset_in_ray.cast<double>() - mean).squaredNorm();
  return sum;
}

Eigen::Quaternionf meanRotation(const std::vector<const TrainingPatch*>& set) {
  QuaternionMean mean(set.front()->rotation_in_ray);
  for (const TrainingPatch* p : set) mean.add(p->rotation_in_ray);
  return mean.mean();
}

double rotationSpread(const std::vector<const TrainingPatch*>& set) {
  if (set.empty()) return 0.0;
  // Mean quaternion by sign-aligned averaging in double precision (q and -q are the same
  // rotation); the gain compares small differences of these sums.
  const Eigen::Vector4d ref = set.front()->rotation_in_ray.coeffs().cast<double>();
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  for (const TrainingPatch* p : set) {
    Eigen::Vector4d q = p->rotation_in_ray.coeffs().cast<double>();
    if (q.dot(ref) < 0) q = -q;
    mean += q;
  }
  mean.normalize();
  double sum = 0.0;
  for (const TrainingPatch* p : set) {
    const double d = p->rotation_in_ray.coeffs().cast<double>().dot(mean);
    sum += 1.0 - d * d;
  }
  return sum;
}

constexpr double kRotationClusterRadiusRad = 25.0 * M_PI / 180.0;

// Greedy mode seeking on rotations: the member with the most others within `radius` seeds a
// cluster of those members; repeat on the rest. Largest first.
std::vector<std::vector<const TrainingPatch*>> rotationClusters(std::vector<const TrainingPatch*> members, double radius,
                                                                int max_clusters) {
  std::vector<std::vector<const TrainingPatch*>> clusters;
  while (!members.empty() && static_cast<int>(clusters.size()) < max_clusters) {
    size_t best = 0;
    int best_count = -1;
    for (size_t i = 0; i < members.size(); ++i) {
      int count = 0;
      for (const TrainingPatch* m : members) count += quaternionAngle(members[i]->rotation_in_ray, m->rotation_in_ray) <= radius;
      if (count > best_count) best_count = count, best = i;
    }
    const Eigen::Quaternionf seed = members[best]->rotation_in_ray;
    std::vector<const TrainingPatch*> cluster, rest;
    for (const TrainingPatch* m : members) (quaternionAngle(seed, m->rotation_in_ray) <= radius ? cluster : rest).push_back(m);
    clusters.push_back(std::move(cluster));
    members = std::move(rest);
  }
  return clusters;
}

class TreeTrainer {
 public:
  TreeTrainer(const TrainingData& data, const std::vector<PatchProbe>& probes, const ForestOptions& options,
              const PatchOptions& patch, uint64_t seed)
      : data_(data), probes_(probes), options_(options), patch_(patch), rng_(seed) {}

  Tree train(const std::vector<uint32_t>& indices) {
    Tree tree;
    tree.nodes.emplace_back();
    struct Work {
      int node;
      int depth;
      std::vector<uint32_t> indices;
    };
    std::vector<Work> stack{{0, 0, indices}};
    while (!stack.empty()) {
      Work work = std::move(stack.back());
      stack.pop_back();
      std::vector<uint32_t> left, right;
      float tau = 0.0f;
      PatchTemplate templ;
      const bool split = work.depth < options_.max_depth &&
                         static_cast<int>(work.indices.size()) >= options_.min_samples &&
                         findSplit(work.indices, &templ, &tau, &left, &right);
      if (!split) {
        tree.nodes[work.node].leaf = static_cast<int>(tree.leaves.size());
        tree.leaves.push_back(makeLeaf(work.indices));
        continue;
      }
      const int l = static_cast<int>(tree.nodes.size());
      tree.nodes.emplace_back();
      tree.nodes.emplace_back();
      Node& node = tree.nodes[work.node];
      node.left = l;
      node.right = l + 1;
      node.tau = tau;
      node.templ = std::move(templ);
      stack.push_back({l, work.depth + 1, std::move(left)});
      stack.push_back({l + 1, work.depth + 1, std::move(right)});
    }
    return tree;
  }

 private:
  // patchSimilarity() of the patch, bit for bit, through its view's packed probe (the probe
  // test checks they are equal): training evaluates it for every patch at every node.
  float similarityOf(const PackedTemplate& t, uint32_t index) const {
    const TrainingPatch& x = data_.patches[index];
    return probes_[x.view].similarity(t, x.centre);
  }

  bool findSplit(const std::vector<uint32_t>& indices, PatchTemplate* best_templ, float* best_tau,
                 std::vector<uint32_t>* best_left, std::vector<uint32_t>* best_right) {
    std::uniform_int_distribution<size_t> pick(0, indices.size() - 1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const GainMeasure measure = unit(rng_) < 0.5f ? GainMeasure::kOffset : GainMeasure::kRotation;
    double best_gain = 0.0;
    std::vector<float> sims(indices.size());
    std::vector<const TrainingPatch*> left, right;
    for (int c = 0; c < options_.candidate_templates; ++c) {
      const PatchTemplate& templ = data_.patches[indices[pick(rng_)]].templ;
      const PackedTemplate packed(templ);
      float lo = 1e9f, hi = -1e9f;
      for (size_t i = 0; i < indices.size(); ++i) {
        sims[i] = similarityOf(packed, indices[i]);
        lo = std::min(lo, sims[i]), hi = std::max(hi, sims[i]);
      }
      if (hi - lo < 1e-6f) continue;
      for (int t = 0; t < options_.thresholds_per_template; ++t) {
        const float tau = lo + (hi - lo) * unit(rng_);
        left.clear();
        right.clear();
        for (size_t i = 0; i < indices.size(); ++i) (sims[i] > tau ? right : left).push_back(&data_.patches[indices[i]]);
        if (left.empty() || right.empty()) continue;
        const double gain = splitGain(left, right, measure);
        if (gain > best_gain) {
          best_gain = gain;
          *best_templ = templ;
          *best_tau = tau;
          best_left->clear();
          best_right->clear();
          for (size_t i = 0; i < indices.size(); ++i) (sims[i] > tau ? best_right : best_left)->push_back(indices[i]);
        }
      }
    }
    return best_gain > 0.0;
  }

  Leaf makeLeaf(const std::vector<uint32_t>& indices) const {
    Leaf leaf;
    leaf.patch_indices = indices;
    std::vector<Eigen::Vector3f> offsets;
    for (uint32_t i : indices) offsets.push_back(data_.patches[i].offset_in_ray);
    for (const Mode3& mode : meanShiftModes(offsets, options_.mean_shift_bandwidth_mm, options_.max_modes_per_leaf)) {
      std::vector<const TrainingPatch*> members;
      for (int m : mode.members) members.push_back(&data_.patches[indices[m]]);
      // Patches that agree on the offset may still disagree on the rotation (a cup's body
      // looks the same all around its axis): the mode keeps the rotation clusters apart
      // instead of averaging them into a rotation none of them had.
      for (const auto& cluster : rotationClusters(members, kRotationClusterRadiusRad, options_.max_modes_per_leaf)) {
        leaf.modes.push_back({mode.centre, meanRotation(cluster), static_cast<float>(cluster.size()) / indices.size()});
      }
    }
    return leaf;
  }

  const TrainingData& data_;
  const std::vector<PatchProbe>& probes_;  // [view]
  const ForestOptions& options_;
  const PatchOptions& patch_;
  std::mt19937_64 rng_;
};

}  // namespace

double splitGain(const std::vector<const TrainingPatch*>& left, const std::vector<const TrainingPatch*>& right,
                 GainMeasure measure) {
  std::vector<const TrainingPatch*> all(left);
  all.insert(all.end(), right.begin(), right.end());
  auto spread = measure == GainMeasure::kOffset ? offsetSpread : rotationSpread;
  // Reduction of the summed spread (the size-weighted variance reduction).
  return spread(all) - spread(left) - spread(right);
}

std::vector<Mode3> meanShiftModes(const std::vector<Eigen::Vector3f>& points, double bandwidth, int max_modes) {
  std::vector<Mode3> modes;
  if (points.empty()) return modes;
  const float inv_2h2 = static_cast<float>(1.0 / (2.0 * bandwidth * bandwidth));
  std::vector<Eigen::Vector3f> converged(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3f x = points[i];
    for (int it = 0; it < 50; ++it) {
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      float wsum = 0.0f;
      for (const auto& p : points) {
        const float w = std::exp(-(p - x).squaredNorm() * inv_2h2);
        sum += w * p;
        wsum += w;
      }
      const Eigen::Vector3f next = sum / wsum;
      const bool done = (next - x).norm() < 1e-3f * static_cast<float>(bandwidth);
      x = next;
      if (done) break;
    }
    converged[i] = x;
  }
  // Group converged points closer than half a bandwidth.
  for (size_t i = 0; i < points.size(); ++i) {
    bool merged = false;
    for (Mode3& m : modes) {
      if ((m.centre - converged[i]).norm() < 0.5 * bandwidth) {
        m.members.push_back(static_cast<int>(i));
        merged = true;
        break;
      }
    }
    if (!merged) modes.push_back({converged[i], {static_cast<int>(i)}});
  }
  std::stable_sort(modes.begin(), modes.end(), [](const Mode3& a, const Mode3& b) { return a.members.size() > b.members.size(); });
  if (static_cast<int>(modes.size()) > max_modes) modes.resize(max_modes);
  return modes;
}

Forest trainForest(const ObjectModel& model, int obj_id, const TrainingData& data, const ForestOptions& options,
                   const PatchOptions& patch_options, double patch_fraction, ProgressSink* progress) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  if (data.patches.empty()) throw std::invalid_argument("training data has no patches (empty or featureless renders)");
  Forest forest;
  forest.obj_id = obj_id;
  forest.diameter_mm = model.diameter();
  forest.centre_in_model = model.bboxCentre();
  forest.bbox_min = model.bboxMin();
  forest.bbox_size = model.bboxSize();
  forest.patch_fraction = patch_fraction;
  forest.patch = patch_options;
  forest.options = options;
  forest.training_patches = static_cast<long>(data.patches.size());
  forest.trees.resize(options.trees);
  std::atomic<long> done{0};
  std::atomic<bool> cancelled{false};
  const int threads = options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  std::vector<PatchProbe> probes;
  probes.reserve(data.views.size());
  for (const TrainingView& v : data.views) probes.emplace_back(v.modalities, v.intrinsics, patch_options);
  tbb::parallel_for(0, options.trees, [&](int t) {
    if (cancelled.load()) return;
    // Each tree has its own generator seeded from (seed, tree): the forest does not depend on
    // how the trees were scheduled over threads.
    std::mt19937_64 rng(options.seed * 7919ULL + static_cast<uint64_t>(t));
    std::vector<uint32_t> all(data.patches.size());
    std::iota(all.begin(), all.end(), 0u);
    std::shuffle(all.begin(), all.end(), rng);
    all.resize(std::max<size_t>(1, static_cast<size_t>(all.size() * options.tree_subset_fraction)));
    std::sort(all.begin(), all.end());
    TreeTrainer trainer(data, probes, options, patch_options, rng());
    forest.trees[t] = trainer.train(all);
    const long finished = ++done;
    if (progress != nullptr) {
      progress->report("training trees", finished, options.trees);
      if (progress->cancelled()) cancelled.store(true);
    }
  });
  if (cancelled.load()) throw Cancelled{};
  return forest;
}

}  // namespace lchf::detector
