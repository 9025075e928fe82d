#include "dataset/images.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "util/atomic_file.h"
#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;
namespace {

// The formats BOP images come in: PNG, JPEG, TIFF (gray/). OpenCV picks its decoder from the
// file's first bytes, trying every codec it was built with; Debian's includes GDCM, whose DICOM
// reader aborts the process on a damaged file carrying DICOM's "DICM" mark (found by
// tests/fuzz). So only files that start as one of these formats reach cv::imdecode, which then
// picks that format's decoder (registered before GDCM's).
bool isSupportedImage(const std::vector<uchar>& bytes) {
  auto startsWith = [&](std::initializer_list<uchar> magic) {
    return bytes.size() >= magic.size() && std::equal(magic.begin(), magic.end(), bytes.begin());
  };
  return startsWith({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}) || startsWith({0xff, 0xd8, 0xff}) ||
         startsWith({'I', 'I', 0x2a, 0x00}) || startsWith({'M', 'M', 0x00, 0x2a});
}

cv::Mat readAnyImage(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(ErrorKind::kMissingFile, path, "", "image not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(ErrorKind::kUnreadable, path, "", "cannot open image");
  const std::vector<uchar> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!isSupportedImage(bytes)) throw DataError(ErrorKind::kBadImage, path, "", "not a PNG, JPEG or TIFF image");
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DataError(ErrorKind::kBadImage, path, "", std::string("cannot decode: ") + e.what());
  }
  if (image.empty()) throw DataError(ErrorKind::kBadImage, path, "", "cannot decode image (corrupt or not an image)");
  return image;
}

std::string describe(const cv::Mat& m) {
  const char* depth_names[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(depth_names[m.depth()]) + " with " + std::to_string(m.channels()) + " channel(s)";
}

void writeImage(const fs::path& path, const cv::Mat& image) {
  writeFileAtomicallyWith(path, [&](const fs::path& tmp) {
    // OpenCV picks the codec from the extension: keep the real one at the end of the name.
    const fs::path with_ext = tmp.string() + path.extension().string();
    bool ok = false;
    try {
      ok = cv::imwrite(with_ext.string(), image);
    } catch (const cv::Exception&) {
      ok = false;
    }
    std::error_code ec;
    if (ok) fs::rename(with_ext, tmp, ec);
    return ok && !ec;
  });
}

}  // namespace

void requireImageSize(const fs::path& path, const cv::Mat& image, int width, int height) {
  if (width > 0 && height > 0 && (image.cols != width || image.rows != height)) {
    throw DataError(ErrorKind::kBadImage, path, "",
                    "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                        ", expected " + std::to_string(width) + "x" + std::to_string(height));
  }
}

cv::Mat readColourImage(const fs::path& path) {
  cv::Mat image = readAnyImage(path);
  if (image.depth() != CV_8U) {
    throw DataError(ErrorKind::kBadImage, path, "", "colour image must be 8-bit, got " + describe(image));
  }
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

cv::Mat readDepthImage(const fs::path& path, double depth_scale) {
  const cv::Mat raw = readAnyImage(path);
  if (raw.depth() != CV_16U || raw.channels() != 1) {
    throw DataError(ErrorKind::kBadImage, path, "",
                    "depth image must be single-channel 16-bit, got " + describe(raw));
  }
  cv::Mat depth_mm;
  raw.convertTo(depth_mm, CV_32F, depth_scale);
  return depth_mm;
}

cv::Mat readMaskImage(const fs::path& path) {
  cv::Mat image = readAnyImage(path);
  if (image.depth() != CV_8U || image.channels() != 1) {
    throw DataError(ErrorKind::kBadImage, path, "", "mask must be single-channel 8-bit, got " + describe(image));
  }
  return image;
}

void writeColourImage(const fs::path& path, const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) {
    throw DataError(ErrorKind::kBadImage, path, "", "colour image to write must be 8-bit BGR, got " + describe(bgr));
  }
  writeImage(path, bgr);
}

void writeDepthImage(const fs::path& path, const cv::Mat& depth_mm, double depth_scale) {
  if (depth_mm.type() != CV_32FC1) {
    throw DataError(ErrorKind::kBadImage, path, "", "depth to write must be CV_32F millimetres, got " + describe(depth_mm));
  }
  cv::Mat raw(depth_mm.size(), CV_16UC1);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* src = depth_mm.ptr<float>(y);
    uint16_t* dst = raw.ptr<uint16_t>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      const double v = std::round(src[x] / depth_scale);
      if (!std::isfinite(src[x]) || v < 0.0 || v > 65535.0) {
        throw DataError(ErrorKind::kInvalidValue, path,
                        "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")",
                        "depth " + std::to_string(src[x]) + " mm does not fit 16 bits at scale " +
                            std::to_string(depth_scale));
      }
      dst[x] = static_cast<uint16_t>(v);
    }
  }
  writeImage(path, raw);
}

void writeMaskImage(const fs::path& path, const cv::Mat& mask) {
  if (mask.type() != CV_8UC1) {
    throw DataError(ErrorKind::kBadImage, path, "", "mask to write must be 8-bit single-channel, got " + describe(mask));
  }
  writeImage(path, mask);
}

}  // namespace lchf
