#include "lchf/detector.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <opencv2/imgproc.hpp>
#include <random>

#include "geometry/quaternions.h"
#include "lchf/candidate_verification.h"
#include "lchf/descent.h"
#include "lchf/detector_model.h"
#include "lchf/explaining_away.h"
#include "lchf/hypothesis_finishing.h"
#include "lchf/pose_search.h"
#include "lchf/training_data.h"
#include "lchf/verification.h"
#include "lchf/vote_kernels.h"
#include "lchf/vote_peaks.h"
#include "lchf/vote_cache.h"
#include "lchf/votes.h"
#include "render/rasterizer.h"
#include "util/stopwatch.h"

namespace lchf::detector {

namespace {

using namespace detail;

class Inference {
 public:
  Inference(const DetectorModel& prepared, const Modalities& image, const Intrinsics& k, const DetectorOptions& options)
      : forest_(*prepared.forest), image_(image), k_(k), options_(options), model_(prepared.mesh.get()),
        render_mesh_(prepared.render_mesh.get()), search_table_(prepared.search_table),
        candidate_turns_(prepared.candidate_turns), rng_(options.seed),
        rotation_kernel_(options.localisation.rotation_bandwidth_deg * M_PI / 180.0), rotations_(options.descent.in_plane_search) {
    // The ray frame's x and y are the image's (x right, y down, z along the ray): the turn by
    // +angle about z is the image turn PackedTemplate applies.
    for (int r = 0; r < rotations_; ++r)
      turns_.emplace_back(Eigen::AngleAxisf(static_cast<float>(2.0 * M_PI * r / rotations_), Eigen::Vector3f::UnitZ()));
    peak_scratch_.resize(rotations_);
    Workspace& w = threadWorkspace();
    std::swap(cache_, w.cache), std::swap(maps_, w.maps);
    if (prepared.verification) {
      verifier_.emplace(*render_mesh_, image_, k_, forest_.modalities, options_.verification.verify_tolerance_mm, forest_.centre_in_model);
    }
  }
  ~Inference() {
    Workspace& w = threadWorkspace();
    std::swap(cache_, w.cache), std::swap(maps_, w.maps);
  }
  Inference(const Inference&) = delete;
  Inference& operator=(const Inference&) = delete;
  ProgressSink* progress_ = nullptr;

