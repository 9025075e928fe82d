#include "lchf/detector.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "geometry/quaternions.h"
#include "lchf/icp_refine.h"
#include "lchf/training_data.h"
#include "render/rasterizer.h"

namespace lchf::detector {

std::string DetectorOptions::validate() const {
  if (stride_px < 1 || stride_px > 64) return "stride_px: must be 1 to 64";
  if (iterations < 0 || iterations > 20) return "iterations: must be 0 to 20";
  if (max_hypotheses < 1 || max_hypotheses > 100) return "max_hypotheses: must be 1 to 100";
  if (!(min_score >= 0.0)) return "min_score: must be >= 0";
  if (!(vote_sigma_px >= 0.0)) return "vote_sigma_px: must be >= 0";
  if (!(translation_bandwidth > 0.0)) return "translation_bandwidth: must be positive";
  if (!(rotation_bandwidth_deg > 0.0)) return "rotation_bandwidth_deg: must be positive";
  if (!(foreground_radius > 0.0)) return "foreground_radius: must be positive";
  if (trees_per_iteration < 0) return "trees_per_iteration: must be >= 0";
  if (!(foreground_update_rate > 0.0 && foreground_update_rate <= 1.0)) return "foreground_update_rate: must be in (0, 1]";
  if (verify_rotations < 0 || verify_rotations > 20) return "verify_rotations: must be 0 to 20";
  if (!(min_verification >= 0.0 && min_verification <= 1.0)) return "min_verification: must be in [0, 1]";
  if (!(min_vote_score >= 0.0)) return "min_vote_score: must be >= 0";
  if (!(verify_tolerance_mm > 0.0)) return "verify_tolerance_mm: must be positive";
  return "";
}

namespace {

struct TestPatch {
  cv::Point pixel;
  Eigen::Vector3f point;     // camera frame
  Eigen::Quaternionf ray;    // ray frame
};

struct Vote {
  int patch;
  Eigen::Vector3f centre;
  Eigen::Quaternionf rotation;  // cam_from_model
  float weight;
  float u, v;  // where the centre projects: computed once, every peak's gathering reads it
};

// Whether two rotations are within `angle` of each other: quaternionAngle(a, b) <= angle
// without the acos (|a . b| = cos(half the angle)); the localisation asks this millions of
// times per frame.
inline bool withinAngle(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b, double cos_half_angle) {
  return std::abs(static_cast<double>(a.dot(b))) >= cos_half_angle;
}

// The rotation kernel exp(-0.5 (angle / sigma)^2) as a function of |a . b|, tabulated: the
// rotation density of a peak sums it over all pairs of its votes (90,000 per peak), where
// acos and exp dominated the localisation's time.
class RotationKernel {
 public:
  explicit RotationKernel(double sigma) : table_(kBins + 1) {
    for (int i = 0; i <= kBins; ++i) {
      const double angle = 2.0 * std::acos(std::min(1.0, static_cast<double>(i) / kBins));
      table_[i] = static_cast<float>(std::exp(-0.5 * (angle / sigma) * (angle / sigma)));
    }
  }
  float operator()(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) const {
    const float x = std::min(1.0f, std::abs(a.dot(b))) * kBins;
    const int i = std::min(kBins - 1, static_cast<int>(x));
    const float f = x - static_cast<float>(i);
    return table_[i] + f * (table_[i + 1] - table_[i]);
  }

 private:
  static constexpr int kBins = 8192;
  std::vector<float> table_;
};

class Inference {
 public:
  Inference(const Forest& forest, const Modalities& image, const Intrinsics& k, const DetectorOptions& options,
            const ObjectModel* model)
      : forest_(forest), image_(image), k_(k), options_(options), model_(model), rng_(options.seed),
        rotation_kernel_(options.rotation_bandwidth_deg * M_PI / 180.0) {}
  ProgressSink* progress_ = nullptr;

