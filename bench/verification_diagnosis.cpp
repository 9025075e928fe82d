// verification_diagnosis: what tells a true detection from a false one on real-like data? For
// every row of a results CSV, the object's mesh is rendered at the detected pose against the
// frame and the cues a verification could use are printed, with whether the row is correct
// (ADD/ADI within 0.15 d of a ground-truth instance of its object; every row of a frame without
// ground truth of its object is false):
//   verify   the detector's verification score (lchf/verification.h)
//   depth    of the rendered pixels with a measurement, within tolerance / (within + behind)
//   visible  within tolerance / all rendered pixels (how much of the object the image shows)
//   edge     the silhouette contrast (lchf/verification.h, silhouetteEvidence): of the measured
//            pixels in a ring 2-5 px outside the silhouette, the share behind it (a real object
//            stands out of its surroundings; a pose laid into a continuous surface does not);
//            -1 when too few ring pixels can be judged
//   normals  of the pixels within tolerance, the share whose measured and rendered surface
//            normals are within 30 degrees
//   colour   the verification's chromaticity agreement (colourAgreement; -1: no pixel to judge)
// The real-data issue's false-positive work is measured with it (bench/README in the closing
// notes). Usage: verification_diagnosis DATASET RESULTS.csv FOREST
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "dataset/dataset.h"
#include "dataset/results_csv.h"
#include "eval/pose_error.h"
#include "lchf/forest_io.h"
#include "lchf/verification.h"
#include "render/rasterizer.h"

using namespace lchf;
using detector::computeModalities;
using detector::Modalities;
using detector::ModalityOptions;

namespace {

// Unit normals from a depth map by central differences two pixels apart (0 where undefined).
cv::Mat normalsOf(const cv::Mat& depth_mm, const Intrinsics& k) {
  cv::Mat n(depth_mm.size(), CV_32FC3, cv::Scalar::all(0));
  for (int y = 2; y < depth_mm.rows - 2; ++y) {
    for (int x = 2; x < depth_mm.cols - 2; ++x) {
      const float z = depth_mm.at<float>(y, x), zl = depth_mm.at<float>(y, x - 2), zr = depth_mm.at<float>(y, x + 2);
      const float zu = depth_mm.at<float>(y - 2, x), zd = depth_mm.at<float>(y + 2, x);
      if (!(z > 0 && zl > 0 && zr > 0 && zu > 0 && zd > 0)) continue;
      const cv::Vec3f dx((4.0f * z / static_cast<float>(k.fx)), 0.0f, zr - zl);
      const cv::Vec3f dy(0.0f, (4.0f * z / static_cast<float>(k.fy)), zd - zu);
      cv::Vec3f c = dx.cross(dy);
      const float len = static_cast<float>(cv::norm(c));
      if (len > 0) n.at<cv::Vec3f>(y, x) = c / len;
    }
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: verification_diagnosis DATASET RESULTS.csv FOREST\n");
    return 2;
  }
  try {
    const auto dataset = Dataset::open(argv[1]);
    const auto rows = readResultsCsv(argv[2]);
    const detector::Forest forest = detector::loadForest(argv[3]);
    const ModalityOptions modality_options = forest.modalities;
    const double tol = 15.0;  // the detector's verify_tolerance_mm
    std::map<std::pair<int, int>, Frame> frames;
    std::map<std::pair<int, int>, Modalities> modalities;
    std::map<int, std::vector<Eigen::Vector3f>> points;
    RenderResult render, scratch;
    std::printf("scene im obj score correct verify depth visible edge normals colour\n");
    for (const ResultRow& row : rows) {
      const auto key = std::make_pair(row.scene_id, row.im_id);
      if (!frames.count(key)) {
        frames[key] = dataset->loadFrame(row.scene_id, row.im_id);
        const Frame& f = frames[key];
        modalities[key] = computeModalities(f.colour, f.depth_mm, f.camera.intrinsics, modality_options);
      }
      const Frame& frame = frames.at(key);
      const Intrinsics& k = frame.camera.intrinsics;
      const auto model = dataset->model(row.obj_id);
      const auto& info = dataset->modelsInfo().at(row.obj_id);
      if (!points.count(row.obj_id)) points[row.obj_id] = eval::evaluationPoints(*model);
      bool correct = false;
      for (const GtInstance& g : frame.gt) {
        if (g.obj_id != row.obj_id) continue;
        correct |= eval::poseError(points[row.obj_id], info.isSymmetric(), row.cam_from_model, g.cam_from_model) <
                   0.15 * info.diameter;
      }
      const double verify = detector::verificationScore(*model, row.cam_from_model, modalities.at(key), k,
                                                        modality_options, tol, &scratch);
      const detector::DepthAgreement depth = detector::depthAgreement(*model, row.cam_from_model, frame.depth_mm, k, tol, &render);
      const detector::SilhouetteEvidence silhouette =
          detector::silhouetteEvidence(*model, row.cam_from_model, frame.depth_mm, k, tol, &render);
      // Normals, not a cue of the detector's: measured and rendered, on the pixels within tolerance.
      RenderOptions colour_options;
      colour_options.want_colour = true;
      renderInto(k, {{model.get(), row.cam_from_model}}, colour_options, &render);
      const cv::Mat& rz = render.depth_mm;
      const cv::Mat& mz = frame.depth_mm;
      const cv::Mat rn = normalsOf(rz, k), mn = normalsOf(mz, k);
      long normal_ok = 0, normal_n = 0;
      for (int y = 0; y < rz.rows; ++y) {
        for (int x = 0; x < rz.cols; ++x) {
          const float r = rz.at<float>(y, x), m = mz.at<float>(y, x);
          if (!(r > 0) || !(m > 0) || std::abs(m - r) > tol) continue;
          const cv::Vec3f a = rn.at<cv::Vec3f>(y, x), b = mn.at<cv::Vec3f>(y, x);
          if (a == cv::Vec3f() || b == cv::Vec3f()) continue;
          ++normal_n;
          normal_ok += a.dot(b) > std::cos(30.0 * M_PI / 180.0);
        }
      }
      const double colour = detector::colourAgreement(render, frame.colour, frame.depth_mm, tol);
      auto share = [](long a, long b) { return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : 0.0; };
      std::printf("%d %d %d %.4f %d %.3f %.3f %.3f %.3f %.3f %.3f\n", row.scene_id, row.im_id, row.obj_id, row.score,
                  correct ? 1 : 0, verify, depth.fraction, silhouette.explained, silhouette.contrast,
                  share(normal_ok, normal_n), colour);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