  DetectionResult run() {
    const auto start = std::chrono::steady_clock::now();
    DetectionResult result;
    StageSeconds& times = result.stages;
    Stopwatch clock;
    patches_ = samplePatches(image_, k_, options_.descent.stride_px);
    leaves_ = descendPatches(forest_, image_, k_, patches_, rotations_);
    times.descent += clock.lap();
    cacheVotes(VoteSources{forest_, patches_, leaves_, turns_, k_, image_.depth_mm.size(), options_.latent.background_prior}, &cache_);
    initialiseLeafProbabilities();
    times.voting += clock.lap();
    result.patches = static_cast<int>(patches_.size());
    const int trees = static_cast<int>(forest_.trees.size());
    std::vector<Hypothesis> previous;
    for (int it = 0; it <= options_.latent.iterations; ++it) {
      // Cancel between rounds, so a studio's Cancel (or closing it) waits one round at most.
      reportProgress(progress_, "latent-class iterations", it, options_.latent.iterations + 1);
      const bool final_round = it == options_.latent.iterations;
      const std::vector<int> voting = final_round ? allTrees() : treesForIteration(it);
      VoteMaps& maps = maps_;
      castVotes(p_fg_, voting, voteLayout(), &cache_, &maps);
      cv::Mat vote_map;  // the trace's: the workspace's maps are overwritten next round
      if (options_.keep_trace) vote_map = maps.total().clone();
      times.voting += clock.lap();
      // Rendering-based verification for the final answer, and with verify_iterations for
      // every round's validity too (see DetectorOptions).
      verify_now_ = final_round || options_.latent.verify_iterations;
      verification_seconds_ = 0.0;
      std::vector<Hypothesis> hypotheses = localise(voting, it, &maps);
      times.verification += verification_seconds_;
      times.localisation += clock.lap() - verification_seconds_;
      for (Hypothesis& h : hypotheses) {
        h.first_iteration = it;
        for (const Hypothesis& p : previous) {
          if ((p.centre_in_cam - h.centre_in_cam).norm() < 0.5 * forest_.diameter_mm) h.first_iteration = std::min(h.first_iteration, p.first_iteration);
        }
      }
      // The trace shows the leaf probabilities this iteration voted with (before its update).
      cv::Mat foreground_map = options_.keep_trace || final_round ? foregroundMap() : cv::Mat();
      std::vector<uint8_t> foreground;
      labelForeground(hypotheses, final_round || options_.keep_trace, &foreground);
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
      times.labelling += clock.lap();
      if (final_round) {
        segmentHypotheses(forest_, k_, foreground_map, &hypotheses);
        if (options_.icp_refine && model_ != nullptr) refineValidWithIcp(*model_, forest_, image_.depth_mm, k_, &hypotheses);
        times.refinement += clock.lap();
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
    if (verifier_) result.work = verifier_->work();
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
    if (options_.latent.trees_per_iteration == 0) {
      for (int t = it % 2; t < n; t += 2) chosen.push_back(t);  // alternate halves
    } else {
      std::vector<int> all = allTrees();
      std::shuffle(all.begin(), all.end(), rng_);
      all.resize(std::min(n, options_.latent.trees_per_iteration));
      std::sort(all.begin(), all.end());
      chosen = all;
    }
    return chosen;
  }

  void initialiseLeafProbabilities() {
    p_fg_.resize(forest_.trees.size());
    for (size_t t = 0; t < forest_.trees.size(); ++t) {
      const std::vector<Leaf>& leaves = forest_.trees[t].leaves;
      p_fg_[t].resize(leaves.size());
      for (size_t l = 0; l < leaves.size(); ++l) p_fg_[t][l] = options_.latent.background_prior ? leaves[l].background_prior : 1.0f;
    }
  }

  VoteLayout voteLayout() const {
    return {patches_.size(), rotations_, image_.depth_mm.size(), options_.localisation.vote_sigma_px};
  }

  // Number of stride cells the object's silhouette covers at depth z (a disc of 0.6 x diameter).
  double expectedPatches(double z) const {
    const double r_px = 0.3 * forest_.diameter_mm * k_.fx / z;
    return std::max(1.0, M_PI * r_px * r_px / (options_.descent.stride_px * options_.descent.stride_px));
  }

  // One vote peak on its way to a hypothesis: where it is, its votes, and (as PeakCandidates,
  // lchf/candidate_verification.h) its place and the candidate poses.
  struct Peak : PeakCandidates {
    int turn = 0;                         // of the in-plane search: whose votes it gathers
    float mass = 0.0f;                    // the smoothed vote map at the peak
    cv::Point pixel;
    double radius_px = 0.0;
    std::vector<VoteRef> support;
  };

  // Stage 1 (lchf/vote_peaks.h) on one turn's map.
  std::vector<Peak> findPeaks(const cv::Mat& vote_map, const cv::Mat& raw_mass, const cv::Mat& z_map, int turn) {
    std::vector<Peak> peaks;
    for (const MapPeak& m : mapPeaks(vote_map, raw_mass, z_map, options_.localisation.max_hypotheses, 0.5 * forest_.diameter_mm, k_.fx,
                                     options_.localisation.vote_sigma_px, &peak_scratch_[turn])) {
      Peak p;
      p.turn = turn, p.mass = m.mass, p.pixel = m.pixel, p.radius_px = m.radius_px;
      peaks.push_back(std::move(p));
    }
    return peaks;
  }

  // Stages 2 and 3 for one peak: mean shift in 3D over the votes that project near it, then
  // the rotation modes given the translation (kernel density over the supporting votes'
  // rotations, the densest first; `wanted` of them, plus their half turns when verifying).
  void shiftToMode(const std::vector<int>& voting, int wanted, bool with_half_turns, std::mt19937_64& rng, Peak* p) const {
    const double h = options_.localisation.translation_bandwidth * forest_.diameter_mm;
    const double rot_sigma = options_.localisation.rotation_bandwidth_deg * M_PI / 180.0;
    const double cos_half_sigma = std::cos(0.5 * std::min(rot_sigma, M_PI));
    std::vector<VoteRef> near;
    const double r2 = p->radius_px * p->radius_px;
    const cv::Point peak = p->pixel;
    const int rows = image_.depth_mm.rows;
    const int first_row = std::clamp(static_cast<int>(std::floor(peak.y - p->radius_px)), 0, rows - 1);
    const int last_row = std::clamp(static_cast<int>(std::ceil(peak.y + p->radius_px)), 0, rows - 1);
    for (int tree : voting) {
      const HugePageVector<Vote>& votes = cache_.votes[tree];
      const std::vector<float>& weights = cache_.weights[tree];
      const std::vector<int>& starts = cache_.row_starts[tree];
      const int turn_rows = p->turn * rows;
      for (int i = starts[turn_rows + first_row]; i < starts[turn_rows + last_row + 1]; ++i) {
        const Vote& v = votes[i];
        const double du = v.u - peak.x, dw = v.v - peak.y;
        if (weights[i] > 0.0f && du * du + dw * dw <= r2)
          near.push_back({&v, weights[i]});
      }
    }
    if (near.empty()) return;
    // The votes' centres side by side for the iterations (each iteration read them through the
    // votes, 64 bytes apart); the same sums in the same order.
    std::vector<Eigen::Vector3f> centres(near.size());
    for (size_t i = 0; i < near.size(); ++i) centres[i] = near[i]->centre;
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    for (size_t i = 0; i < near.size(); ++i) t += near[i].weight * centres[i].cast<double>(), wsum += near[i].weight;
    t /= wsum;
    const float inv_h2 = static_cast<float>(1.0 / (h * h));
    for (int iter = 0; iter < 30; ++iter) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double ws = 0.0;
      const Eigen::Vector3f tf = t.cast<float>();
      for (size_t i = 0; i < near.size(); ++i) {
        const float k = near[i].weight * translation_kernel_((centres[i] - tf).squaredNorm() * inv_h2);
        if (k == 0.0f) continue;
        sum += static_cast<double>(k) * centres[i].cast<double>(), ws += k;
      }
      if (ws <= 0.0) break;
      const Eigen::Vector3d next = sum / ws;
      const bool done = (next - t).norm() < 0.01 * h;
      t = next;
      if (done) break;
    }
    std::vector<VoteRef>& support = p->support;
    for (const VoteRef& v : near) {
      if ((v->centre.cast<double>() - t).norm() <= 2.0 * h) support.push_back(v);
    }
    if (support.empty()) return;
    std::vector<Peak::Candidate>& candidates = p->candidates;
    for (const Eigen::Quaternionf& mode : rotationModes(support, wanted, rotation_kernel_, cos_half_sigma, rng)) candidates.push_back({mode, t});
    if (candidates.empty()) return;
    if (with_half_turns) {
      // Half turns about the model axes: the poses that orientation-only features confuse
      // with the true one on box- and cylinder-like objects.
      const size_t modes = candidates.size();
      for (size_t c = 0; c < modes; ++c) {
        for (int a = 0; a < 3; ++a)
          candidates.push_back({candidates[c].rotation * Eigen::Quaternionf(Eigen::AngleAxisf(float(M_PI), Eigen::Vector3f::Unit(a))), t});
      }
    }
    p->centre = t;
    p->found = true;
  }

  Rigid3d poseOf(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre) const {
    return poseAtCentre(rotation, centre, forest_.centre_in_model);
  }

  // The peaks are independent once found: their mean shifts, and then every verification
  // render, run in parallel (each peak its own random stream, so results do not depend on
  // the scheduling).
  // Stages 3-5 (hypothesesAt) inside explaining away's passes (stage 6, beyond the paper,
  // DetectorOptions::explain_away; lchf/explaining_away.h): pass 0 takes the strongest
  // hypotheses apart from each other; each later pass silences the patches on the pixels the
  // valid ones explain, builds the maps again from the rest and keeps a new valid hypothesis
  // when most of what it explains was not explained yet (each new one then counts as explained
  // for the next). Needs the verification's renders; without them, pass 0 alone.
  std::vector<Hypothesis> localise(const std::vector<int>& voting, int round, VoteMaps* maps) {
    const bool verify = verify_now_ && model_ != nullptr && options_.verification.verify_rotations > 0;
    const int passes = verify ? options_.explain_away.explain_away_passes : 0;
    std::vector<Hypothesis> kept;
    std::vector<std::vector<int>> supports;  // patches supporting each hypothesis
    std::optional<ExplainedPixels> explained;
    for (int pass = 0; pass <= passes; ++pass) {
      if (pass > 0) {
        if (!silenceExplainedPatches(voting, explained->mask())) break;
        accumulateVotes(cache_, voting, voteLayout(), maps);  // the round's maps are not read again
      }
      std::vector<std::vector<int>> found_supports;
      std::vector<Hypothesis> found = hypothesesAt(voting, round, pass, verify, *maps, &found_supports);
      Stopwatch marking;  // rendering what hypotheses explain counts as verification
      bool added = false;
      if (pass == 0) {
        kept = strongestApart(found, &found_supports);
        supports = std::move(found_supports);
        marking.lap();  // the suppression is localisation's, as before explaining away was a loop
        if (passes > 0) {
          explained.emplace(*render_mesh_, image_.depth_mm, k_, options_.verification.verify_tolerance_mm);
          for (const Hypothesis& h : kept)
            if (h.valid) explained->add(h.cam_from_model);
        }
      } else {
        for (size_t i : byScore(found)) {
          if (!found[i].valid || !explained->addIfMostlyNew(found[i].cam_from_model, options_.explain_away.explained_overlap))
            continue;
          kept.push_back(found[i]);
          supports.push_back(std::move(found_supports[i]));
          added = true;
        }
      }
      verification_seconds_ += marking.lap();
      if (pass > 0 && !added) break;
    }
    // Sorted by score, with their supports.
    std::vector<Hypothesis> sorted;
    std::vector<std::vector<int>> sorted_supports;
    for (size_t i : byScore(kept)) sorted.push_back(std::move(kept[i])), sorted_supports.push_back(std::move(supports[i]));
    hypothesis_support_ = std::move(sorted_supports);
    return sorted;
  }

  // Zeroes the weights of the votes cast by patches on `explained` pixels; false when none
  // had weight.
  bool silenceExplainedPatches(const std::vector<int>& voting, const cv::Mat& explained) {
    // Which virtual patches lie on explained pixels, once, not once per vote; then each tree's
    // weights on their own (in parallel).
    std::vector<uint8_t> silenced(virtualPatches());
    for (size_t v = 0; v < silenced.size(); ++v) silenced[v] = explained.at<uint8_t>(patchOf(v).pixel) != 0;
    std::atomic<bool> any = false;
    tbb::parallel_for(size_t(0), voting.size(), [&](size_t n) {
      const HugePageVector<Vote>& votes = cache_.votes[voting[n]];
      std::vector<float>& weights = cache_.weights[voting[n]];
      bool silenced_any = false;
      for (size_t i = 0; i < votes.size(); ++i) {
        if (weights[i] == 0.0f || !silenced[votes[i].patch]) continue;
        weights[i] = 0.0f;
        silenced_any = true;
      }
      if (silenced_any) any = true;
    });
    return any;
  }

  static std::vector<size_t> byScore(const std::vector<Hypothesis>& h) {
    std::vector<size_t> order(h.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return h[a].score > h[b].score; });
    return order;
  }