  DetectionResult run() {
    const auto start = std::chrono::steady_clock::now();
    samplePatches();
    descendOnce();
    initialiseLeafProbabilities();
    DetectionResult result;
    result.patches = static_cast<int>(patches_.size());
    const int trees = static_cast<int>(forest_.trees.size());
    std::vector<Hypothesis> previous;
    for (int it = 0; it <= options_.iterations; ++it) {
      // Cancel between rounds, so a studio's Cancel (or closing it) waits one round at most.
      reportProgress(progress_, "latent-class iterations", it, options_.iterations + 1);
      const bool final_round = it == options_.iterations;
      const std::vector<int> voting = final_round ? allTrees() : treesForIteration(it);
      std::vector<Vote> votes;
      cv::Mat vote_map, z_map;
      castVotes(voting, &votes, &vote_map, &z_map);
      // Rendering-based verification only for the final answer: the iterations only need
      // to know which patches are consensus, and the paper's single mode serves that.
      verify_now_ = final_round;
      std::vector<Hypothesis> hypotheses = localise(votes, vote_map, z_map);
      for (Hypothesis& h : hypotheses) {
        h.first_iteration = it;
        for (const Hypothesis& p : previous) {
          if ((p.centre_in_cam - h.centre_in_cam).norm() < 0.5 * forest_.diameter_mm) h.first_iteration = std::min(h.first_iteration, p.first_iteration);
        }
      }
      // The trace shows the leaf probabilities this iteration voted with (before its update).
      cv::Mat foreground_map = options_.keep_trace || final_round ? foregroundMap() : cv::Mat();
      std::vector<uint8_t> foreground;
      labelForeground(hypotheses, &foreground);
      const bool any_valid = std::any_of(hypotheses.begin(), hypotheses.end(), [](const Hypothesis& h) { return h.valid; });
      if (!final_round && any_valid) {
        // Co-training: the trees that did not vote learn from the labels the others produced.
        // Without a valid hypothesis there is no evidence, and labelling every patch background
        // would silence the forest: the leaves are left as they are.
        std::vector<int> learners;
        for (int t = 0; t < trees; ++t)
          if (std::find(voting.begin(), voting.end(), t) == voting.end()) learners.push_back(t);
        updateLeafProbabilities(learners.empty() ? voting : learners, foreground);
      }
      if (final_round) {
        segment(&hypotheses, foreground_map);
        if (options_.icp_refine && model_ != nullptr) refine(&hypotheses);
      }
      if (options_.keep_trace) {
        IterationTrace trace;
        trace.iteration = it;
        trace.trees = voting;
        trace.vote_map = vote_map;
        trace.foreground_probability = foreground_map;
        trace.hypotheses = hypotheses;
        result.trace.push_back(std::move(trace));
      }
      previous = hypotheses;
      if (final_round) result.hypotheses = std::move(hypotheses);
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

 private:
  std::vector<int> allTrees() const {
    std::vector<int> t(forest_.trees.size());
    std::iota(t.begin(), t.end(), 0);
    return t;
  }

  std::vector<int> treesForIteration(int it) {
    const int n = static_cast<int>(forest_.trees.size());
    if (n == 1) return {0};
    std::vector<int> chosen;
    if (options_.trees_per_iteration == 0) {
      for (int t = it % 2; t < n; t += 2) chosen.push_back(t);  // alternate halves
    } else {
      std::vector<int> all = allTrees();
      std::shuffle(all.begin(), all.end(), rng_);
      all.resize(std::min(n, options_.trees_per_iteration));
      std::sort(all.begin(), all.end());
      chosen = all;
    }
    return chosen;
  }

  void samplePatches() {
    const cv::Mat& depth = image_.depth_mm;
    for (int y = options_.stride_px / 2; y < depth.rows; y += options_.stride_px) {
      for (int x = options_.stride_px / 2; x < depth.cols; x += options_.stride_px) {
        const float z = depth.at<float>(y, x);
        if (!(z > 0.0f)) continue;
        TestPatch p;
        p.pixel = {x, y};
        p.point = k_.backProject(x, y, z).cast<float>();
        p.ray = rayFrame(p.point);
        patches_.push_back(p);
      }
    }
  }

  void descendOnce() {
    const size_t trees = forest_.trees.size();
    leaves_.assign(patches_.size() * trees, 0);
    tbb::parallel_for(size_t(0), patches_.size(), [&](size_t i) {
      const cv::Point c = patches_[i].pixel;
      for (size_t t = 0; t < trees; ++t) {
        leaves_[i * trees + t] = forest_.trees[t].descend([&](const PatchTemplate& templ, float tau) {
          return patchSimilarityExceeds(templ, image_, k_, c, forest_.patch, tau);
        });
      }
    });
  }

  void initialiseLeafProbabilities() {
    p_fg_.resize(forest_.trees.size());
    for (size_t t = 0; t < forest_.trees.size(); ++t) p_fg_[t].assign(forest_.trees[t].leaves.size(), 1.0f);
  }

  void castVotes(const std::vector<int>& voting, std::vector<Vote>* votes, cv::Mat* vote_map, cv::Mat* z_map) {
    const size_t trees = forest_.trees.size();
    *vote_map = cv::Mat::zeros(image_.depth_mm.size(), CV_32F);
    *z_map = cv::Mat::zeros(image_.depth_mm.size(), CV_32F);
    const float per_tree = 1.0f / static_cast<float>(voting.size());
    for (size_t i = 0; i < patches_.size(); ++i) {
      const TestPatch& p = patches_[i];
      for (int t : voting) {
        const int l = leaves_[i * trees + t];
        const float pfg = p_fg_[t][l];
        if (pfg <= 0.0f) continue;
        for (const VoteMode& m : forest_.trees[t].leaves[l].modes) {
          Vote v;
          v.patch = static_cast<int>(i);
          v.centre = p.point + p.ray * m.offset_in_ray;
          v.rotation = p.ray * m.rotation_in_ray;
          v.weight = pfg * m.weight * per_tree;  // Eq. 6-7: p(E | fg) p(fg), averaged over trees
          if (!(v.centre.z() > 0.0f)) continue;
          v.u = static_cast<float>(k_.fx * v.centre.x() / v.centre.z() + k_.cx);
          v.v = static_cast<float>(k_.fy * v.centre.y() / v.centre.z() + k_.cy);
          const int u = static_cast<int>(std::lround(v.u));
          const int w = static_cast<int>(std::lround(v.v));
          if (u < 0 || w < 0 || u >= vote_map->cols || w >= vote_map->rows) continue;
          vote_map->at<float>(w, u) += v.weight;
          z_map->at<float>(w, u) += v.weight * v.centre.z();
          votes->push_back(v);
        }
      }
    }
    if (options_.vote_sigma_px > 0.0) {
      cv::GaussianBlur(*vote_map, *vote_map, cv::Size(), options_.vote_sigma_px);
      cv::GaussianBlur(*z_map, *z_map, cv::Size(), options_.vote_sigma_px);
    }
  }

  // Number of stride cells the object's silhouette covers at depth z (a disc of 0.6 x diameter).
  double expectedPatches(double z) const {
    const double r_px = 0.3 * forest_.diameter_mm * k_.fx / z;
    return std::max(1.0, M_PI * r_px * r_px / (options_.stride_px * options_.stride_px));
  }

  std::vector<Hypothesis> localise(const std::vector<Vote>& votes, const cv::Mat& vote_map, const cv::Mat& z_map) {
    std::vector<Hypothesis> out;
    std::vector<std::vector<int>> supports;  // patches supporting each of `out`
    cv::Mat remaining = vote_map.clone();
    const double h = options_.translation_bandwidth * forest_.diameter_mm;
    const double rot_sigma = options_.rotation_bandwidth_deg * M_PI / 180.0;
    const double cos_half_sigma = std::cos(0.5 * std::min(rot_sigma, M_PI));
    const double cos_half_agreeing = std::cos(0.5 * std::min(1.5 * rot_sigma, M_PI));
    for (int n = 0; n < options_.max_hypotheses; ++n) {
      double max_value;
      cv::Point peak;
      cv::minMaxLoc(remaining, nullptr, &max_value, nullptr, &peak);
      if (max_value <= 0.0) break;
      const double z_peak = z_map.at<float>(peak) / std::max(1e-9f, vote_map.at<float>(peak));
      const double radius_px = 0.5 * forest_.diameter_mm * k_.fx / std::max(50.0, z_peak);
      cv::circle(remaining, peak, static_cast<int>(std::ceil(radius_px)), cv::Scalar(0), cv::FILLED);  // NMS
      // Stage 2: mean shift in 3D over the votes that project near the peak.
      std::vector<const Vote*> near;
      const double r2 = radius_px * radius_px;
      for (const Vote& v : votes) {
        const double du = v.u - peak.x, dw = v.v - peak.y;
        if (du * du + dw * dw <= r2) near.push_back(&v);
      }
      if (near.empty()) continue;
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      double wsum = 0.0;
      for (const Vote* v : near) t += v->weight * v->centre.cast<double>(), wsum += v->weight;
      t /= wsum;
      for (int iter = 0; iter < 30; ++iter) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        double ws = 0.0;
        for (const Vote* v : near) {
          const double k = v->weight * std::exp(-(v->centre.cast<double>() - t).squaredNorm() / (2 * h * h));
          sum += k * v->centre.cast<double>(), ws += k;
        }
        if (ws <= 0.0) break;
        const Eigen::Vector3d next = sum / ws;
        const bool done = (next - t).norm() < 0.01 * h;
        t = next;
        if (done) break;
      }
      std::vector<const Vote*> support;
      for (const Vote* v : near) {
        if ((v->centre.cast<double>() - t).norm() <= 2.0 * h) support.push_back(v);
      }
      if (support.empty()) continue;
      // Stage 3: the rotation mode given the translation: kernel density over the supporting
      // votes' rotations, the densest first; with a mesh, several modes are verified against
      // the depth and the best kept.
      std::vector<const Vote*> sample = support;
      if (sample.size() > 300) {
        std::shuffle(sample.begin(), sample.end(), rng_);
        sample.resize(300);
      }
      std::vector<double> density(sample.size(), 0.0);
      for (size_t i = 0; i < sample.size(); ++i) {
        double sum = 0.0;
        for (const Vote* v : sample) sum += v->weight * rotation_kernel_(sample[i]->rotation, v->rotation);
        density[i] = sum;
      }
      const bool verify = verify_now_ && model_ != nullptr && options_.verify_rotations > 0;
      const int wanted = verify ? options_.verify_rotations : 1;
      std::vector<Eigen::Quaternionf> candidates;
      std::vector<bool> taken(sample.size(), false);
      while (static_cast<int>(candidates.size()) < wanted) {
        int best = -1;
        for (size_t i = 0; i < sample.size(); ++i)
          if (!taken[i] && (best < 0 || density[i] > density[best])) best = static_cast<int>(i);
        if (best < 0) break;
        const Eigen::Quaternionf ref = sample[best]->rotation;
        QuaternionMean mode(ref);
        for (const Vote* v : support) {
          if (withinAngle(ref, v->rotation, cos_half_sigma)) mode.add(v->rotation, v->weight);
        }
        candidates.push_back(mode.mean());
        for (size_t i = 0; i < sample.size(); ++i) taken[i] = taken[i] || withinAngle(ref, sample[i]->rotation, cos_half_sigma);
      }
      if (candidates.empty()) continue;
      Eigen::Quaternionf rotation = candidates.front();
      double agreement = 1.0;
      if (verify) {
        // Half turns about the model axes: the poses that orientation-only features confuse
        // with the true one on box- and cylinder-like objects.
        const size_t modes = candidates.size();
        for (size_t c = 0; c < modes; ++c) {
          for (int a = 0; a < 3; ++a) {
            const Eigen::Vector3f axis = Eigen::Vector3f::Unit(a);
            candidates.push_back(candidates[c] * Eigen::Quaternionf(Eigen::AngleAxisf(float(M_PI), axis)));
          }
        }
        agreement = -1.0;
        for (const Eigen::Quaternionf& c : candidates) {
          const double a = verificationScore(c, t);
          if (a > agreement) agreement = a, rotation = c;
        }
      }
      // The score counts the votes that agree on the whole pose: near in translation and
      // within the rotation kernel of the chosen rotation. Clutter can pile translation
      // votes on a peak; it rarely agrees on the rotation too.
      double mass = 0.0;
      std::vector<const Vote*> agreeing;
      for (const Vote* v : support) {
        if (withinAngle(rotation, v->rotation, cos_half_agreeing)) agreeing.push_back(v), mass += v->weight;
      }
      support = std::move(agreeing);
      Hypothesis hyp;
      hyp.obj_id = forest_.obj_id;
      hyp.centre_in_cam = t;
      const Eigen::Matrix3d r = rotation.toRotationMatrix().cast<double>();
      hyp.cam_from_model = Rigid3d(r, t - r * forest_.centre_in_model.cast<double>());
      hyp.vote_score = mass / expectedPatches(t.z());
      hyp.depth_agreement = agreement;
      hyp.score = hyp.vote_score * agreement;
      hyp.valid = verify ? agreement >= options_.min_verification && hyp.vote_score >= options_.min_vote_score
                         : hyp.vote_score >= options_.min_score;
      out.push_back(hyp);
      supports.emplace_back();  // remembered for Eq. 8
      for (const Vote* v : support) supports.back().push_back(v->patch);
    }
    // Two peaks on the same object: keep the stronger.
    std::vector<size_t> order(out.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return out[a].score > out[b].score; });
    std::vector<Hypothesis> kept;
    std::vector<std::vector<int>> kept_support;
    for (size_t i : order) {
      bool duplicate = false;
      for (const Hypothesis& k : kept) duplicate |= (k.centre_in_cam - out[i].centre_in_cam).norm() < 0.5 * forest_.diameter_mm;
      if (duplicate) continue;
      kept.push_back(out[i]);
      kept_support.push_back(std::move(supports[i]));
    }
    hypothesis_support_ = std::move(kept_support);
    return kept;
  }

