#include "lchf/pose_search.h"

#include "lchf/pose_search_cache.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "lchf/placed_agreement.h"
#include "lchf/training_data.h"
#include "render/rasterizer.h"
#include "render/viewpoints.h"

namespace lchf::detector {
namespace {

using detail::placedAgreement;

Eigen::Vector3f chromaticity(const cv::Vec3b& c) {
  const float sum = 1.0f + c[0] + c[1] + c[2];
  return {c[0] / sum, c[1] / sum, c[2] / sum};
}

struct Candidate {
  Eigen::Matrix3f rotation;  // applied to the view's points
  Eigen::Vector3f centre;
  int view = 0;
  double score = 0.0;
};

Eigen::Quaternionf modelRotation(const PoseSearchTable& table, const Candidate& c) {
  return Eigen::Quaternionf(c.rotation * table.views[c.view].cam_from_model).normalized();
}

// Greedy: the best first, then each that differs from all taken by more than `min_angle`
// in rotation or `min_shift` in translation.
std::vector<Candidate> distinct(const PoseSearchTable& table, std::vector<Candidate> all, size_t wanted, float min_angle,
                                float min_shift) {
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Candidate> kept;
  std::vector<Eigen::Quaternionf> kept_rotations;
  for (const Candidate& c : all) {
    if (kept.size() >= wanted) break;
    const Eigen::Quaternionf q = modelRotation(table, c);
    bool duplicate = false;
    for (size_t i = 0; i < kept.size() && !duplicate; ++i)
      duplicate = q.angularDistance(kept_rotations[i]) < min_angle && (c.centre - kept[i].centre).norm() < min_shift;
    if (duplicate) continue;
    kept.push_back(c);
    kept_rotations.push_back(q);
  }
  return kept;
}

// The ring points that go with the first `count` surface points (the same share of them).
size_t ringCount(const PoseSearchTable::View& view, size_t count) {
  return view.points.empty() ? 0 : std::min(view.ring.size(), view.ring.size() * count / view.points.size());
}

// The first `count` surface points (with their chromaticities) and their ring points, turned.
void turnPoints(const PoseSearchTable::View& view, size_t count, const Eigen::Matrix3f& rotation, detail::PlacedPoints* turned) {
  const size_t ring = ringCount(view, count);
  turned->resize(count, ring);
  for (size_t i = 0; i < count; ++i) turned->setPoint(i, rotation * view.points[i], view.chroma[i]);
  for (size_t i = 0; i < ring; ++i) turned->setRing(i, rotation * view.ring[i]);
}

// Steepest ascent of the fine score over small turns about the camera axes and shifts along
// them, at four scales (from half the grid step and 6 degrees, halving). A move is scored only
// as far as it can still beat the best of its round (placedAgreement's bound), and a shift
// reuses the points as turned for the round: the same moves win as when every move is scored
// in full.
void refine(const PoseSearchTable& table, const PoseSearchImage& image, const Intrinsics& k,
            const PoseSearchOptions& options, Candidate* c) {
  const float tol = static_cast<float>(options.fine_tolerance_mm);
  const float step = static_cast<float>(options.grid_step * table.diameter_mm);
  thread_local detail::PlacedPoints here, turned;  // the round's points; a turned move's
  for (int scale = 0; scale < 4; ++scale) {
    // The points of the view nearest the pose so far (the table's views are ~8 degrees apart,
    // the coarse pass only tried every fourth).
    const Eigen::Matrix3f model_rotation = c->rotation * table.views[c->view].cam_from_model;
    c->view = nearestView(table, model_rotation, c->centre);
    c->rotation = model_rotation * table.views[c->view].cam_from_model.transpose();
    const PoseSearchTable::View& view = table.views[c->view];
    const size_t count = scale < 2 ? view.points.size() / 3 : view.points.size();  // a third at the two coarse scales
    turnPoints(view, count, c->rotation, &here);
    c->score = placedAgreement(here, c->centre, image, k, tol);
    const float shift = 0.5f * step / static_cast<float>(1 << scale);
    const float angle = static_cast<float>(6.0 * M_PI / 180.0) / static_cast<float>(1 << scale);
    for (int round = 0; round < 8; ++round) {
      Candidate best = *c;
      for (int move = 0; move < 12; ++move) {
        const int axis = move % 3;
        const float sign = (move / 3) % 2 ? -1.0f : 1.0f;
        Candidate next = *c;
        if (move < 6) {
          next.centre += sign * shift * Eigen::Vector3f::Unit(axis);
          next.score = placedAgreement(here, next.centre, image, k, tol, best.score);
        } else {
          next.rotation = Eigen::AngleAxisf(sign * angle, Eigen::Vector3f::Unit(axis)).toRotationMatrix() * c->rotation;
          turnPoints(view, count, next.rotation, &turned);
          next.score = placedAgreement(turned, next.centre, image, k, tol, best.score);
        }
        if (next.score > best.score) best = next;
      }
      if (best.score <= c->score) break;
      const bool turned_won = best.rotation != c->rotation;  // a shift keeps the round's points
      *c = best;
      if (turned_won) turnPoints(view, count, c->rotation, &here);
    }
  }
  // Keep the rotation orthonormal after the many small products.
  c->rotation = Eigen::Quaternionf(c->rotation).normalized().toRotationMatrix();
}

// A render's pixel (u, v) at depth z, back-projected, minus the object's centre (on the
// optical axis at `distance`).
Eigen::Vector3f relativePoint(const Intrinsics& k, double distance, int u, int v, float z) {
  return {static_cast<float>((u - k.cx) * z / k.fx), static_cast<float>((v - k.cy) * z / k.fy), static_cast<float>(z - distance)};
}

// The visible surface of one view: a grid about twice as dense as needed, then `wanted` of its
// points in random order (so the first few of the list are a spread sample too), with their
// chromaticities. Not within 2 px of the silhouette: there a point of the true pose lands off
// the object as often as on it (pixel rounding, the nearest view a few degrees off), which made
// poses that pull their outline inwards score above the truth. Returns the grid step.
int sampleSurface(const RenderResult& render, const Intrinsics& k, double distance, int wanted, std::mt19937_64& rng,
                  PoseSearchTable::View* view) {
  const cv::Rect box = render.drawn;
  cv::Mat interior;
  cv::erode(render.depth_mm > 0.0f, interior, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
  const double area = cv::countNonZero(interior(box));
  const int step = std::max(1, static_cast<int>(std::sqrt(area / (2.0 * wanted))));
  std::vector<Eigen::Vector3f> points, chroma;
  for (int y = box.y; y < box.y + box.height; y += step) {
    for (int x = box.x; x < box.x + box.width; x += step) {
      const float z = render.depth_mm.at<float>(y, x);
      if (!(z > 0.0f) || !interior.at<uint8_t>(y, x)) continue;
      points.push_back(relativePoint(k, distance, x, y, z));
      chroma.push_back(chromaticity(render.colour.at<cv::Vec3b>(y, x)));
    }
  }
  std::vector<size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min<size_t>(order.size(), wanted));
  for (size_t i : order) view->points.push_back(points[i]), view->chroma.push_back(chroma[i]);
  return step;
}

// The ring of one view: pixels 2-3 px outside the silhouette, on the grid of `step`, at the
// depth of the nearest surface inside it (a minimum filter over the object's depths), in
// random order.
std::vector<Eigen::Vector3f> outlineRing(const RenderResult& render, const Intrinsics& k, double distance, int step,
                                         std::mt19937_64& rng) {
  const cv::Rect grown = (render.drawn + cv::Size(8, 8) - cv::Point(4, 4)) & cv::Rect(0, 0, k.width, k.height);
  const cv::Mat depth = render.depth_mm(grown);
  const cv::Mat inside = depth > 0.0f;
  cv::Mat near_inside, far_inside, front;
  cv::dilate(inside, near_inside, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  cv::dilate(inside, far_inside, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  cv::Mat depth_or_far = depth.clone();
  depth_or_far.setTo(1e9f, ~inside);
  cv::erode(depth_or_far, front, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  std::vector<Eigen::Vector3f> ring;
  for (int y = 0; y < grown.height; y += step) {
    for (int x = 0; x < grown.width; x += step) {
      if (!far_inside.at<uint8_t>(y, x) || near_inside.at<uint8_t>(y, x)) continue;
      const float z = front.at<float>(y, x);
      if (z < 1e8f) ring.push_back(relativePoint(k, distance, x + grown.x, y + grown.y, z));
    }
  }
  std::shuffle(ring.begin(), ring.end(), rng);
  return ring;
}

}  // namespace

PoseSearchTable buildPoseSearchTable(const ObjectModel& model, const PoseSearchOptions& options) {
  if (model.vertices.empty() || model.faces.empty()) throw std::invalid_argument("pose search: the mesh is empty");
  PoseSearchTable table;
  table.centre_in_model = model.bboxCentre();
  table.diameter_mm = model.diameter();
  const Intrinsics k{575.0, 575.0, 319.5, 239.5, 640, 480};
  // Far enough for the whole object to fit in the frame (its diameter at most 300 px).
  const double distance = std::max(300.0, table.diameter_mm * k.fx / 300.0);
  const Eigen::Vector3d centre = table.centre_in_model.cast<double>();
  std::mt19937_64 rng(12345);
  RenderResult render;
  table.coarse_views = icosahedronVertices(options.coarse_view_level).size();
  for (const Eigen::Vector3d& dir : icosahedronVertices(options.view_level)) {
    const Rigid3d cam_from_model = lookAt(centre + distance * dir, centre);
    RenderOptions render_options;
    render_options.want_colour = true;
    renderInto(k, {{&model, cam_from_model}}, render_options, &render);
    PoseSearchTable::View view;
    view.cam_from_model = cam_from_model.rotation.cast<float>();
    const int step = sampleSurface(render, k, distance, options.fine_points, rng, &view);
    view.ring = outlineRing(render, k, distance, step, rng);
    table.views.push_back(std::move(view));
  }
  return table;
}

PoseSearchImage::PoseSearchImage(const Modalities& image)
    : cols_(image.depth_mm.cols), rows_(image.depth_mm.rows), has_colour_(!image.colour.empty()) {
  if (image.depth_mm.type() != CV_32F) throw std::invalid_argument("pose search: the depth image must be CV_32F");
  if (has_colour_ && (image.colour.type() != CV_8UC3 || image.colour.size() != image.depth_mm.size()))
    throw std::invalid_argument("pose search: the colour image must be CV_8UC3 of the depth's size");
  cells_.resize(static_cast<size_t>(cols_) * rows_);
  for (int v = 0; v < rows_; ++v) {
    const float* z = image.depth_mm.ptr<float>(v);
    Cell* out = &cells_[static_cast<size_t>(v) * cols_];
    for (int u = 0; u < cols_; ++u) {
      out[u].z = z[u];
      if (!has_colour_) continue;
      const Eigen::Vector3f c = chromaticity(image.colour.ptr<cv::Vec3b>(v)[u]);  // as the table's points have it
      out[u].b = c.x(), out[u].g = c.y(), out[u].r = c.z();
    }
  }
}

int nearestView(const PoseSearchTable& table, const Eigen::Matrix3f& cam_from_model_rotation, const Eigen::Vector3f& centre) {
  const Eigen::Vector3f ray_in_model = cam_from_model_rotation.transpose() * centre.normalized();
  int best = 0;
  float best_dot = -2.0f;
  for (size_t v = 0; v < table.views.size(); ++v) {
    const float dot = table.views[v].cam_from_model.row(2).dot(ray_in_model);
    if (dot > best_dot) best_dot = dot, best = static_cast<int>(v);
  }
  return best;
}

std::shared_ptr<const PoseSearchTable> loadOrBuildPoseSearchTable(const ObjectModel& model) {
  const uint64_t key = meshFingerprint(model);
  // The disk cache (lchf/pose_search_cache.h), else a build, which is saved for the next time.
  const std::filesystem::path dir = poseSearchCacheDir();
  return std::make_shared<const PoseSearchTable>(loadOrBuildOnDisk<PoseSearchTable>(
      dir.empty() ? std::filesystem::path() : poseSearchCacheFile(dir, key),
      [&](const std::filesystem::path& file) { return loadPoseSearchTable(file, key); },
      [&] { return buildPoseSearchTable(model); },
      [&](const std::filesystem::path& file, const PoseSearchTable& table) { savePoseSearchTable(file, table, key); }));
}

double poseAgreement(const PoseSearchTable::View& view, size_t count, const Eigen::Matrix3f& rotation,
                     const Eigen::Vector3f& centre, const PoseSearchImage& image, const Intrinsics& k, float tolerance) {
  thread_local detail::PlacedPoints turned;
  turnPoints(view, std::min(count, view.points.size()), rotation, &turned);
  return placedAgreement(turned, centre, image, k, tolerance);
}

std::vector<SearchedPose> searchPoses(const PoseSearchTable& table, const Eigen::Vector3d& peak_centre,
                                      const PoseSearchImage& image, const Intrinsics& k,
                                      const PoseSearchOptions& options) {
  if (table.views.empty() || image.empty() || !(peak_centre.z() > 0.0)) return {};
  const Eigen::Vector3f peak = peak_centre.cast<float>();
  const float d = static_cast<float>(table.diameter_mm);
  const float step = static_cast<float>(options.grid_step) * d;
  const float coarse_tol = static_cast<float>(options.coarse_tolerance) * d;
  const Eigen::Matrix3f ray = rayFrame(peak).toRotationMatrix();
  std::vector<Eigen::Matrix3f> turned(options.rolls);
  for (int r = 0; r < options.rolls; ++r)
    turned[r] = ray * Eigen::AngleAxisf(static_cast<float>(2.0 * M_PI * r / options.rolls), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  // Coarse: the views and rolls at the centres of the grid; the best centre of each. Only the
  // best few hundred can be refined, so a pose is dropped as soon as it cannot beat the worst
  // of the best `keep` so far (a min-heap of their scores).
  const size_t keep = 6 * static_cast<size_t>(options.refined);
  // Every view and roll is tried at every centre of the grid: screening them at the peak itself
  // and trying the grid only for the best few lost accuracy (docs/detector.md, "Tried and
  // measured"). The centre matters too much to be screened.
  detail::PlacedPoints points;
  std::vector<double> worst_kept;  // min-heap
  std::vector<Candidate> coarse;  // most poses are dropped: no reserve for all of them (fresh pages are dear)
  for (size_t v = 0; v < std::min(table.views.size(), table.coarse_views); ++v) {
    const PoseSearchTable::View& view = table.views[v];
    const size_t count = std::min<size_t>(options.coarse_points, view.points.size());
    for (int r = 0; r < options.rolls; ++r) {
      Candidate best{turned[r], peak, static_cast<int>(v), -2.0};
      const double floor = worst_kept.size() >= keep ? worst_kept.front() : -2.0;
      turnPoints(view, count, turned[r], &points);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Eigen::Vector3f c = peak + step * Eigen::Vector3f(dx, dy, dz);
            const double s = placedAgreement(points, c, image, k, coarse_tol, std::max(best.score, floor));
            if (s > best.score) best.centre = c, best.score = s;
          }
      if (!(best.score > floor)) continue;
      coarse.push_back(best);
      worst_kept.push_back(best.score);
      std::push_heap(worst_kept.begin(), worst_kept.end(), std::greater<>());
      if (worst_kept.size() > keep) {
        std::pop_heap(worst_kept.begin(), worst_kept.end(), std::greater<>());
        worst_kept.pop_back();
      }
    }
  }
  const float distinct_angle = static_cast<float>(20.0 * M_PI / 180.0);
  std::vector<Candidate> refined = distinct(table, std::move(coarse), options.refined, distinct_angle, step);
  // Nothing near the peak looks like the object (most peaks on clutter): no refinement. The
  // best coarse pose is distinct's first.
  if (refined.empty() || refined.front().score < options.min_coarse) return {};
  // Every refined candidate goes on to the two fine scales, which score three times the points:
  // sending only the best few saved little time and lost poses, among them the awkward cup of
  // PoseSearch.FindsAnAwkwardPoseFromAPeakOffItsCentre (docs/detector.md, "Tried and measured").
  for (Candidate& c : refined) refine(table, image, k, options, &c);
  std::vector<SearchedPose> out;
  for (const Candidate& c : distinct(table, std::move(refined), options.returned, 0.5f * distinct_angle, 0.5f * step))
    out.push_back({modelRotation(table, c), c.centre.cast<double>(), c.score});
  return out;
}

SearchedPose refinePose(const PoseSearchTable& table, const Eigen::Quaternionf& cam_from_model_rotation,
                        const Eigen::Vector3d& centre_in_cam, const PoseSearchImage& image, const Intrinsics& k,
                        const PoseSearchOptions& options) {
  if (table.views.empty()) return {cam_from_model_rotation, centre_in_cam, 0.0};
  // Any view to start with: refine picks the nearest.
  Candidate c{cam_from_model_rotation.toRotationMatrix() * table.views[0].cam_from_model.transpose(),
              centre_in_cam.cast<float>(), 0, 0.0};
  refine(table, image, k, options, &c);
  return {modelRotation(table, c), c.centre.cast<double>(), c.score};
}

}  // namespace lchf::detector