  // Two peaks on the same object: keep the stronger (with its support).
  std::vector<Hypothesis> strongestApart(const std::vector<Hypothesis>& out, std::vector<std::vector<int>>* supports) const {
    std::vector<Hypothesis> kept;
    std::vector<std::vector<int>> kept_support;
    for (size_t i : byScore(out)) {
      bool duplicate = false;
      for (const Hypothesis& k : kept) duplicate |= (k.centre_in_cam - out[i].centre_in_cam).norm() < 0.5 * forest_.diameter_mm;
      if (duplicate) continue;
      kept.push_back(out[i]);
      kept_support.push_back(std::move((*supports)[i]));
    }
    *supports = std::move(kept_support);
    return kept;
  }

  // One hypothesis per peak of `maps` (the strongest over every turn's map), and the patches
  // supporting each (for Eq. 8).
  std::vector<Hypothesis> hypothesesAt(const std::vector<int>& voting, int round, int pass, bool verify, const VoteMaps& maps,
                                       std::vector<std::vector<int>>* supports) {
    std::vector<std::vector<Peak>> of_turn(rotations_);  // each turn's map on its own, in parallel
    tbb::parallel_for(0, rotations_, [&](int r) { of_turn[r] = findPeaks(maps.mass[r], maps.raw[r], maps.depth[r], r); });
    std::vector<Peak> peaks;
    for (std::vector<Peak>& more : of_turn) peaks.insert(peaks.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
    std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.mass > b.mass; });
    if (static_cast<int>(peaks.size()) > options_.localisation.max_hypotheses) peaks.resize(options_.localisation.max_hypotheses);
    const int wanted = verify ? options_.verification.verify_rotations : 1;
    tbb::parallel_for(size_t(0), peaks.size(), [&](size_t n) {
      std::mt19937_64 rng(options_.seed * 1000003u + static_cast<uint64_t>(round) * 1009u + static_cast<uint64_t>(pass) * 100003u + n);
      shiftToMode(voting, wanted, verify, rng, &peaks[n]);
    });
    if (verify) {
      Stopwatch verifying;
      std::vector<PeakCandidates*> places;
      for (Peak& p : peaks) places.push_back(&p);
      mergeNearPeaks(options_.search.merge_peaks_within * forest_.diameter_mm, places);
      if (search_table_) {
        PoseSearchOptions search;
        search.returned = options_.search.pose_search;
        search.rolls = options_.search.pose_search_rolls;
        search.min_coarse = options_.search.min_coarse_agreement > 0.0 ? options_.search.min_coarse_agreement : -2.0;
        verifier_->addSearchedPoses(*search_table_, search, options_.search.reuse_search_within, places);
        verifier_->screenVoteCandidates(*search_table_, options_.verification.vote_candidates_rendered, places);
      }
      verifier_->verify(places);
      if (!candidate_turns_.empty()) {
        // The chosen candidate's turns about the model's near-symmetries; ties keep the
        // earlier candidate.
        verifier_->addTurnsOfChosen(candidate_turns_, places, options_.turns.turn_min_depth_agreement);
        verifier_->verify(places);
      }
      verification_seconds_ += verifying.lap();
    }
    const double rot_sigma = options_.localisation.rotation_bandwidth_deg * M_PI / 180.0;
    const double cos_half_agreeing = std::cos(0.5 * std::min(1.5 * rot_sigma, M_PI));
    std::vector<Hypothesis> out;
    supports->clear();
    for (Peak& p : peaks) {
      if (!p.found) continue;
      size_t chosen = 0;
      double agreement = 1.0;
      if (verify) {
        chosen = CandidateVerifier::chosen(p);
        agreement = p.agreement[chosen];
      }
      const Peak::Candidate& pose = p.candidates[chosen];
      // The score counts the votes that agree on the whole pose: near in translation and
      // within the rotation kernel of the chosen rotation. Clutter can pile translation
      // votes on a peak; it rarely agrees on the rotation too. A searched pose was found
      // because the votes' rotations were wrong: there the votes only say where, and all
      // the translation support counts (the verification has judged the rotation).
      double mass = 0.0;
      std::vector<int> agreeing;
      for (const VoteRef& v : p.support) {
        if (pose.searched || withinAngle(pose.rotation, v->rotation, cos_half_agreeing)) agreeing.push_back(v->patch), mass += v.weight;
      }
      Hypothesis hyp;
      hyp.obj_id = forest_.obj_id;
      hyp.centre_in_cam = pose.centre;
      hyp.cam_from_model = poseOf(pose.rotation, pose.centre);
      hyp.vote_score = mass / expectedPatches(p.centre.z());
      hyp.depth_agreement = agreement;
      hyp.score = hyp.vote_score * agreement;
      hyp.valid = verify ? agreement >= options_.verification.min_verification && hyp.vote_score >= options_.verification.min_vote_score
                         : hyp.vote_score >= options_.localisation.min_score;
      out.push_back(hyp);
      supports->push_back(std::move(agreeing));  // remembered for Eq. 8
    }
    if (verify && options_.verification.silhouette_scoring) {
      Stopwatch judging;
      verifier_->scoreSilhouettes(options_.verification.min_silhouette_contrast, &out);
      verification_seconds_ += judging.lap();
    }
    return out;
  }