  // How well the model rendered at a pose explains the image: the product of
  //  - depth: of the rendered pixels with a measurement, the fraction within tolerance,
  //    counting measurements in front (an occluder) as neither for nor against and behind
  //    (seeing through where the object should be) as against;
  //  - appearance: LINEMOD's holistic test on the render, the mean response of the rendered
  //    gradient and normal labels against the image's spread labels at the same pixels.
  // Depth alone cannot tell a cup's handle side (a few percent of its pixels); the edges can.
  double verificationScore(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre) {
    const Eigen::Matrix3d r = rotation.toRotationMatrix().cast<double>();
    const Rigid3d pose(r, centre - r * forest_.centre_in_model.cast<double>());
    RenderOptions render_options;
    render_options.want_colour = true;
    renderInto(k_, {{model_, pose}}, render_options, &verify_buffer_);
    const cv::Rect box = verify_buffer_.drawn;
    if (box.area() == 0) return 0.0;
    long inliers = 0, against = 0;
    const float tol = static_cast<float>(options_.verify_tolerance_mm);
    for (int y = box.y; y < box.y + box.height; ++y) {
      const float* rendered = verify_buffer_.depth_mm.ptr<float>(y);
      const float* measured = image_.depth_mm.ptr<float>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (!(rendered[x] > 0.0f) || !(measured[x] > 0.0f)) continue;
        const float d = measured[x] - rendered[x];
        if (std::abs(d) <= tol) ++inliers;
        else if (d > tol) ++against;
      }
    }
    const double depth = inliers + against > 0 ? static_cast<double>(inliers) / static_cast<double>(inliers + against) : 0.0;
    // Appearance on the render's own crop (cheap: the object's box only).
    const cv::Rect crop = (box + cv::Size(4, 4) - cv::Point(2, 2)) & cv::Rect(0, 0, k_.width, k_.height);
    Intrinsics kc = k_;
    kc.cx -= crop.x, kc.cy -= crop.y, kc.width = crop.width, kc.height = crop.height;
    const Modalities rendered = computeModalities(verify_buffer_.colour(crop).clone(), verify_buffer_.depth_mm(crop).clone(), kc, forest_.modalities);
    const ResponseTable& lut = responseTable();
    double sum = 0.0;
    long n = 0;
    for (int y = 0; y < crop.height; y += 2) {
      for (int x = 0; x < crop.width; x += 2) {
        const uint8_t g = rendered.gradient.at<uint8_t>(y, x), nn = rendered.normal.at<uint8_t>(y, x);
        if (g) sum += lut.gradient[std::countr_zero(g)][image_.gradient_spread.at<uint8_t>(y + crop.y, x + crop.x)], ++n;
        if (nn) sum += lut.normal[std::countr_zero(nn)][image_.normal_spread.at<uint8_t>(y + crop.y, x + crop.x)], ++n;
      }
    }
    const double appearance = n > 0 ? sum / static_cast<double>(n) : 0.0;
    // Colour, as LINEMOD's final colour check: on pixels where the depth agrees, the fraction
    // whose chromaticity (r, g, b) / (r + g + b) matches the render's within 0.08. Gradients
    // are orientation-only (mod 180 degrees), so a box turned half a turn looks the same to
    // them; a red button on the wrong side does not look the same to this.
    long colour_match = 0, colour_total = 0;
    if (!image_.colour.empty()) {
      for (int y = box.y; y < box.y + box.height; y += 2) {
        for (int x = box.x; x < box.x + box.width; x += 2) {
          const float rz = verify_buffer_.depth_mm.at<float>(y, x), mz = image_.depth_mm.at<float>(y, x);
          if (!(rz > 0.0f) || !(mz > 0.0f) || std::abs(mz - rz) > tol) continue;
          const cv::Vec3b a = verify_buffer_.colour.at<cv::Vec3b>(y, x), b = image_.colour.at<cv::Vec3b>(y, x);
          const float sa = 1.0f + a[0] + a[1] + a[2], sb = 1.0f + b[0] + b[1] + b[2];
          const float d = std::abs(a[0] / sa - b[0] / sb) + std::abs(a[1] / sa - b[1] / sb) + std::abs(a[2] / sa - b[2] / sb);
          colour_match += d < 0.08f;
          ++colour_total;
        }
      }
    }
    const double colour = colour_total > 0 ? static_cast<double>(colour_match) / colour_total : appearance;
    return depth * (0.5 * appearance + 0.5 * colour);
  }

