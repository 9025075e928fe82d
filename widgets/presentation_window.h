#pragma once
// Presentation mode: full-screen playback of a sequence of frames with their detections
// overlaid, no tool panels. Keys: Space play/pause, Left/Right step, +/- frame rate, L layout,
// F full screen on/off, Esc close. The pictures come from core's composePresentationFrame, the
// same function the video export uses.
#include <QWidget>
#include <memory>
#include <vector>

#include "lchf/detect_frame.h"
#include "present/presentation_frame.h"

class QTimer;

namespace lchf::widgets {

class ImageView;

struct PresentationItem {
  Frame frame;
  std::shared_ptr<const detector::FrameDetection> detection;
};

class PresentationWindow : public QWidget {
  Q_OBJECT
 public:
  PresentationWindow(std::vector<PresentationItem> items, detector::ModelLookup models, std::vector<int> object_ids,
                     PresentationOptions options, double fps, QWidget* parent = nullptr);

  int index() const { return index_; }
  int frameCount() const { return static_cast<int>(items_.size()); }
  double fps() const { return fps_; }
  bool isPlaying() const;
  const PresentationOptions& options() const { return options_; }
  const QImage& shownImage() const;
  void showIndex(int index);
  void setPlaying(bool playing);

 protected:
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void setFps(double fps);

  std::vector<PresentationItem> items_;
  detector::ModelLookup models_;
  std::vector<int> object_ids_;
  PresentationOptions options_;
  double fps_;
  int index_ = -1;
  ImageView* view_ = nullptr;
  QTimer* timer_ = nullptr;
};

}  // namespace lchf::widgets
