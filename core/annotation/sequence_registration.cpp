#include "annotation/sequence_registration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

namespace lchf::annotation {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d expRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

struct Edge {
  int a = 0, b = 0;  // frames
  Rigid3d a_from_b;
  int inliers = 0;
  double rmse_mm = 0.0;
};

// The state shared by the steps: sightings indexed by frame and keypoint, current poses, inlier
// flags and world keypoints.
class Solver {
 public:
  Solver(const std::vector<KeypointSighting>& sightings, const std::map<int, Intrinsics>& intrinsics, int reference,
         const RegistrationOptions& options)
      : s_(sightings), k_(intrinsics), reference_(reference), o_(options), inlier_(sightings.size(), true) {
    for (size_t i = 0; i < s_.size(); ++i) {
      by_frame_[s_[i].im_id][s_[i].keypoint_id] = i;
      by_keypoint_[s_[i].keypoint_id][s_[i].im_id] = i;
    }
  }

  void initialise() {
    std::vector<Edge> edges;
    for (auto a = by_frame_.begin(); a != by_frame_.end(); ++a) {
      for (auto b = std::next(a); b != by_frame_.end(); ++b) {
        std::vector<Eigen::Vector3d> in_a, in_b;
        for (const auto& [kp, index] : a->second) {
          const auto it = b->second.find(kp);
          if (it == b->second.end()) continue;
          in_a.push_back(s_[index].point_in_cam);
          in_b.push_back(s_[it->second].point_in_cam);
        }
        if (in_a.size() < 3) continue;
        const RigidFitResult fit = fitRigid(in_b, in_a, o_.pairwise);
        if (fit.ok()) edges.push_back({a->first, b->first, fit.target_from_source, static_cast<int>(fit.inliers.size()), fit.rmse_mm});
      }
    }
    world_from_cam_[reference_] = Rigid3d();
    // Prim's algorithm on the strongest pairs (most inliers, then lowest residual); frames no
    // pair reaches are tried against the keypoints of all registered frames together.
    while (true) {
      const Edge* best = nullptr;
      bool best_forward = true;
      for (const Edge& e : edges) {
        const bool has_a = world_from_cam_.count(e.a) > 0, has_b = world_from_cam_.count(e.b) > 0;
        if (has_a == has_b) continue;
        if (best == nullptr || e.inliers > best->inliers || (e.inliers == best->inliers && e.rmse_mm < best->rmse_mm)) {
          best = &e;
          best_forward = has_a;
        }
      }
      if (best != nullptr) {
        if (best_forward) {
          world_from_cam_[best->b] = world_from_cam_[best->a] * best->a_from_b;
        } else {
          world_from_cam_[best->a] = world_from_cam_[best->b] * best->a_from_b.inverse();
        }
        continue;
      }
      if (!resectOne()) break;
    }
  }

  // Generalised Procrustes alternation, with outlier sightings dropped one per keypoint and round.
  void procrustes() {
    for (size_t i = 0; i < s_.size(); ++i) inlier_[i] = world_from_cam_.count(s_[i].im_id) > 0;
    for (int round = 0; round < 50; ++round) {
      for (int it = 0; it < o_.procrustes_iterations; ++it) {
        updateWorldPoints();
        double change = 0.0;
        for (auto& [im_id, pose] : world_from_cam_) {
          if (im_id == reference_) continue;
          std::vector<Eigen::Vector3d> cam, world;
          for (const auto& [kp, index] : by_frame_[im_id]) {
            if (!inlier_[index] || !isShared(kp)) continue;
            cam.push_back(s_[index].point_in_cam);
            world.push_back(world_points_[kp]);
          }
          if (cam.size() < 3 || !degeneracyOf(cam, o_.pairwise.min_spread_mm).empty()) continue;
          const Rigid3d next = leastSquaresRigid(cam, world);
          change = std::max(change, (next.translation - pose.translation).norm() +
                                        100.0 * (next.rotation - pose.rotation).norm());
          pose = next;
        }
        if (change < 1e-7) break;
      }
      updateWorldPoints();
      bool dropped = false;
      for (const auto& [kp, frames] : by_keypoint_) {
        size_t worst = 0;
        double worst_error = o_.outlier_threshold_mm;
        for (const auto& [im_id, index] : frames) {
          if (!inlier_[index]) continue;
          const double e = (world_from_cam_[im_id] * s_[index].point_in_cam - world_points_[kp]).norm();
          if (e > worst_error) {
            worst_error = e;
            worst = index;
          }
        }
        if (worst_error > o_.outlier_threshold_mm) {
          inlier_[worst] = false;
          dropped = true;
        }
      }
      if (!dropped) break;
    }
  }

