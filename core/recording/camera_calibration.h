#pragma once
// A camera's calibration from the files calibration tools write, for importing a recording:
//  - OpenCV FileStorage (YAML, JSON or XML), as cv::calibrateCamera's samples save it:
//    camera_matrix, distortion_coefficients, image_width, image_height;
//  - ROS camera_info YAML (camera_calibration's output): camera_matrix / distortion_coefficients
//    as {rows, cols, data}, image_width, image_height, distortion_model (plumb_bob or
//    rational_polynomial); also the message's own field names K, D, width, height.
// Read with OpenCV's FileStorage (a ROS file lacks the "%YAML:1.0" line FileStorage wants, so
// it is given one).
#include <filesystem>
#include <vector>

#include "geometry/camera.h"

namespace lchf::recording {

struct CameraCalibration {
  Intrinsics intrinsics;           // width and height 0 when the file does not say
  std::vector<double> distortion;  // OpenCV's order (k1 k2 p1 p2 [k3 [k4 k5 k6]]); empty: none

  bool hasDistortion() const;
};

// Throws DataError naming the file and the entry: missing, unreadable, not a calibration file,
// a matrix of the wrong size, non-finite or non-positive focal lengths, an unsupported
// distortion model.
CameraCalibration readCameraCalibration(const std::filesystem::path& file);

}  // namespace lchf::recording