  // Eq. 8: a patch is foreground when it voted for a valid hypothesis and lies within the
  // foreground radius of its centre; consensus masks are painted on the way.
  // The masks are painted only when someone will look at them (the trace, the final answer).
  void labelForeground(std::vector<Hypothesis>& hypotheses, bool paint_masks, std::vector<uint8_t>* fg) {
    fg->assign(virtualPatches(), 0);
    const double radius = options_.latent.foreground_radius * forest_.diameter_mm;
    const int half = options_.descent.stride_px / 2;
    for (size_t h = 0; h < hypotheses.size(); ++h) {
      Hypothesis& hyp = hypotheses[h];
      if (paint_masks) hyp.consensus_mask = cv::Mat::zeros(image_.depth_mm.size(), CV_8U);
      for (int p : hypothesis_support_[h]) {
        const TestPatch& patch = patchOf(p);
        if ((patch.point.cast<double>() - hyp.centre_in_cam).norm() > radius) continue;
        if (hyp.valid) (*fg)[p] = 1;
        if (!paint_masks) continue;
        const cv::Rect cell(patch.pixel.x - half, patch.pixel.y - half, options_.descent.stride_px, options_.descent.stride_px);
        hyp.consensus_mask(cell & cv::Rect(0, 0, hyp.consensus_mask.cols, hyp.consensus_mask.rows)).setTo(255);
      }
    }
  }