  // Levenberg-Marquardt over the poses of all registered frames but the reference (it fixes the
  // gauge) and the world keypoints seen in two or more of them. Hand-written because Ceres is
  // not available on the target platform, and the problem is small (tens of frames, a few
  // hundred keypoints: a few hundred unknowns), so dense normal equations solved by LDLT are
  // fast and simple. Poses are updated on the left: R <- exp(w) R, t <- exp(w) t + v.
  void bundleAdjust() {
    updateWorldPoints();
    std::map<int, int> pose_index, point_index;
    for (const auto& [im_id, pose] : world_from_cam_) {
      if (im_id != reference_) pose_index.emplace(im_id, static_cast<int>(pose_index.size()));
    }
    for (const auto& [kp, point] : world_points_) {
      if (isShared(kp)) point_index.emplace(kp, static_cast<int>(point_index.size()));
    }
    const long n = 6 * static_cast<long>(pose_index.size()) + 3 * static_cast<long>(point_index.size());
    if (n == 0) return;
    std::map<int, Rigid3d> cam_from_world;
    for (const auto& [im_id, pose] : world_from_cam_) cam_from_world[im_id] = pose.inverse();
    std::map<int, Eigen::Vector3d> points = world_points_;

    struct Term {
      size_t sighting;
      int pose = -1, point = -1;
    };
    std::vector<double> depth_sigma(s_.size());
    for (size_t i = 0; i < s_.size(); ++i) {
      depth_sigma[i] = std::max(1e-3, std::hypot(o_.depth_sigma_mm, o_.plane_rmse_weight * s_[i].plane_rmse_mm));
    }
    std::vector<Term> terms;
    for (size_t i = 0; i < s_.size(); ++i) {
      if (!inlier_[i] || !point_index.count(s_[i].keypoint_id)) continue;
      const auto p = pose_index.find(s_[i].im_id);
      terms.push_back({i, p == pose_index.end() ? -1 : p->second, point_index[s_[i].keypoint_id]});
    }
    auto residual = [&](const Term& term, const std::map<int, Rigid3d>& cfw, const std::map<int, Eigen::Vector3d>& pts,
                        Eigen::Matrix3d* d_cam, Eigen::Vector3d* cam_point) {
      const KeypointSighting& s = s_[term.sighting];
      const Intrinsics& k = k_.at(s.im_id);
      const Eigen::Vector3d xc = cfw.at(s.im_id) * pts.at(s.keypoint_id);
      if (cam_point != nullptr) *cam_point = xc;
      const double z = std::max(xc.z(), 1e-3);
      const Eigen::Vector2d projected(k.fx * xc.x() / z + k.cx, k.fy * xc.y() / z + k.cy);
      // Depth term: predicted z against the measured surface's depth where X projects.
      const double surface_z = s.point_in_cam.z() + s.depth_gradient.dot(projected - s.pixel);
      if (d_cam != nullptr) {
        Eigen::Matrix<double, 2, 3> d_pixel;
        d_pixel << k.fx / z, 0, -k.fx * xc.x() / (z * z), 0, k.fy / z, -k.fy * xc.y() / (z * z);
        d_cam->topRows<2>() = d_pixel / o_.pixel_sigma_px;
        d_cam->row(2) = (Eigen::RowVector3d(0, 0, 1) - s.depth_gradient.transpose() * d_pixel) / depth_sigma[term.sighting];
      }
      return Eigen::Vector3d((projected.x() - s.pixel.x()) / o_.pixel_sigma_px,
                             (projected.y() - s.pixel.y()) / o_.pixel_sigma_px, (xc.z() - surface_z) / depth_sigma[term.sighting]);
    };
    auto totalCost = [&](const std::map<int, Rigid3d>& cfw, const std::map<int, Eigen::Vector3d>& pts) {
      double cost = 0.0;
      for (const Term& t : terms) cost += residual(t, cfw, pts, nullptr, nullptr).squaredNorm();
      return cost;
    };
    double cost = totalCost(cam_from_world, points);
    double lambda = 1e-4;
    for (int it = 0; it < o_.bundle_iterations; ++it) {
      Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (const Term& t : terms) {
        Eigen::Matrix3d d_cam;
        Eigen::Vector3d xc;
        const Eigen::Vector3d r = residual(t, cam_from_world, points, &d_cam, &xc);
        Eigen::Matrix<double, 3, 9> j = Eigen::Matrix<double, 3, 9>::Zero();
        if (t.pose >= 0) {
          j.block<3, 3>(0, 0) = -d_cam * skew(xc);
          j.block<3, 3>(0, 3) = d_cam;
        }
        j.block<3, 3>(0, 6) = d_cam * cam_from_world.at(s_[t.sighting].im_id).rotation;
        const long pose_at = 6L * t.pose, point_at = 6L * static_cast<long>(pose_index.size()) + 3L * t.point;
        const Eigen::Matrix<double, 9, 9> jtj = j.transpose() * j;
        const Eigen::Matrix<double, 9, 1> jtr = j.transpose() * r;
        h.block<3, 3>(point_at, point_at) += jtj.block<3, 3>(6, 6);
        g.segment<3>(point_at) += jtr.segment<3>(6);
        if (t.pose >= 0) {
          h.block<6, 6>(pose_at, pose_at) += jtj.block<6, 6>(0, 0);
          h.block<6, 3>(pose_at, point_at) += jtj.block<6, 3>(0, 6);
          h.block<3, 6>(point_at, pose_at) += jtj.block<3, 6>(6, 0);
          g.segment<6>(pose_at) += jtr.segment<6>(0);
        }
      }
      bool improved = false;
      for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
        Eigen::MatrixXd damped = h;
        damped.diagonal() += lambda * (h.diagonal().array() + 1e-9).matrix();
        const Eigen::VectorXd delta = damped.ldlt().solve(-g);
        if (!delta.allFinite()) {
          lambda *= 10.0;
          continue;
        }
        std::map<int, Rigid3d> next_cfw = cam_from_world;
        std::map<int, Eigen::Vector3d> next_points = points;
        for (const auto& [im_id, index] : pose_index) {
          const Eigen::Matrix3d dr = expRotation(delta.segment<3>(6L * index));
          Rigid3d& p = next_cfw[im_id];
          p = Rigid3d(nearestRotation(dr * p.rotation), dr * p.translation + delta.segment<3>(6L * index + 3));
        }
        for (const auto& [kp, index] : point_index) {
          next_points[kp] += delta.segment<3>(6L * static_cast<long>(pose_index.size()) + 3L * index);
        }
        const double next_cost = totalCost(next_cfw, next_points);
        if (next_cost < cost) {
          const double gain = cost - next_cost;
          cam_from_world = std::move(next_cfw);
          points = std::move(next_points);
          cost = next_cost;
          lambda = std::max(lambda / 10.0, 1e-12);
          improved = true;
          if (gain < 1e-10 * (1.0 + cost)) it = o_.bundle_iterations;  // converged
        } else {
          lambda *= 10.0;
        }
      }
      if (!improved) break;
    }
    for (const auto& [im_id, index] : pose_index) world_from_cam_[im_id] = cam_from_world[im_id].inverse();
    for (const auto& [kp, index] : point_index) world_points_[kp] = points[kp];
  }

