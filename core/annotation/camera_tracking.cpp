#include "annotation/camera_tracking.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "annotation/pose_graph.h"
#include "annotation/rigid_fit.h"

namespace lchf::annotation {
namespace {

std::string percent(double share) { return std::to_string(static_cast<int>(std::lround(100.0 * share))) + " %"; }

long gap(size_t a, size_t b) { return std::labs(static_cast<long>(a) - static_cast<long>(b)); }

// Where the failed frame may be, from the user's keypoints seen in tracked frames: with three
// or more a rigid fit; with fewer, the keypoints pin the translation and the rotation is not
// known, so the camera is turned about them in steps from the nearest tracked frame's rotation
// (a handheld camera turns mostly about its x and y axes) for the odometry to start from each.
struct KeypointGuesses {
  std::vector<Rigid3d> world_from_cam;
  bool fitted = false;  // world_from_cam[0] is a rigid fit of three or more keypoints
  std::vector<Eigen::Vector3d> in_cam, in_world;
};
KeypointGuesses keypointGuesses(int im_id, const std::vector<KeypointSighting>& keypoints,
                                const std::map<int, Eigen::Vector3d>& world_points, const Rigid3d& nearest) {
  KeypointGuesses g;
  for (const KeypointSighting& k : keypoints) {
    const auto it = world_points.find(k.keypoint_id);
    if (k.im_id == im_id && it != world_points.end()) g.in_cam.push_back(k.point_in_cam), g.in_world.push_back(it->second);
  }
  if (g.in_cam.empty()) return g;
  if (g.in_cam.size() >= 3) {
    RigidFitOptions fit;
    fit.use_ransac = false;
    const RigidFitResult r = fitRigid(g.in_cam, g.in_world, fit);
    if (r.ok()) {
      g.world_from_cam.push_back(r.target_from_source);
      g.fitted = true;
      return g;
    }
  }
  for (int yaw = -45; yaw <= 45; yaw += 15) {
    for (int pitch = -45; pitch <= 45; pitch += 15) {
      Rigid3d pose;
      pose.rotation = nearest.rotation * Eigen::AngleAxisd(yaw * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                      Eigen::AngleAxisd(pitch * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < g.in_cam.size(); ++k) t += g.in_world[k] - pose.rotation * g.in_cam[k];
      pose.translation = t / static_cast<double>(g.in_cam.size());
      g.world_from_cam.push_back(pose);
    }
  }
  return g;
}

// The farthest a keypoint lands from where the tracked frames put it, with the frame at `pose`.
double keypointResidual(const KeypointGuesses& g, const Rigid3d& world_from_cam) {
  double worst = 0.0;
  for (size_t k = 0; k < g.in_cam.size(); ++k) worst = std::max(worst, (world_from_cam * g.in_cam[k] - g.in_world[k]).norm());
  return worst;
}

// Point pairs between consecutive sightings (in image order) of each keypoint among the
// tracked frames.
std::vector<PointPairEdge> keypointPairs(const std::vector<KeypointSighting>& keypoints, const TrackingResult& result,
                                         double sigma_mm) {
  std::map<int, std::vector<const KeypointSighting*>> by_keypoint;
  for (const KeypointSighting& k : keypoints) {
    const auto it = result.frames.find(k.im_id);
    if (it != result.frames.end() && it->second.tracked) by_keypoint[k.keypoint_id].push_back(&k);
  }
  std::vector<PointPairEdge> pairs;
  for (auto& [id, sightings] : by_keypoint) {
    std::sort(sightings.begin(), sightings.end(), [](const auto* a, const auto* b) { return a->im_id < b->im_id; });
    for (size_t i = 1; i < sightings.size(); ++i) {
      pairs.push_back({sightings[i - 1]->im_id, sightings[i]->im_id, sightings[i - 1]->point_in_cam, sightings[i]->point_in_cam,
                       sigma_mm});
    }
  }
  return pairs;
}

}  // namespace

int TrackingResult::failed() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(), [](const auto& f) { return !f.second.tracked; }));
}

