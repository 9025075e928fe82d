#include "lchf/candidate_verification.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "lchf/verification.h"
#include "render/rasterizer.h"

namespace lchf::detector::detail {
namespace {

// Runs `render_and_score` with this thread's render buffer, kept across calls and detections:
// renderInto clears only what the last render drew, where a fresh 640 x 480 buffer per call
// cost its page faults and a whole clear each time (several buffers per verification call,
// dozens per detection). Isolated (tbb::this_task_arena::isolate): the scoring calls OpenCV and
// computeModalities, which run parallel work of their own, and a thread waiting there must not
// take another candidate of the same loop, whose render would overwrite this one's buffer.
template <class RenderAndScore>
auto withRenderBuffer(RenderAndScore&& render_and_score) {
  return tbb::this_task_arena::isolate([&] {
    thread_local RenderResult buffer;
    return render_and_score(&buffer);
  });
}

}  // namespace

CandidateVerifier::CandidateVerifier(const ObjectModel& render_mesh, const Modalities& image, const Intrinsics& k,
                                     const ModalityOptions& modalities, double tolerance_mm,
                                     const Eigen::Vector3f& centre_in_model)
    : mesh_(render_mesh), image_(image), k_(k), modalities_(modalities), tolerance_mm_(tolerance_mm),
      centre_in_model_(centre_in_model) {}

Rigid3d poseAtCentre(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre, const Eigen::Vector3f& centre_in_model) {
  const Eigen::Matrix3d r = rotation.toRotationMatrix().cast<double>();
  return Rigid3d(r, centre - r * centre_in_model.cast<double>());
}

Rigid3d CandidateVerifier::poseOf(const Eigen::Quaternionf& rotation, const Eigen::Vector3d& centre) const {
  return poseAtCentre(rotation, centre, centre_in_model_);
}

void mergeNearPeaks(double radius, const std::vector<PeakCandidates*>& peaks) {
  if (!(radius > 0.0)) return;
  for (size_t b = 0; b < peaks.size(); ++b) {
    PeakCandidates& weaker = *peaks[b];
    if (!weaker.found) continue;
    for (size_t a = 0; a < b; ++a) {
      PeakCandidates& stronger = *peaks[a];
      if (!stronger.found || (stronger.centre - weaker.centre).norm() >= radius) continue;
      stronger.candidates.insert(stronger.candidates.end(), weaker.candidates.begin(), weaker.candidates.end());
      weaker.candidates.clear();
      weaker.found = false;
      break;
    }
  }
}

void CandidateVerifier::addSearchedPoses(const PoseSearchTable& table, const PoseSearchOptions& search, double reuse_within,
                                         const std::vector<PeakCandidates*>& peaks) {
  if (!search_image_) search_image_.emplace(image_);
  // Each peak centre searched once per detection: explaining away finds the first pass's
  // invalid peaks again.
  std::vector<PeakCandidates*> to_search;
  std::map<CentreKey, size_t> in_batch;
  // And a peak near one searched in an earlier call (explaining away's next pass) takes that
  // search's poses: they were refined from a 3 x 3 x 3 grid of centres around a point this close.
  const double reuse = reuse_within * table.diameter_mm;
  for (PeakCandidates* p : peaks) {
    const CentreKey key = centreKey(p->centre);
    if (p->found && !memo_.searched.count(key) && reuse > 0.0) {
      for (const auto& [centre, earlier] : searched_centres_) {
        if ((centre - p->centre).norm() >= reuse) continue;
        memo_.searched[key] = memo_.searched.at(earlier);
        break;
      }
    }
    if (p->found && !memo_.searched.count(key) && in_batch.emplace(key, to_search.size()).second) to_search.push_back(p);
  }
  work_.pose_searches += static_cast<long>(to_search.size());
  std::vector<std::vector<SearchedPose>> found(to_search.size());
  tbb::parallel_for(size_t(0), to_search.size(), [&](size_t i) {
    found[i] = searchPoses(table, to_search[i]->centre, *search_image_, k_, search);
  });
  for (size_t i = 0; i < to_search.size(); ++i) {
    memo_.searched[centreKey(to_search[i]->centre)] = std::move(found[i]);
    searched_centres_.emplace_back(to_search[i]->centre, centreKey(to_search[i]->centre));
  }
  for (PeakCandidates* p : peaks) {
    if (!p->found) continue;
    for (const SearchedPose& s : memo_.searched.at(centreKey(p->centre)))
      p->candidates.push_back({s.cam_from_model_rotation, s.centre_in_cam, true});
  }
}

void CandidateVerifier::screenVoteCandidates(const PoseSearchTable& table, size_t keep, const std::vector<PeakCandidates*>& peaks) {
  if (keep == 0) return;
  if (!search_image_) search_image_.emplace(image_);
  // The fine tolerance of the search's refinement, on a third of the view's points (its coarse
  // scales'): these candidates sit at a mean-shift centre, not on a search grid.
  const auto tolerance = static_cast<float>(PoseSearchOptions{}.fine_tolerance_mm);
  tbb::parallel_for(size_t(0), peaks.size(), [&](size_t n) {
    PeakCandidates& p = *peaks[n];
    if (!p.found || p.candidates.size() <= keep) return;
    std::vector<std::pair<double, size_t>> order;
    for (size_t c = p.agreement.size(); c < p.candidates.size(); ++c) {
      const PeakCandidates::Candidate& candidate = p.candidates[c];
      if (candidate.searched) continue;
      // The table's points are relative to the bounding-box centre, the candidate's centre is the forest's.
      const Eigen::Matrix3f r = candidate.rotation.toRotationMatrix();
      const Eigen::Vector3f centre = candidate.centre.cast<float>() + r * (table.centre_in_model - centre_in_model_);
      const int v = nearestView(table, r, centre);
      const PoseSearchTable::View& view = table.views[v];
      const double score = poseAgreement(view, view.points.size() / 3, r * view.cam_from_model.transpose(), centre,
                                         *search_image_, k_, tolerance);
      order.emplace_back(score, c);
    }
    if (order.size() <= keep) return;
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<char> drop(p.candidates.size(), 0);
    for (size_t i = keep; i < order.size(); ++i) drop[order[i].second] = 1;
    std::vector<PeakCandidates::Candidate> kept;
    for (size_t c = 0; c < p.candidates.size(); ++c)
      if (!drop[c]) kept.push_back(p.candidates[c]);
    p.candidates = std::move(kept);
  });
}

void CandidateVerifier::verify(const std::vector<PeakCandidates*>& peaks) {
  std::vector<std::pair<size_t, size_t>> jobs;  // (peak, candidate)
  std::vector<size_t> first_new(peaks.size());
  for (size_t n = 0; n < peaks.size(); ++n) {
    PeakCandidates& p = *peaks[n];
    first_new[n] = p.agreement.size();
    p.agreement.resize(p.candidates.size(), -1.0);
    p.explained.resize(p.candidates.size(), 0);
    p.depth_fraction.resize(p.candidates.size(), 0.0);
    for (size_t c = first_new[n]; c < p.candidates.size(); ++c) jobs.emplace_back(n, c);
  }
  // The poses met before in this detection are not rendered again.
  std::vector<PoseKey> keys(jobs.size());
  std::vector<VerifiedPose> known(jobs.size());
  std::vector<char> is_known(jobs.size(), 0);
  for (size_t j = 0; j < jobs.size(); ++j) {
    const PeakCandidates::Candidate& c = peaks[jobs[j].first]->candidates[jobs[j].second];
    keys[j] = poseKey(c.rotation, c.centre);
    if (auto it = memo_.verified.find(keys[j]); it != memo_.verified.end()) known[j] = it->second, is_known[j] = 1;
  }
  work_.depth_renders += static_cast<long>(std::count(is_known.begin(), is_known.end(), 0));
  std::vector<std::vector<size_t>> jobs_of(peaks.size());
  for (size_t j = 0; j < jobs.size(); ++j) jobs_of[jobs[j].first].push_back(j);
  std::vector<char> scored_now(jobs.size(), 0);  // the whole score rendered in this call
  // Peak by peak (peaks in parallel, and a peak's renders too), so that a peak's depth renders
  // can be kept until its scoring: the few candidates scored are shaded from their kept
  // surface instead of being rasterised a second time (a third of the renders were these
  // repeats). At most the peaks in progress hold their renders.
  tbb::parallel_for(size_t(0), peaks.size(), [&](size_t n) {
    PeakCandidates& p = *peaks[n];
    const std::vector<size_t>& mine = jobs_of[n];
    if (mine.empty()) return;
    std::vector<KeptSurface> kept(mine.size());
    std::vector<double> bound(mine.size());
    tbb::parallel_for(size_t(0), mine.size(), [&](size_t i) {
      const size_t j = mine[i];
      const PeakCandidates::Candidate& c = p.candidates[jobs[j].second];
      if (!is_known[j]) {
        known[j].depth = withRenderBuffer([&](RenderResult* buffer) {
          renderKeepingSurface(k_, {{&mesh_, poseOf(c.rotation, c.centre)}}, RenderOptions{}, buffer, &kept[i]);
          return depthAgreementOf(*buffer, image_.depth_mm, tolerance_mm_);
        });
      }
      bound[i] = known[j].depth.fraction * std::sqrt(static_cast<double>(known[j].depth.explained));
      p.explained[jobs[j].second] = known[j].depth.explained;
      p.depth_fraction[jobs[j].second] = known[j].depth.fraction;
    });
    double best = -1.0;
    for (size_t c = 0; c < first_new[n]; ++c) best = std::max(best, p.agreement[c] * std::sqrt(static_cast<double>(p.explained[c])));
    std::vector<std::pair<double, size_t>> order;  // (bound, the job's place in `mine`)
    for (size_t i = 0; i < mine.size(); ++i) order.emplace_back(bound[i], i);
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [upper, place] : order) {
      if (upper < best) break;  // neither this nor any later one can be chosen
      const size_t i = place;  // (a structured binding cannot be captured before C++20 clang 16)
      const size_t j = mine[i];
      const size_t c = jobs[j].second;
      VerifiedPose& v = known[j];  // this job's own slot: no other thread writes it
      if (v.score < 0.0) {
        const PeakCandidates::Candidate& candidate = p.candidates[c];
        const Rigid3d pose = poseOf(candidate.rotation, candidate.centre);
        v.score = withRenderBuffer([&](RenderResult* buffer) {
          if (is_known[j]) {  // its depth came from the memo: no render kept
            return verificationScore(mesh_, pose, image_, k_, modalities_, tolerance_mm_, buffer, &v.score_explained);
          }
          shadeKeptSurface(k_, {{&mesh_, pose}}, verificationRenderOptions(), kept[i], buffer);
          return verificationScoreOf(*buffer, image_, k_, modalities_, tolerance_mm_, &v.score_explained);
        });
        scored_now[j] = 1;
      }
      p.agreement[c] = v.score;
      best = std::max(best, v.score * std::sqrt(static_cast<double>(v.score_explained)));
    }
  });
  work_.scored_renders += static_cast<long>(std::count(scored_now.begin(), scored_now.end(), 1));
  for (size_t j = 0; j < jobs.size(); ++j) {
    VerifiedPose& slot = memo_.verified[keys[j]];
    if (slot.score < 0.0) slot = known[j];
  }
}