  RegistrationResult report() const {
    RegistrationResult result;
    result.world_from_cam = world_from_cam_;
    std::map<int, std::vector<double>> frame_mm, frame_px, kp_mm, kp_px;
    for (size_t i = 0; i < s_.size(); ++i) {
      const KeypointSighting& s = s_[i];
      const auto pose = world_from_cam_.find(s.im_id);
      const auto point = world_points_.find(s.keypoint_id);
      if (pose == world_from_cam_.end() || point == world_points_.end()) continue;
      SightingResidual r;
      r.keypoint_id = s.keypoint_id;
      r.im_id = s.im_id;
      r.residual_mm = (pose->second * s.point_in_cam - point->second).norm();
      const Eigen::Vector3d xc = pose->second.inverse() * point->second;
      r.residual_px = xc.z() > 0 ? (k_.at(s.im_id).project(xc) - s.pixel).norm() : 1e9;
      r.inlier = inlier_[i];
      result.sightings.push_back(r);
      if (!r.inlier || !isShared(s.keypoint_id)) continue;
      frame_mm[s.im_id].push_back(r.residual_mm);
      frame_px[s.im_id].push_back(r.residual_px);
      kp_mm[s.keypoint_id].push_back(r.residual_mm);
      kp_px[s.keypoint_id].push_back(r.residual_px);
    }
    auto rms = [](const std::vector<double>& v) {
      double sum = 0.0;
      for (double x : v) sum += x * x;
      return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
    };
    for (const auto& [im_id, k] : k_) {
      FrameReport f;
      f.im_id = im_id;
      f.registered = world_from_cam_.count(im_id) > 0;
      const auto frame = by_frame_.find(im_id);
      f.keypoints = frame == by_frame_.end() ? 0 : static_cast<int>(frame->second.size());
      std::vector<Eigen::Vector3d> shared_points;
      if (frame != by_frame_.end() && f.registered) {
        for (const auto& [kp, index] : frame->second) {
          f.inliers += inlier_[index];
          if (inlier_[index] && isShared(kp)) shared_points.push_back(s_[index].point_in_cam);
        }
      }
      f.shared = static_cast<int>(shared_points.size());
      if (frame_mm.count(im_id)) {
        f.rmse_mm = rms(frame_mm.at(im_id));
        f.rmse_px = rms(frame_px.at(im_id));
      }
      if (!f.registered) {
        f.warnings.push_back(f.keypoints == 0 ? "not registered: no keypoints"
                                              : "not registered: fewer than 3 consistent keypoints shared with registered frames");
      } else if (im_id != reference_ || world_from_cam_.size() > 1) {
        if (f.shared < o_.min_shared_keypoints) {
          f.warnings.push_back("only " + std::to_string(f.shared) + " keypoints shared with other registered frames");
        } else if (!degeneracyOf(shared_points, o_.min_spread_mm).empty()) {
          f.warnings.push_back("shared keypoints are nearly collinear or close together (" +
                               degeneracyOf(shared_points, o_.min_spread_mm) + ")");
        }
        if (f.rmse_mm > o_.max_frame_rmse_mm) {
          f.warnings.push_back("high residual: " + std::to_string(f.rmse_mm) + " mm rms");
        }
        if (f.rmse_px > o_.max_frame_rmse_px) {
          f.warnings.push_back("high reprojection error: " + std::to_string(f.rmse_px) + " px rms");
        }
        if (f.inliers < f.keypoints) {
          f.warnings.push_back(std::to_string(f.keypoints - f.inliers) + " keypoints rejected as outliers");
        }
      }
      result.frames[im_id] = f;
    }
    for (const auto& [kp, frames] : by_keypoint_) {
      KeypointReport r;
      r.keypoint_id = kp;
      r.frames = static_cast<int>(frames.size());
      for (const auto& [im_id, index] : frames) r.inliers += inlier_[index] && world_from_cam_.count(im_id);
      if (kp_mm.count(kp)) {
        r.rmse_mm = rms(kp_mm.at(kp));
        r.rmse_px = rms(kp_px.at(kp));
      }
      if (const auto p = world_points_.find(kp); p != world_points_.end()) r.point_in_world = p->second;
      result.keypoints[kp] = r;
    }
    return result;
  }

