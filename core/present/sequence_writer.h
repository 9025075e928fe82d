#pragma once
// Writes a presentation as a video file (OpenCV VideoWriter: .avi with Motion-JPEG, .mp4 with
// MPEG-4 part 2, both available without any Qt library) or as a numbered PNG sequence (a path
// without a video extension is a folder). Nothing half-written survives: frames go to a
// temporary file or folder that finish() renames into place; a writer destroyed before
// finish() (cancelled, failed) removes it.
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace lchf {

class SequenceWriter {
 public:
  // Throws DataError (kWriteFailed) naming the path when it cannot be opened, and
  // std::invalid_argument for fps outside (0, 240].
  SequenceWriter(const std::filesystem::path& path, double fps);
  ~SequenceWriter();
  SequenceWriter(const SequenceWriter&) = delete;
  SequenceWriter& operator=(const SequenceWriter&) = delete;

  // Every frame must be CV_8UC3 of the first frame's size (DataError kBadImage otherwise).
  void write(const cv::Mat& bgr);
  // Closes and moves the result into place (replacing an older one). Returns frames written.
  int finish();

  bool isVideo() const { return video_; }
  static bool isVideoPath(const std::filesystem::path& path);

 private:
  std::filesystem::path path_, temp_;
  double fps_;
  bool video_ = false, finished_ = false;
  cv::VideoWriter writer_;
  cv::Size size_;
  int frames_ = 0;
};

}  // namespace lchf
