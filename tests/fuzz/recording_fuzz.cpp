// The readers of a recording to import (recording/recording_source.h, camera_calibration.h) on
// any bytes: the first byte picks the kind. TUM lists: the rest split at the first "\n--\n"
// into rgb.txt and depth.txt, listed as a TUM recording (no image is read). Calibrations: the
// rest as a YAML (OpenCV or ROS camera_info) or a JSON FileStorage file.
#include <cstring>
#include <string>

#include "fuzz_input.h"
#include "recording/camera_calibration.h"
#include "recording/recording_source.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int kind = data[0] % 3;
  const std::string rest(reinterpret_cast<const char*>(data + 1), size - 1);
  if (kind == 0) {
    const size_t split = rest.find("\n--\n");
    const std::string rgb = rest.substr(0, split);
    const std::string depth = split == std::string::npos ? std::string() : rest.substr(split + 4);
    const auto rgb_file = lchf::fuzz::asFile(reinterpret_cast<const uint8_t*>(rgb.data()), rgb.size(), "tum/rgb.txt");
    lchf::fuzz::asFile(reinterpret_cast<const uint8_t*>(depth.data()), depth.size(), "tum/depth.txt");
    lchf::fuzz::expectReturnOrDataError([&] { lchf::recording::listRecording({rgb_file.parent_path()}); });
  } else {
    const auto file = lchf::fuzz::asFile(data + 1, size - 1, kind == 1 ? "calibration.yaml" : "calibration.json");
    lchf::fuzz::expectReturnOrDataError([&] { lchf::recording::readCameraCalibration(file); });
  }
  return 0;
}