  // Eq. 8: a patch is foreground when it voted for a valid hypothesis and lies within the
  // foreground radius of its centre; consensus masks are painted on the way.
  void labelForeground(std::vector<Hypothesis>& hypotheses, std::vector<uint8_t>* fg) {
    fg->assign(patches_.size(), 0);
    const double radius = options_.foreground_radius * forest_.diameter_mm;
    const int half = options_.stride_px / 2;
    for (size_t h = 0; h < hypotheses.size(); ++h) {
      Hypothesis& hyp = hypotheses[h];
      hyp.consensus_mask = cv::Mat::zeros(image_.depth_mm.size(), CV_8U);
      for (int p : hypothesis_support_[h]) {
        if ((patches_[p].point.cast<double>() - hyp.centre_in_cam).norm() > radius) continue;
        const cv::Rect cell(patches_[p].pixel.x - half, patches_[p].pixel.y - half, options_.stride_px, options_.stride_px);
        hyp.consensus_mask(cell & cv::Rect(0, 0, hyp.consensus_mask.cols, hyp.consensus_mask.rows)).setTo(255);
        if (hyp.valid) (*fg)[p] = 1;
      }
    }
  }

  void updateLeafProbabilities(const std::vector<int>& trees_to_update, const std::vector<uint8_t>& fg) {
    const size_t trees = forest_.trees.size();
    std::vector<int> leaf_of_patch(patches_.size());
    for (int t : trees_to_update) {
      for (size_t i = 0; i < patches_.size(); ++i) leaf_of_patch[i] = leaves_[i * trees + t];
      updateLeafForegroundProbabilities(leaf_of_patch, fg, &p_fg_[t], options_.foreground_update_rate);
    }
  }

