#include "annotation/rgbd_alignment.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include "annotation/rigid_fit.h"

namespace lchf::annotation {
namespace {

Rigid3d fromRt(const cv::Mat& rt) {
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = rt.at<double>(i, j);
    t(i) = 1000.0 * rt.at<double>(i, 3);  // OpenCV's odometry works in metres
  }
  return Rigid3d(r, t);
}

cv::Mat toRt(const Rigid3d& pose) {
  cv::Mat rt = cv::Mat::eye(4, 4, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rt.at<double>(i, j) = pose.rotation(i, j);
    rt.at<double>(i, 3) = pose.translation(i) / 1000.0;
  }
  return rt;
}

}  // namespace

RgbdAligner::RgbdAligner(std::vector<AlignedFrame> frames, const AlignmentOptions& options)
    : frames_(std::move(frames)), options_(options), prepared_(frames_.size()) {
  if (frames_.empty()) return;
  const Intrinsics& k = frames_.front().intrinsics;
  for (const AlignedFrame& f : frames_) {
    const Intrinsics& o = f.intrinsics;
    if (o.fx != k.fx || o.fy != k.fy || o.cx != k.cx || o.cy != k.cy)
      throw std::invalid_argument("tracking: the frames' intrinsics differ; tracking needs one camera");
  }
  camera_ = (cv::Mat_<float>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Ptr<cv::rgbd::RgbdICPOdometry> odometry = makeOdometry();
  tbb::parallel_for(size_t(0), frames_.size(), [&](size_t i) {
    const AlignedFrame& f = frames_[i];
    Prepared& p = prepared_[i];
    cv::Mat grey, depth_m, mask;
    if (f.colour.channels() == 3) cv::cvtColor(f.colour, grey, cv::COLOR_BGR2GRAY);
    else f.colour.copyTo(grey);
    if (f.depth_mm.empty() || f.depth_mm.type() != CV_32FC1 || f.depth_mm.size() != grey.size()) return;
    f.depth_mm.convertTo(depth_m, CV_32F, 0.001);
    mask = (f.depth_mm > options.min_depth_mm) & (f.depth_mm < options.max_depth_mm);  // NaN compares false
    p.depth_share = static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(f.depth_mm.total());
    if (p.depth_share == 0.0) return;
    p.frame = cv::rgbd::OdometryFrame::create(grey, depth_m, mask);
    std::vector<cv::KeyPoint> keys;
    cv::Mat descriptors;
    cv::ORB::create(options.features)->detectAndCompute(grey, cv::noArray(), keys, descriptors);
    for (size_t n = 0; n < keys.size(); ++n) {
      const int u = static_cast<int>(std::lround(keys[n].pt.x)), v = static_cast<int>(std::lround(keys[n].pt.y));
      if (u < 0 || v < 0 || u >= mask.cols || v >= mask.rows || !mask.at<uint8_t>(v, u)) continue;
      p.feature_points.push_back(f.intrinsics.backProject(keys[n].pt.x, keys[n].pt.y, f.depth_mm.at<float>(v, u)));
      p.descriptors.push_back(descriptors.row(static_cast<int>(n)));
    }
  });
  // The pyramids and normals one frame after the other: the odometry's normal estimator is
  // created on first use inside it, not safe to share between threads.
  for (Prepared& p : prepared_) {
    if (!p.frame) continue;
    try {
      odometry->prepareFrameCache(p.frame, cv::rgbd::OdometryFrame::CACHE_ALL);
    } catch (const cv::Exception&) {
      p.frame.release();  // too little depth for the pyramid's normals: cannot be aligned
      p.depth_share = 0.0;
    }
  }
}

cv::Ptr<cv::rgbd::RgbdICPOdometry> RgbdAligner::makeOdometry() const {
  cv::Ptr<cv::rgbd::RgbdICPOdometry> odometry = cv::rgbd::RgbdICPOdometry::create(
      camera_, static_cast<float>(options_.min_depth_mm / 1000.0), static_cast<float>(options_.max_depth_mm / 1000.0),
      static_cast<float>(options_.max_depth_difference_mm / 1000.0), static_cast<float>(options_.points_part));
  odometry->setMaxTranslation(options_.max_step_mm / 1000.0);
  odometry->setMaxRotation(options_.max_step_deg);
  return odometry;
}

std::optional<Rigid3d> RgbdAligner::featureGuess(size_t src, size_t dst) const {
  const Prepared& s = prepared_[src];
  const Prepared& d = prepared_[dst];
  if (s.descriptors.rows < 6 || d.descriptors.rows < 6) return std::nullopt;
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(s.descriptors, d.descriptors, matches);
  std::vector<Eigen::Vector3d> from, to;
  for (const cv::DMatch& m : matches) {
    if (m.distance > 64) continue;  // of 256 bits: not the same corner
    from.push_back(s.feature_points[static_cast<size_t>(m.queryIdx)]);
    to.push_back(d.feature_points[static_cast<size_t>(m.trainIdx)]);
  }
  if (from.size() < 6) return std::nullopt;
  RigidFitOptions fit;
  fit.inlier_threshold_mm = 15.0;
  const RigidFitResult r = fitRigid(from, to, fit);
  if (!r.ok() || r.inliers.size() < 6) return std::nullopt;
  return r.target_from_source;
}

Alignment RgbdAligner::align(size_t src, size_t dst, const std::vector<Rigid3d>& guesses) const {
  Alignment best;
  if (!prepared_[src].frame || !prepared_[dst].frame) return best;
  // compute() takes the frames by non-const reference; with their caches complete it only reads them.
  cv::Ptr<cv::rgbd::OdometryFrame> s = prepared_[src].frame, d = prepared_[dst].frame;
  const cv::Ptr<cv::rgbd::RgbdICPOdometry> odometry = makeOdometry();  // one per call: no state shared between threads
  for (const Rigid3d& guess : guesses) {
    cv::Mat rt;
    bool ok = false;
    try {
      ok = odometry->compute(s, d, rt, toRt(guess));
    } catch (const cv::Exception&) {
      ok = false;  // too few correspondences for OpenCV's solver: a failed alignment, not an error
    }
    if (!ok || rt.empty()) continue;
    const Rigid3d pose = fromRt(rt);
    const Judgement j = judge(src, dst, pose);
    if (!best.ok || j.agreement > best.judgement.agreement) best = {true, pose, j};
  }
  return best;
}

Judgement RgbdAligner::judge(size_t src, size_t dst, const Rigid3d& dst_from_src) const {
  const AlignedFrame& s = frames_[src];
  const AlignedFrame& d = frames_[dst];
  Judgement j;
  if (s.depth_mm.empty() || d.depth_mm.empty()) return j;
  long landed = 0, agreeing = 0;
  double sum_sq = 0.0;
  for (int v = 0; v < s.depth_mm.rows; v += 4) {
    const float* row = s.depth_mm.ptr<float>(v);
    for (int u = 0; u < s.depth_mm.cols; u += 4) {
      if (!(row[u] > 0.0f)) continue;
      const Eigen::Vector3d q = dst_from_src * s.intrinsics.backProject(u, v, row[u]);
      if (!(q.z() > 0.0)) continue;
      const Eigen::Vector2d uv = d.intrinsics.project(q);
      const int x = static_cast<int>(std::lround(uv.x())), y = static_cast<int>(std::lround(uv.y()));
      if (x < 0 || y < 0 || x >= d.depth_mm.cols || y >= d.depth_mm.rows) continue;
      const float z = d.depth_mm.at<float>(y, x);
      if (!(z > 0.0f)) continue;
      ++landed;
      const double gap = z - q.z();
      if (std::abs(gap) < options_.agreement_mm) ++agreeing, sum_sq += gap * gap;
    }
  }
  if (landed > 0) j.agreement = static_cast<double>(agreeing) / static_cast<double>(landed);
  if (agreeing > 0) j.rmse_mm = std::sqrt(sum_sq / static_cast<double>(agreeing));
  return j;
}

}  // namespace lchf::annotation
