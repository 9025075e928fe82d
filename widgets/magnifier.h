#pragma once
// A magnifying glass for precise clicks: the pixels around the cursor at a large zoom, without
// smoothing, with a cross hair on the exact (sub-pixel) position the click would take.
#include <QImage>
#include <QPointF>
#include <QWidget>

namespace lchf::widgets {

class Magnifier : public QWidget {
  Q_OBJECT
 public:
  explicit Magnifier(QWidget* parent = nullptr);

  void setSource(const QImage& image);
  // OpenCV convention: integer coordinates at pixel centres.
  void setCentre(QPointF image_position);
  QPointF centre() const { return centre_; }
  void setRadius(int pixels) { radius_ = std::max(2, pixels); update(); }
  QSize sizeHint() const override { return {180, 180}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage source_;
  QPointF centre_{-1.0, -1.0};
  int radius_ = 10;  // source pixels either side of the centre
};

}  // namespace lchf::widgets