  cv::Mat foregroundMap() const {
    cv::Mat map = cv::Mat::zeros(image_.depth_mm.size(), CV_32F);
    const size_t trees = forest_.trees.size();
    const int half = options_.stride_px / 2;
    for (size_t i = 0; i < patches_.size(); ++i) {
      float sum = 0.0f;
      for (size_t t = 0; t < trees; ++t) sum += p_fg_[t][leaves_[i * trees + t]];
      const cv::Rect cell(patches_[i].pixel.x - half, patches_[i].pixel.y - half, options_.stride_px, options_.stride_px);
      map(cell & cv::Rect(0, 0, map.cols, map.rows)).setTo(sum / static_cast<float>(trees));
    }
    return map;
  }

  // Final segmentation M = B(theta) n Z: the projected 3D bounding box of the model at the
  // hypothesis, intersected with the pixels whose foreground probability exceeds 0.5.
  void segment(std::vector<Hypothesis>* hypotheses, const cv::Mat& foreground) const {
    const cv::Mat z = foreground > 0.5f;
    for (Hypothesis& h : *hypotheses) {
      std::vector<cv::Point2f> corners;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3f corner = forest_.bbox_min + Eigen::Vector3f((c & 1) ? forest_.bbox_size.x() : 0.0f,
                                                                          (c & 2) ? forest_.bbox_size.y() : 0.0f,
                                                                          (c & 4) ? forest_.bbox_size.z() : 0.0f);
        const Eigen::Vector3d p = h.cam_from_model * corner.cast<double>();
        if (p.z() <= 0.0) continue;
        const Eigen::Vector2d uv = k_.project(p);
        corners.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
      }
      h.segmentation = cv::Mat::zeros(foreground.size(), CV_8U);
      if (corners.size() < 3) continue;
      std::vector<cv::Point2f> hull;
      cv::convexHull(corners, hull);
      std::vector<cv::Point> polygon(hull.begin(), hull.end());
      cv::fillConvexPoly(h.segmentation, polygon, cv::Scalar(255));
      h.segmentation &= z;
    }
  }