  void updateLeafProbabilities(const std::vector<int>& trees_to_update, const std::vector<uint8_t>& fg) {
    const size_t trees = forest_.trees.size();
    std::vector<int> leaf_of_patch(virtualPatches());
    for (int t : trees_to_update) {
      for (size_t i = 0; i < leaf_of_patch.size(); ++i) leaf_of_patch[i] = leaves_[i * trees + t];
      updateLeafForegroundProbabilities(leaf_of_patch, fg, &p_fg_[t], options_.latent.foreground_update_rate);
    }
  }

  cv::Mat foregroundMap() const {
    cv::Mat map = cv::Mat::zeros(image_.depth_mm.size(), CV_32F);
    const size_t trees = forest_.trees.size();
    const int half = options_.descent.stride_px / 2;
    for (size_t i = 0; i < patches_.size(); ++i) {
      // With the in-plane search: the turn whose leaves say foreground most.
      float best = 0.0f;
      for (int r = 0; r < rotations_; ++r) {
        const size_t v = r * patches_.size() + i;
        float sum = 0.0f;
        for (size_t t = 0; t < trees; ++t) sum += p_fg_[t][leaves_[v * trees + t]];
        best = std::max(best, sum / static_cast<float>(trees));
      }
      const cv::Rect cell(patches_[i].pixel.x - half, patches_[i].pixel.y - half, options_.descent.stride_px, options_.descent.stride_px);
      map(cell & cv::Rect(0, 0, map.cols, map.rows)).setTo(best);
    }
    return map;
  }