TrackingResult trackCameras(const std::vector<TrackingFrame>& frames, int reference_im_id,
                            const std::vector<KeypointSighting>& keypoints, const TrackingOptions& o,
                            ProgressSink* progress) {
  const auto ref_it = std::find_if(frames.begin(), frames.end(), [&](const TrackingFrame& f) { return f.im_id == reference_im_id; });
  if (ref_it == frames.end())
    throw std::invalid_argument("tracking: the reference frame " + std::to_string(reference_im_id) + " is not among the frames");
  const size_t n = frames.size(), ref = static_cast<size_t>(ref_it - frames.begin());
  long step = 0;
  const long steps = static_cast<long>(n) + 2;
  reportProgress(progress, "tracking cameras", step, steps);
  std::vector<AlignedFrame> aligned_frames;
  for (const TrackingFrame& f : frames) aligned_frames.push_back({f.colour, f.depth_mm, f.intrinsics});
  const RgbdAligner aligner(std::move(aligned_frames), o.alignment);
  reportProgress(progress, "tracking cameras", ++step, steps);

  TrackingResult result;
  std::vector<std::optional<Rigid3d>> world_from_cam(n);
  auto hasDepth = [&](size_t i, TrackedCamera* report) {
    if (aligner.depthShare(i) >= o.min_depth_share) return true;
    report->failure = "no depth (" + percent(aligner.depthShare(i)) + " of the pixels have one)";
    return false;
  };
  TrackedCamera& reference = result.frames[reference_im_id];
  if (!hasDepth(ref, &reference)) throw std::invalid_argument("tracking: the reference frame has " + reference.failure);
  reference.tracked = true, reference.agreement = 1.0, reference.residual_mm = 0.0;
  world_from_cam[ref] = Rigid3d();
  std::vector<PoseGraphEdge> edges;  // measured motions, for the pose graph

  // Steps 1 and 2, from the reference outwards: each frame against the nearest tracked frame on
  // its way, from no motion, the last step's motion and the ORB guess.
  for (int direction : {+1, -1}) {
    size_t last = ref;
    std::optional<Rigid3d> velocity;
    for (long i = static_cast<long>(ref) + direction; i >= 0 && i < static_cast<long>(n); i += direction) {
      const size_t s = static_cast<size_t>(i), d = last;
      TrackedCamera& report = result.frames[frames[s].im_id];
      reportProgress(progress, "tracking cameras", ++step, steps);
      if (!hasDepth(s, &report)) continue;
      std::vector<Rigid3d> guesses{Rigid3d()};
      if (velocity) guesses.push_back(*velocity);
      if (const std::optional<Rigid3d> g = aligner.featureGuess(s, d)) guesses.push_back(*g);
      const Alignment a = aligner.align(s, d, guesses);
      if (!a.ok) {
        report.failure = "the odometry found no alignment to frame " + std::to_string(frames[d].im_id);
        continue;
      }
      report.agreement = a.judgement.agreement, report.residual_mm = a.judgement.rmse_mm;
      if (a.judgement.agreement < o.min_agreement) {
        report.failure = "aligned to frame " + std::to_string(frames[d].im_id) + ", only " + percent(a.judgement.agreement) +
                         " of its depth agrees";
        continue;
      }
      report.tracked = true, report.aligned_to = frames[d].im_id;
      world_from_cam[s] = *world_from_cam[d] * a.dst_from_src;
      edges.push_back({frames[d].im_id, frames[s].im_id, a.dst_from_src, 1.0});
      velocity = a.dst_from_src;
      last = s;
    }
  }

  // Repairs from the user's keypoints, where they lie in the world seen from the tracked frames.
  std::map<int, size_t> index_of;
  for (size_t i = 0; i < n; ++i) index_of[frames[i].im_id] = i;
  std::map<int, Eigen::Vector3d> world_points;
  std::map<int, int> sightings;
  for (const KeypointSighting& k : keypoints) {
    const auto it = index_of.find(k.im_id);
    if (it == index_of.end() || !world_from_cam[it->second]) continue;
    Eigen::Vector3d& sum = world_points.try_emplace(k.keypoint_id, Eigen::Vector3d::Zero()).first->second;
    sum += *world_from_cam[it->second] * k.point_in_cam;
    ++sightings[k.keypoint_id];
  }
  for (auto& [id, sum] : world_points) sum /= static_cast<double>(sightings[id]);
  for (size_t i = 0; i < n && !world_points.empty(); ++i) {
    TrackedCamera& report = result.frames[frames[i].im_id];
    if (report.tracked || aligner.depthShare(i) < o.min_depth_share) continue;
    size_t nearest = ref;
    for (size_t j = 0; j < n; ++j) {
      if (world_from_cam[j] && gap(j, i) < gap(nearest, i)) nearest = j;
    }
    const KeypointGuesses guesses = keypointGuesses(frames[i].im_id, keypoints, world_points, *world_from_cam[nearest]);
    if (guesses.world_from_cam.empty()) continue;
    // The odometry from every guess; the result that agrees best and keeps the keypoints where
    // the tracked frames saw them (else it found another surface to lie on).
    std::vector<Alignment> tried(guesses.world_from_cam.size());
    tbb::parallel_for(size_t(0), tried.size(), [&](size_t g) {
      tried[g] = aligner.align(i, nearest, {world_from_cam[nearest]->inverse() * guesses.world_from_cam[g]});
    });
    const Alignment* best = nullptr;
    for (const Alignment& a : tried) {
      if (!a.ok || a.judgement.agreement < o.min_agreement) continue;
      if (keypointResidual(guesses, *world_from_cam[nearest] * a.dst_from_src) > o.keypoint_tolerance_mm) continue;
      if (best == nullptr || a.judgement.agreement > best->judgement.agreement) best = &a;
    }
    if (best != nullptr) {
      world_from_cam[i] = *world_from_cam[nearest] * best->dst_from_src;
      edges.push_back({frames[nearest].im_id, frames[i].im_id, best->dst_from_src, 1.0});
    } else if (guesses.fitted) {
      world_from_cam[i] = guesses.world_from_cam[0];  // three clicked keypoints: a registration of its own
    } else {
      report.failure += "; the keypoints clicked here did not repair it (click more, or one nearer the middle)";
      continue;
    }
    report.tracked = true, report.from_keypoints = true, report.aligned_to = frames[nearest].im_id, report.failure.clear();
  }

  // Step 3: the loop constraints. Each tracked frame aligned again to the tracked frames that
  // still overlap it (the next few in the recording, and frames further on seen from near the
  // same place), from the chained poses; then everything solved together in a pose graph.
  std::vector<size_t> tracked;
  for (size_t i = 0; i < n; ++i) {
    if (world_from_cam[i]) tracked.push_back(i);
  }
  std::vector<std::pair<size_t, size_t>> pairs;  // (source, destination)
  for (size_t a = 0; a < tracked.size(); ++a) {
    int loops = 0;
    for (size_t b = a + 2; b < tracked.size(); ++b) {
      const Rigid3d j_from_i = world_from_cam[tracked[b]]->inverse() * *world_from_cam[tracked[a]];
      const bool near_in_order = b - a <= static_cast<size_t>(o.neighbour_span);
      const bool seen_alike = Eigen::AngleAxisd(j_from_i.rotation).angle() < o.loop_max_deg * M_PI / 180.0 &&
                              j_from_i.translation.norm() < o.loop_max_mm;
      if (!near_in_order && (!seen_alike || loops >= o.max_loops_per_frame)) continue;
      pairs.emplace_back(tracked[a], tracked[b]);
      if (!near_in_order) ++loops;
    }
  }
  const size_t chain_edges = edges.size();
  std::vector<Alignment> loop_alignments(pairs.size());
  tbb::parallel_for(size_t(0), pairs.size(), [&](size_t p) {
    const auto [i, j] = pairs[p];
    loop_alignments[p] = aligner.align(i, j, {world_from_cam[j]->inverse() * *world_from_cam[i]});
  });
  for (size_t p = 0; p < pairs.size(); ++p) {
    const Alignment& a = loop_alignments[p];
    const auto [i, j] = pairs[p];
    // A loop edge corrects the chain; one that moves far from it found another surface to lie on.
    const Rigid3d correction = (world_from_cam[j]->inverse() * *world_from_cam[i]).inverse() * a.dst_from_src;
    const bool near_chain = correction.translation.norm() < o.loop_max_correction_mm &&
                            Eigen::AngleAxisd(correction.rotation).angle() < o.loop_max_correction_deg * M_PI / 180.0;
    if (a.ok && near_chain && a.judgement.agreement >= o.min_loop_agreement)
      edges.push_back({frames[pairs[p].second].im_id, frames[pairs[p].first].im_id, a.dst_from_src, 1.0});
  }
  // The user's keypoints join the solve: each seen in two or more tracked frames links its
  // consecutive sightings as point pairs, jointly with the odometry (what the depth alone
  // cannot hold, a camera sliding along a flat table, they do).
  const std::vector<PointPairEdge> point_pairs = keypointPairs(keypoints, result, o.keypoint_sigma_mm);
  if (o.pose_graph) {
    std::map<int, Rigid3d> initial;
    for (size_t i : tracked) initial[frames[i].im_id] = *world_from_cam[i];
    // Solved, then solved again without the loop edges the others contradict (a loop edge over
    // a wide baseline can settle a centimetre off and still agree on most of its depth; the
    // Huber weight alone left cameras 2 mm off for it): the chain's edges are always kept, they
    // hold every frame to the graph.
    PoseGraphResult solved = optimisePoseGraph(initial, edges, reference_im_id, {}, point_pairs);
    for (int round = 0; round < 3; ++round) {
      std::vector<PoseGraphEdge> kept(edges.begin(), edges.begin() + static_cast<long>(chain_edges));
      for (size_t e = chain_edges; e < edges.size(); ++e) {
        if (solved.edge_error.at({edges[e].from, edges[e].to}) <= o.loop_rejection) kept.push_back(edges[e]);
      }
      if (kept.size() == edges.size()) break;
      edges = std::move(kept);
      solved = optimisePoseGraph(initial, edges, reference_im_id, {}, point_pairs);
    }
    for (size_t i : tracked) world_from_cam[i] = solved.world_from_cam.at(frames[i].im_id);
  }
  // Then every tracked frame against all the others on the depth alone, the reference fixed.
  if (o.refine) {
    std::vector<RegisteredDepth> depths;
    for (size_t i : tracked) depths.push_back({frames[i].im_id, frames[i].depth_mm, frames[i].intrinsics, *world_from_cam[i]});
    const RegistrationIcpResult refined = refineRegistrationWithIcp(depths, reference_im_id, o.refinement);
    for (size_t i : tracked) world_from_cam[i] = refined.world_from_cam.at(frames[i].im_id);
  }
  reportProgress(progress, "tracking cameras", ++step, steps);

  for (size_t i : tracked) {
    result.world_from_cam[frames[i].im_id] = *world_from_cam[i];
    TrackedCamera& report = result.frames[frames[i].im_id];
    if (report.aligned_to < 0) continue;
    const size_t d = index_of.at(report.aligned_to);
    const Judgement j = aligner.judge(i, d, world_from_cam[d]->inverse() * *world_from_cam[i]);
    report.agreement = j.agreement, report.residual_mm = j.rmse_mm;
  }
  return result;
}

}  // namespace lchf::annotation