void CandidateVerifier::addTurnsOfChosen(const std::vector<Rigid3d>& turns, const std::vector<PeakCandidates*>& peaks,
                                         double min_depth_agreement) const {
  for (PeakCandidates* p : peaks) {
    if (!p->found) continue;
    const auto& depth = p->depth_fraction;
    if (depth.empty() || *std::max_element(depth.begin(), depth.end()) < min_depth_agreement) continue;
    const PeakCandidates::Candidate base = p->candidates[chosen(*p)];
    const Rigid3d cam_from_model = poseOf(base.rotation, base.centre);
    for (const Rigid3d& turn : turns) {
      const Rigid3d turned = cam_from_model * turn;
      const Eigen::Vector3d centre = turned * centre_in_model_.cast<double>();
      // Marked as searched: the verification, not the votes, judged this rotation.
      p->candidates.push_back({Eigen::Quaternionf(turned.rotation.cast<float>()).normalized(), centre, true});
    }
  }
}

size_t CandidateVerifier::chosen(const PeakCandidates& p) {
  size_t chosen = 0;
  double best = -1.0;
  for (size_t c = 0; c < p.candidates.size(); ++c) {
    const double choice = p.agreement[c] * std::sqrt(static_cast<double>(p.explained[c]));
    if (choice > best) best = choice, chosen = c;
  }
  return chosen;
}

void CandidateVerifier::scoreSilhouettes(double min_contrast, std::vector<Hypothesis>* hypotheses) const {
  tbb::parallel_for(size_t(0), hypotheses->size(), [&](size_t n) {
    Hypothesis& h = (*hypotheses)[n];
    const SilhouetteEvidence e = withRenderBuffer([&](RenderResult* buffer) {
      return silhouetteEvidence(mesh_, h.cam_from_model, image_.depth_mm, k_, tolerance_mm_, buffer);
    });
    h.silhouette_contrast = e.contrast;
    h.explained_share = e.explained;
    const double contrast = e.contrast >= 0.0 ? e.contrast : min_contrast;
    h.score *= contrast * e.explained;
    if (contrast < min_contrast) h.valid = false;
  });
}

}  // namespace lchf::detector::detail
