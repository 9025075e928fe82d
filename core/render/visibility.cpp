#include "render/visibility.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "render/rasterizer.h"

namespace lchf {

BBox boundingBoxOf(const cv::Mat& mask) {
  const cv::Rect r = cv::boundingRect(mask);
  if (r.width == 0 || r.height == 0) return {-1, -1, -1, -1};
  // The toolkit's calc_2d_bbox: width and height are last minus first pixel (cv::Rect counts
  // the pixels, one more).
  return {r.x, r.y, r.width - 1, r.height - 1};
}

std::vector<InstanceVisibility> computeVisibility(const Intrinsics& intrinsics, const cv::Mat& measured,
                                                  const std::vector<PosedModel>& instances, double delta_mm) {
  CV_Assert(measured.type() == CV_32FC1 && measured.cols == intrinsics.width && measured.rows == intrinsics.height);
  std::vector<InstanceVisibility> out;
  for (const PosedModel& p : instances) {
    Intrinsics large = intrinsics;
    large.width = 3 * intrinsics.width;
    large.height = 3 * intrinsics.height;
    large.cx += intrinsics.width;
    large.cy += intrinsics.height;
    const RenderResult alone_large = render(large, {{p.model.get(), p.cam_from_model}});
    const cv::Mat mask_large = alone_large.instance_id > 0;
    const cv::Rect image_rect(intrinsics.width, intrinsics.height, intrinsics.width, intrinsics.height);
    const cv::Mat depth_in_image = alone_large.depth_mm(image_rect);
    InstanceVisibility v;
    v.mask = cv::Mat::zeros(measured.size(), CV_8U);
    v.mask_visib = cv::Mat::zeros(measured.size(), CV_8U);
    long valid = 0, visib = 0;
    const long all = cv::countNonZero(mask_large);
    for (int y = 0; y < measured.rows; ++y) {
      const float* d_gt = depth_in_image.ptr<float>(y);
      const float* d_test = measured.ptr<float>(y);
      uint8_t* m = v.mask.ptr<uint8_t>(y);
      uint8_t* mv = v.mask_visib.ptr<uint8_t>(y);
      const double ry = (y - intrinsics.cy) / intrinsics.fy;
      for (int x = 0; x < measured.cols; ++x) {
        if (!(d_gt[x] > 0.0f)) continue;
        m[x] = 255;
        const bool has_measurement = d_test[x] > 0.0f;
        valid += has_measurement;
        // The toolkit compares distances along the pixel's ray, not depths: the difference of
        // two depths on one ray, times the ray's length per unit of depth.
        const double rx = (x - intrinsics.cx) / intrinsics.fx;
        const double along_ray = (static_cast<double>(d_gt[x]) - d_test[x]) * std::sqrt(rx * rx + ry * ry + 1.0);
        if (!has_measurement || along_ray <= delta_mm) {
          mv[x] = 255;
          ++visib;
        }
      }
    }
    v.info.px_count_all = all;
    v.info.px_count_valid = valid;
    v.info.px_count_visib = visib;
    v.info.visib_fract = all > 0 ? static_cast<double>(visib) / all : 0.0;
    // As the toolkit: both boxes are -1s when nothing of the instance is visible.
    v.info.bbox_obj = visib > 0 ? boundingBoxOf(mask_large) : BBox{-1, -1, -1, -1};
    if (v.info.bbox_obj.x >= 0) {
      v.info.bbox_obj.x -= intrinsics.width;
      v.info.bbox_obj.y -= intrinsics.height;
    }
    v.info.bbox_visib = visib > 0 ? boundingBoxOf(v.mask_visib) : BBox{-1, -1, -1, -1};
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace lchf