 private:
  // A keypoint constrains poses only when two or more registered frames see it as an inlier.
  bool isShared(int kp) const {
    const auto c = inlier_count_.find(kp);
    return c != inlier_count_.end() && c->second >= 2;
  }

  void updateWorldPoints() {
    world_points_.clear();
    inlier_count_.clear();
    for (const auto& [kp, frames] : by_keypoint_) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (const auto& [im_id, index] : frames) {
        const auto pose = world_from_cam_.find(im_id);
        if (pose == world_from_cam_.end() || !inlier_[index]) continue;
        sum += pose->second * s_[index].point_in_cam;
        ++count;
      }
      if (count > 0) world_points_[kp] = sum / count;
      inlier_count_[kp] = count;
    }
  }

  // Registers the unregistered frame sharing the most keypoints with the registered ones by a
  // RANSAC fit to their world positions. False when no frame can be registered that way.
  bool resectOne() {
    for (size_t i = 0; i < s_.size(); ++i) inlier_[i] = true;
    updateWorldPoints();
    int best_frame = -1;
    RigidFitResult best_fit;
    for (const auto& [im_id, keypoints] : by_frame_) {
      if (world_from_cam_.count(im_id)) continue;
      std::vector<Eigen::Vector3d> cam, world;
      for (const auto& [kp, index] : keypoints) {
        const auto w = world_points_.find(kp);
        if (w == world_points_.end()) continue;
        cam.push_back(s_[index].point_in_cam);
        world.push_back(w->second);
      }
      if (cam.size() < 3) continue;
      RigidFitResult fit = fitRigid(cam, world, o_.pairwise);
      if (fit.ok() && fit.inliers.size() > best_fit.inliers.size()) {
        best_fit = std::move(fit);
        best_frame = im_id;
      }
    }
    if (best_frame < 0) return false;
    world_from_cam_[best_frame] = best_fit.target_from_source;
    return true;
  }

  const std::vector<KeypointSighting>& s_;
  const std::map<int, Intrinsics>& k_;
  int reference_;
  const RegistrationOptions& o_;
  std::map<int, std::map<int, size_t>> by_frame_;     // im_id -> keypoint -> sighting
  std::map<int, std::map<int, size_t>> by_keypoint_;  // keypoint -> im_id -> sighting
  std::vector<bool> inlier_;
  std::map<int, Rigid3d> world_from_cam_;
  std::map<int, Eigen::Vector3d> world_points_;
  std::map<int, int> inlier_count_;
};

}  // namespace

