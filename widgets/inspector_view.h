#pragma once
// The inference inspector: for one frame's detection and a chosen iteration, four views kept
// in step (same zoom and pan) of the colour image with the iteration's hypotheses, the 2D Hough
// vote map with its peaks, the per-pixel foreground probability and the hypotheses' consensus
// and segmentation masks, each blended over the image with its own opacity; an iteration
// slider with play/pause; the hypotheses table. Every picture is made by the core functions
// the exports use (render/heat_map, render/hypothesis_overlay), so what is shown is the trace.
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "dataset/dataset.h"
#include "hypothesis_table.h"
#include "lchf/detect_frame.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;

namespace lchf::widgets {

class ImageView;

class InspectorView : public QWidget {
  Q_OBJECT
 public:
  QString timingText() const;  // what the timing line under the controls says
  explicit InspectorView(QWidget* parent = nullptr);

  // Shows `detection` of `frame`; keeps the iteration when it still exists, else the last.
  void setDetection(const Frame& frame, std::shared_ptr<const detector::FrameDetection> detection,
                    std::shared_ptr<const Dataset> dataset);
  void clear(const QString& message);
  bool hasDetection() const { return detection_ != nullptr; }
  const detector::FrameDetection* detection() const { return detection_.get(); }

  int iteration() const;
  int iterationCount() const;  // K + 1 (iterations 0..K)
  void setIteration(int iteration);
  int objectIndex() const;     // whose maps are shown
  void setObjectIndex(int index);
  void selectHypothesis(int row);  // -1: none
  int selectedHypothesis() const { return selected_; }
  void setOpacities(double votes, double foreground, double masks);
  void setPlaying(bool playing);
  bool isPlaying() const;

  // The trace entry shown for object `object_index` at the current iteration (nullptr if none).
  const detector::IterationTrace* shownTrace(int object_index) const;
  // Image pixel of a hypothesis's centre (its vote peak).
  static cv::Point2d peakOf(const detector::Hypothesis& h, const Intrinsics& k);

  ImageView* hypothesesView() const { return views_[0]; }
  ImageView* votesView() const { return views_[1]; }
  ImageView* foregroundView() const { return views_[2]; }
  ImageView* masksView() const { return views_[3]; }
  HypothesisTable* table() const { return table_; }
  QSlider* iterationSlider() const { return slider_; }
  // Depth, foreground probability and vote mass under a pixel, for the status bar.
  QString describePixel(QPoint pixel) const;

  // The pictures as the views show them (for tests and exports).
  cv::Mat votesImage() const;
  cv::Mat foregroundImage() const;
  cv::Mat masksImage() const;
  cv::Mat hypothesesImage() const;
  double votesOpacity() const;
  double foregroundOpacity() const;
  double masksOpacity() const;

 signals:
  void iterationShown(int iteration);
  void hypothesisSelected(int row);
  void hovered(QPoint pixel);

 private:
  void refresh();
  void refreshTable();
  void dropSelection();  // no row selected, and say so
  std::vector<const detector::Hypothesis*> shownHypotheses(int object_index) const;

  std::optional<Frame> frame_;
  std::shared_ptr<const detector::FrameDetection> detection_;
  std::shared_ptr<const Dataset> dataset_;
  int selected_ = -1;

  ImageView* views_[4] = {};
  QSlider* slider_ = nullptr;
  QLabel* iteration_label_ = nullptr;
  QLabel* timing_label_ = nullptr;  // where the shown object's detection spent its time
  QPushButton* play_ = nullptr;
  QTimer* play_timer_ = nullptr;
  QComboBox* object_ = nullptr;
  QSlider* opacity_[3] = {};
  QCheckBox* show_rejected_ = nullptr;
  HypothesisTable* table_ = nullptr;
  bool syncing_ = false;
};

}  // namespace lchf::widgets
