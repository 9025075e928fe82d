#include "recording_writer.h"

#include <cstdio>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

namespace lchf::test {

WrittenRecording writePairedRecording(const Dataset& truth, int scene_id, const std::filesystem::path& dir) {
  WrittenRecording out;
  out.dir = dir;
  out.calibration = dir / "calibration.yml";
  std::filesystem::create_directories(dir / "color");
  std::filesystem::create_directories(dir / "depth");
  for (int im_id : truth.scene(scene_id)->imageIds()) {
    const Frame f = truth.loadFrame(scene_id, im_id);
    if (!f.camera.cam_from_world) throw std::runtime_error("the generated scene has no camera poses");
    out.true_cam_from_world.push_back(*f.camera.cam_from_world);
    out.intrinsics = f.camera.intrinsics;
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", im_id);
    cv::imwrite((dir / "color" / name).string(), f.colour);
    cv::Mat mm;
    f.depth_mm.convertTo(mm, CV_16U);  // a millimetre sensor
    cv::imwrite((dir / "depth" / name).string(), mm);
  }
  const Intrinsics& k = out.intrinsics;
  cv::FileStorage fs(out.calibration.string(), cv::FileStorage::WRITE);
  fs << "image_width" << k.width << "image_height" << k.height;
  fs << "camera_matrix" << cv::Mat(cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1));
  return out;
}

}  // namespace lchf::test
