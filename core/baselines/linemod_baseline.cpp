#include "baselines/linemod_baseline.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/rgbd/linemod.hpp>

#include "baselines/depth_consistency.h"
#include "baselines/nms.h"
#include "lchf/icp_refine.h"
#include "render/rasterizer.h"

namespace lchf::baselines {
namespace {

const char* kClass = "object";
constexpr int kLinemodWidth = 640, kLinemodHeight = 480;

cv::Mat depthToMillimetres16(const cv::Mat& depth_mm) {
  cv::Mat out;
  depth_mm.convertTo(out, CV_16U);  // cv::linemod's DepthNormal takes 16-bit millimetres
  return out;
}

}  // namespace

std::string LinemodOptions::validate() const {
  if (std::string e = viewpoints.validate(); !e.empty()) return "viewpoints." + e;
  if (radii_mm.empty()) return "radii_mm must hold at least one distance";
  for (double r : radii_mm)
    if (!(r > 50.0)) return "radii_mm must be above 50 mm";
  if (!(match_threshold > 0.0f && match_threshold <= 100.0f)) return "match_threshold must be in (0, 100]";
  if (camera.width <= 0 || camera.height <= 0 || camera.fx <= 0) return "camera must have a size and focal length";
  return {};
}

LinemodBaseline::LinemodBaseline(std::shared_ptr<const ObjectModel> model, int obj_id, const LinemodOptions& options,
                                 ProgressSink* progress)
    : model_(std::move(model)), obj_id_(obj_id), options_(options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument(e);
  detector_ = cv::linemod::getDefaultLINEMOD();
  ViewpointOptions directions = options.viewpoints;
  directions.radii_mm = options.radii_mm;
  const std::vector<Rigid3d> poses = sampleViewpoints(directions);
  RenderOptions look;
  look.want_colour = true;
  RenderResult r;
  for (size_t i = 0; i < poses.size(); ++i) {
    reportProgress(progress, "LINEMOD templates", static_cast<long>(i), static_cast<long>(poses.size()));
    renderInto(options.camera, {{model_.get(), poses[i]}}, look, &r);
    if (r.drawn.empty()) continue;
    // Templates from a crop around the object (with the border cv::linemod's spreading needs,
    // sides multiples of 16 for its pyramid): far faster than whole images, with the same
    // templates (docs/performance.md).
    const int border = 8 * detector_->getT(detector_->pyramidLevels() - 1);
    cv::Rect crop(r.drawn.x - border, r.drawn.y - border, r.drawn.width + 2 * border, r.drawn.height + 2 * border);
    crop.width = (crop.width + 15) / 16 * 16;
    crop.height = (crop.height + 15) / 16 * 16;
    cv::Mat colour(crop.size(), CV_8UC3, cv::Scalar(0, 0, 0)), depth(crop.size(), CV_32F, cv::Scalar(0.0f));
    const cv::Rect inside = crop & cv::Rect(0, 0, r.colour.cols, r.colour.rows);
    r.colour(inside).copyTo(colour(inside - crop.tl()));
    r.depth_mm(inside).copyTo(depth(inside - crop.tl()));
    cv::Mat mask;
    cv::compare(depth, 0.0f, mask, cv::CMP_GT);
    cv::Rect box;
    const int id = detector_->addTemplate({colour, depthToMillimetres16(depth)}, kClass, mask, &box);
    if (id < 0) continue;  // too few features in this view
    box += crop.tl();
    const Eigen::Vector2d centre = options.camera.project(poses[i].translation);
    if (static_cast<int>(views_.size()) != id) throw std::logic_error("cv::linemod template ids out of step");
    views_.push_back({poses[i], cv::Point2d(centre.x() - box.x, centre.y() - box.y),
                      r.depth_mm(box & cv::Rect(0, 0, r.depth_mm.cols, r.depth_mm.rows)).clone()});
  }
  if (views_.empty()) throw std::invalid_argument("no view of the model gave a LINEMOD template");
}

LinemodBaseline::~LinemodBaseline() = default;

std::vector<cv::linemod::Match> LinemodBaseline::match(const cv::Mat& bgr, const cv::Mat& depth_mm) const {
  if (bgr.type() != CV_8UC3 || depth_mm.type() != CV_32FC1 || bgr.size() != depth_mm.size()) {
    throw std::invalid_argument("LINEMOD needs an 8-bit colour image and a float depth image of one size");
  }
  // cv::linemod asserts that every pyramid level's size is a multiple of its T (5 at full size,
  // 8 at half size), and it crashed (SIGSEGV inside Detector::match, OpenCV 4.6) on a 720x560
  // frame padded to satisfy that. 640x480 is its tested size: smaller frames are padded to it
  // at the bottom and right (matches keep their coordinates), larger ones are refused.
  if (bgr.cols > kLinemodWidth || bgr.rows > kLinemodHeight) {
    throw std::invalid_argument("the LINEMOD baseline takes frames up to 640x480 (cv::linemod crashes on larger ones here); got " +
                                std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  }
  cv::Mat colour = bgr, depth16 = depthToMillimetres16(depth_mm);
  if (bgr.cols < kLinemodWidth || bgr.rows < kLinemodHeight) {
    const int pad_x = kLinemodWidth - bgr.cols, pad_y = kLinemodHeight - bgr.rows;
    cv::copyMakeBorder(bgr, colour, 0, pad_y, 0, pad_x, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::copyMakeBorder(depth16, depth16, 0, pad_y, 0, pad_x, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  }
  std::vector<cv::linemod::Match> matches;
  detector_->match({colour, depth16}, options_.match_threshold, matches);
  return matches;
}

std::vector<BaselineDetection> LinemodBaseline::detect(const cv::Mat& bgr, const cv::Mat& depth_mm, const Intrinsics& k,
                                                       const BaselineOptions& options) const {
  const std::vector<cv::linemod::Match> matches = match(bgr, depth_mm);
  std::vector<BaselineDetection> candidates;
  // Matches come sorted by similarity; many overlap. Look at the best few hundred only.
  const size_t limit = std::min<size_t>(matches.size(), 300);
  for (size_t m = 0; m < limit; ++m) {
    const cv::linemod::Match& match = matches[m];
    const View& view = views_[static_cast<size_t>(match.template_id)];
    // Depth: the median difference between the measured and the template's rendered depth
    // over the template's pixels, added to the training distance.
    std::vector<float> diffs;
    for (int y = 0; y < view.depth_crop.rows; y += 2) {
      for (int x = 0; x < view.depth_crop.cols; x += 2) {
        const float rendered = view.depth_crop.at<float>(y, x);
        const int sx = match.x + x, sy = match.y + y;
        if (rendered <= 0 || sx < 0 || sy < 0 || sx >= depth_mm.cols || sy >= depth_mm.rows) continue;
        const float measured = depth_mm.at<float>(sy, sx);
        if (measured > 0) diffs.push_back(measured - rendered);
      }
    }
    if (diffs.size() < 10) continue;
    std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
    const double z = view.cam_from_model.translation.z() + diffs[diffs.size() / 2];
    if (z <= 10.0) continue;
    const double u = match.x + view.centre_offset.x, v = match.y + view.centre_offset.y;
    const Eigen::Vector3d centre((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    // The template saw the object on the optical axis; off the axis the same appearance is the
    // object turned by the ray's rotation.
    const Eigen::Matrix3d ray = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), centre.normalized()).toRotationMatrix();
    BaselineDetection d;
    d.obj_id = obj_id_;
    d.cam_from_model = Rigid3d(ray * view.cam_from_model.rotation, centre);
    d.native_score = match.similarity / 100.0;
    candidates.push_back(d);
  }
  std::vector<BaselineDetection> kept = suppressNonMaxima(std::move(candidates), model_->diameter() * options.nms_fraction,
                                                          [](const BaselineDetection& d) { return d.native_score; },
                                                          4 * options.max_detections);
  std::vector<BaselineDetection> out;
  for (BaselineDetection& d : kept) {
    if (options.icp_refine) {
      const detector::IcpResult icp = detector::refineWithIcp(*model_, d.cam_from_model, depth_mm, k, cv::Mat());
      if (icp.converged) d.cam_from_model = icp.cam_from_model;
    }
    d.depth_consistency = depthConsistency(*model_, d.cam_from_model, depth_mm, k).score;
    if (d.depth_consistency < options.min_consistency) continue;
    d.score = d.native_score * d.depth_consistency;
    out.push_back(d);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
  out = suppressNonMaxima(std::move(out), model_->diameter() * options.nms_fraction,
                          [](const BaselineDetection& d) { return d.score; }, options.max_detections);
  return out;
}

}  // namespace lchf::baselines