  void refine(std::vector<Hypothesis>* hypotheses) const {
    for (Hypothesis& h : *hypotheses) {
      if (!h.valid) continue;  // ICP is the slow part: only what will be reported
      IcpOptions icp;
      icp.stride_px = 3;
      const IcpResult r = refineWithIcp(*model_, h.cam_from_model, image_.depth_mm, k_, h.segmentation, icp);
      if (!r.converged) continue;
      h.cam_from_model = r.cam_from_model;
      h.centre_in_cam = r.cam_from_model * forest_.centre_in_model.cast<double>();
      h.icp_rmse_mm = r.rmse_mm;
    }
  }

  const Forest& forest_;
  const Modalities& image_;
  const Intrinsics& k_;
  const DetectorOptions& options_;
  const ObjectModel* model_;
  RenderResult verify_buffer_;
  bool verify_now_ = false;
  std::mt19937_64 rng_;
  RotationKernel rotation_kernel_;
  std::vector<TestPatch> patches_;
  std::vector<int> leaves_;                // [patch * trees + tree]
  std::vector<std::vector<float>> p_fg_;   // [tree][leaf]
  std::vector<std::vector<int>> hypothesis_support_;  // of the last localise()
};

}  // namespace

void updateLeafForegroundProbabilities(const std::vector<int>& leaf_of_patch, const std::vector<uint8_t>& foreground,
                                       std::vector<float>* p_fg, double rate) {
  std::vector<float> fg_count(p_fg->size(), 0.0f), all(p_fg->size(), 0.0f);
  for (size_t i = 0; i < leaf_of_patch.size(); ++i) {
    all[leaf_of_patch[i]] += 1.0f;
    fg_count[leaf_of_patch[i]] += foreground[i] ? 1.0f : 0.0f;
  }
  for (size_t l = 0; l < all.size(); ++l) {
    if (all[l] > 0.0f) (*p_fg)[l] = static_cast<float>((1.0 - rate) * (*p_fg)[l] + rate * (fg_count[l] / all[l]));
  }
}

DetectionResult detect(const Forest& forest, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, const ObjectModel* model, ProgressSink* progress) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  if (image.depth_mm.empty()) throw std::invalid_argument("detection needs a depth image");
  Inference inference(forest, image, intrinsics, options, model);
  inference.progress_ = progress;
  return inference.run();
}

}  // namespace lchf::detector
