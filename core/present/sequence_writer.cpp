#include "present/sequence_writer.h"

#include <cstdio>
#include <stdexcept>
#include <system_error>

#include <opencv2/imgcodecs.hpp>

#include "util/error.h"

namespace lchf {
namespace fs = std::filesystem;

bool SequenceWriter::isVideoPath(const fs::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".avi" || ext == ".mp4";
}

SequenceWriter::SequenceWriter(const fs::path& path, double fps) : path_(path), fps_(fps) {
  if (!(fps > 0.0 && fps <= 240.0)) throw std::invalid_argument("frame rate must be in (0, 240] frames per second");
  video_ = isVideoPath(path);
  // The temporary sits beside the target so the final rename stays on one file system.
  temp_ = path.parent_path() / ("." + path.filename().string() + ".partial" + (video_ ? path.extension().string() : ""));
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    // Only an older sequence may be replaced, never a folder with anything else in it.
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      const std::string name = entry.path().filename().string();
      const bool ours = name.size() == 10 && name.ends_with(".png") && name.find_first_not_of("0123456789") == 6;
      if (!ours || video_) {
        throw DataError(ErrorKind::kWriteFailed, path, "", "the folder exists and holds other files than an image sequence");
      }
    }
  }
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path(), ec);
  fs::remove_all(temp_, ec);
  if (!video_ && !fs::create_directories(temp_, ec)) {
    throw DataError(ErrorKind::kWriteFailed, path, "", "cannot create the image-sequence folder: " + ec.message());
  }
}

SequenceWriter::~SequenceWriter() {
  if (finished_) return;
  if (writer_.isOpened()) writer_.release();
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void SequenceWriter::write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw DataError(ErrorKind::kBadImage, path_, "frame " + std::to_string(frames_), "frames must be 8-bit BGR images");
  if (frames_ == 0) {
    size_ = bgr.size();
    if (video_) {
      const int fourcc = path_.extension() == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                                     : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
      if (!writer_.open(temp_.string(), fourcc, fps_, size_, true)) {
        throw DataError(ErrorKind::kWriteFailed, path_, "", "OpenCV's VideoWriter cannot write this file (codec missing?)");
      }
    }
  } else if (bgr.size() != size_) {
    throw DataError(ErrorKind::kBadImage, path_, "frame " + std::to_string(frames_), "frame size differs from the first frame's");
  }
  if (video_) {
    writer_.write(bgr);
  } else {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", frames_);
    if (!cv::imwrite((temp_ / name).string(), bgr)) throw DataError(ErrorKind::kWriteFailed, temp_ / name, "", "cannot write the image");
  }
  ++frames_;
}

int SequenceWriter::finish() {
  if (finished_) return frames_;
  if (frames_ == 0) throw DataError(ErrorKind::kWriteFailed, path_, "", "no frames to write (no frame had depth?)");
  if (video_) writer_.release();
  std::error_code ec;
  if (video_) {
    fs::rename(temp_, path_, ec);  // replaces an older file atomically
  } else {
    // A folder cannot be replaced in one step: the old one steps aside until the new one is in.
    const fs::path old = path_.string() + ".old";
    fs::remove_all(old, ec);
    const bool had_old = fs::exists(path_);
    if (had_old) fs::rename(path_, old, ec);
    if (!ec) fs::rename(temp_, path_, ec);
    if (ec && had_old) {
      std::error_code restore;
      fs::rename(old, path_, restore);
    } else if (had_old) {
      fs::remove_all(old, ec);
      ec.clear();
    }
  }
  if (ec) throw DataError(ErrorKind::kWriteFailed, path_, "", "cannot move the finished sequence into place: " + ec.message());
  finished_ = true;
  return frames_;
}

}  // namespace lchf