RegistrationResult registerSequence(const std::vector<KeypointSighting>& sightings,
                                    const std::map<int, Intrinsics>& intrinsics, int reference_im_id,
                                    const RegistrationOptions& options) {
  RegistrationResult failed;
  if (!intrinsics.count(reference_im_id)) {
    failed.failure = "reference frame " + std::to_string(reference_im_id) + " is not among the frames";
    return failed;
  }
  std::set<std::pair<int, int>> seen;
  for (const KeypointSighting& s : sightings) {
    const std::string where = "keypoint " + std::to_string(s.keypoint_id) + " in frame " + std::to_string(s.im_id);
    if (!intrinsics.count(s.im_id)) {
      failed.failure = where + ": the frame has no intrinsics";
      return failed;
    }
    if (!s.pixel.allFinite() || !s.point_in_cam.allFinite() || !(s.point_in_cam.z() > 0.0)) {
      failed.failure = where + ": pixel or 3D point is not finite or not in front of the camera";
      return failed;
    }
    if (!seen.insert({s.keypoint_id, s.im_id}).second) {
      failed.failure = where + ": seen twice in the same frame";
      return failed;
    }
  }
  Solver solver(sightings, intrinsics, reference_im_id, options);
  solver.initialise();
  solver.procrustes();
  if (options.bundle_adjust) solver.bundleAdjust();
  return solver.report();
}

}  // namespace lchf::annotation
