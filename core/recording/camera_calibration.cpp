#include "recording/camera_calibration.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf::recording {
namespace {

// The numbers of a node: a sequence, a matrix ({rows, cols, data}, OpenCV's or ROS's), or empty.
std::vector<double> numbers(const cv::FileNode& node) {
  std::vector<double> out;
  if (node.empty() || node.isNone()) return out;
  if (node.isMap()) return numbers(node["data"]);
  if (!node.isSeq()) return out;
  for (const cv::FileNode& n : node) {
    if (!n.isReal() && !n.isInt()) return {};
    out.push_back(static_cast<double>(n));
  }
  return out;
}

cv::FileNode firstOf(const cv::FileStorage& fs, std::initializer_list<const char*> keys, const char** found) {
  for (const char* key : keys) {
    const cv::FileNode n = fs[key];
    if (!n.empty() && !n.isNone()) {
      *found = key;
      return n;
    }
  }
  *found = *keys.begin();
  return cv::FileNode();
}

int imageSide(const cv::FileStorage& fs, std::initializer_list<const char*> keys, const std::filesystem::path& file) {
  const char* key = nullptr;
  const cv::FileNode n = firstOf(fs, keys, &key);
  if (n.empty()) return 0;
  if (!n.isInt() && !n.isReal()) throw DataError(ErrorKind::kWrongType, file, key, "must be a number of pixels");
  const double v = static_cast<double>(n);
  if (!(v >= 1.0 && v <= 100000.0) || v != std::floor(v))
    throw DataError(ErrorKind::kInvalidValue, file, key, "must be a whole number of pixels from 1 to 100000");
  return static_cast<int>(v);
}

// Inside a catch block: the exception in flight as a DataError naming the file. OpenCV's
// FileStorage throws cv::Exception (as `cv_kind`) and, on some garbled files, standard exceptions
// too (a std::length_error from a garbled YAML, found by the recording fuzz target); a DataError
// passes as it is.
[[noreturn]] void throwAsDataError(const std::filesystem::path& file, ErrorKind cv_kind, const std::string& problem) {
  try {
    throw;
  } catch (const DataError&) {
    throw;
  } catch (const cv::Exception& e) {
    throw DataError(cv_kind, file, "", problem + ": " + e.err);
  } catch (const std::exception& e) {
    throw DataError(ErrorKind::kMalformedJson, file, "", problem + " (" + e.what() + ")");
  }
}

}  // namespace

bool CameraCalibration::hasDistortion() const {
  return std::any_of(distortion.begin(), distortion.end(), [](double d) { return d != 0.0; });
}

CameraCalibration readCameraCalibration(const std::filesystem::path& file) {
  std::string text = readFile(file);
  // FileStorage reads YAML only after a "%YAML:1.0" line, which ROS files do not have.
  const std::string ext = file.extension().string();
  const bool yaml = ext == ".yaml" || ext == ".yml";
  if (yaml && text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n---\n" + text;
  cv::FileStorage fs;
  try {
    int flags = cv::FileStorage::READ | cv::FileStorage::MEMORY;
    if (yaml) flags |= cv::FileStorage::FORMAT_YAML;
    if (!fs.open(text, flags)) throw DataError(ErrorKind::kUnreadable, file, "", "not an OpenCV or ROS calibration file");
  } catch (...) {
    throwAsDataError(file, ErrorKind::kMalformedJson, "not an OpenCV or ROS calibration file");
  }
  CameraCalibration calibration;
  try {
    const char* key = nullptr;
    const cv::FileNode k_node = firstOf(fs, {"camera_matrix", "K", "k"}, &key);
    if (k_node.empty()) throw DataError(ErrorKind::kMissingField, file, "camera_matrix", "no camera matrix (camera_matrix or K)");
    const std::vector<double> k = numbers(k_node);
    if (k.size() != 9) throw DataError(ErrorKind::kWrongCount, file, key, "must hold the 9 numbers of a 3x3 matrix");
    for (double v : k) {
      if (!std::isfinite(v)) throw DataError(ErrorKind::kNonFinite, file, key, "holds a NaN or infinity");
    }
    if (!(k[0] > 0.0) || !(k[4] > 0.0)) throw DataError(ErrorKind::kInvalidValue, file, key, "fx and fy must be positive");
    if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0)
      throw DataError(ErrorKind::kInvalidValue, file, key, "must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
    calibration.intrinsics.fx = k[0], calibration.intrinsics.cx = k[2];
    calibration.intrinsics.fy = k[4], calibration.intrinsics.cy = k[5];
    const cv::FileNode d_node = firstOf(fs, {"distortion_coefficients", "D", "d"}, &key);
    calibration.distortion = numbers(d_node);
    if (!d_node.empty() && calibration.distortion.empty() && !(d_node.isSeq() && d_node.size() == 0))
      throw DataError(ErrorKind::kWrongType, file, key, "must be a list of numbers");
    const size_t n = calibration.distortion.size();
    if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      throw DataError(ErrorKind::kWrongCount, file, key, "must hold 4, 5, 8, 12 or 14 coefficients (OpenCV's models)");
    for (double v : calibration.distortion) {
      if (!std::isfinite(v)) throw DataError(ErrorKind::kNonFinite, file, key, "holds a NaN or infinity");
    }
    const cv::FileNode model = fs["distortion_model"];
    if (!model.empty() && model.isString()) {
      const std::string name = static_cast<std::string>(model);
      if (name != "plumb_bob" && name != "rational_polynomial" && calibration.hasDistortion())
        throw DataError(ErrorKind::kInvalidValue, file, "distortion_model",
                        "'" + name + "' is not supported (plumb_bob or rational_polynomial; a fisheye lens needs its images undistorted first)");
    }
    calibration.intrinsics.width = imageSide(fs, {"image_width", "width"}, file);
    calibration.intrinsics.height = imageSide(fs, {"image_height", "height"}, file);
  } catch (...) {
    throwAsDataError(file, ErrorKind::kWrongType, "cannot read the calibration");
  }
  return calibration;
}

}  // namespace lchf::recording