  const Forest& forest_;
  const Modalities& image_;
  const Intrinsics& k_;
  const DetectorOptions& options_;
  const ObjectModel* model_;
  // What the verification renders: the mesh, or with DetectorOptions::verification.render_cell its coarse copy.
  const ObjectModel* render_mesh_ = nullptr;
  std::shared_ptr<const PoseSearchTable> search_table_;  // with DetectorOptions::search.pose_search
  const std::vector<Rigid3d>& candidate_turns_;  // model_from_model: DetectorOptions::turns.axis_turns, quarter_turns
  std::optional<CandidateVerifier> verifier_;  // with the verification
  bool verify_now_ = false;
  std::mt19937_64 rng_;
  RotationKernel rotation_kernel_;
  TranslationKernel translation_kernel_;
  // (patch, turn) pairs of the in-plane search are "virtual patches" v = turn x P + patch:
  // each reaches its own leaves, casts its own votes and gets its own Eq. 8 label.
  size_t virtualPatches() const { return patches_.size() * rotations_; }
  const TestPatch& patchOf(size_t v) const { return patches_[v % patches_.size()]; }
  int turnOf(size_t v) const { return static_cast<int>(v / patches_.size()); }

  std::vector<TestPatch> patches_;
  int rotations_ = 1;                       // DetectorOptions::descent.in_plane_search
  std::vector<Eigen::Quaternionf> turns_;   // [turn]: about the ray, by 360 / rotations_ each
  std::vector<int> leaves_;                // [virtual patch * trees + tree]
  VoteMaps maps_;                          // of the current round
  std::vector<cv::Mat> peak_scratch_;      // [turn]: mapPeaks' suppressed copy of that turn's vote map
  VoteCache cache_;                        // the frame's votes and the round's weights
  double verification_seconds_ = 0.0;      // of the current localise()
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

DetectionResult detect(const DetectorModel& model, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, ProgressSink* progress) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  if (model.forest == nullptr) throw std::invalid_argument("detection needs a forest");
  if (std::string e = model.mismatch(options); !e.empty())
    throw std::invalid_argument("the detector model was prepared for other options (" + e + "): prepare it again");
  if (image.depth_mm.empty()) throw std::invalid_argument("detection needs a depth image");
  Inference inference(model, image, intrinsics, options);
  inference.progress_ = progress;
  return inference.run();
}

DetectionResult detect(const Forest& forest, const Modalities& image, const Intrinsics& intrinsics,
                       const DetectorOptions& options, const ObjectModel* model, ProgressSink* progress) {
  // prepareDetectorModel validates the options (the overload below checks them again, for
  // callers that bring a model prepared earlier).
  // Non-owning: the caller keeps the forest and the mesh alive for the call.
  const DetectorModel prepared = prepareDetectorModel(std::shared_ptr<const Forest>(std::shared_ptr<const Forest>(), &forest),
                                                      model == nullptr ? nullptr : std::shared_ptr<const ObjectModel>(std::shared_ptr<const ObjectModel>(), model),
                                                      options);
  return detect(prepared, image, intrinsics, options, progress);
}

}  // namespace lchf::detector
