#pragma once
// A 2D image view with zoom (wheel, about the cursor) and pan (drag); double-click fits the
// image to the view again; the context menu saves the shown picture as PNG. An optional colour legend (for false-colour depth) is drawn on top.
#include <QImage>
#include <QWidget>
#include <opencv2/core.hpp>

namespace lchf::widgets {

class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);

  void setImage(const QImage& image);
  const QImage& image() const { return image_; }
  // A vertical colour bar from `low` to `high` labelled in `unit`; an empty bar hides it.
  void setLegend(const QImage& colour_bar, double low, double high, const QString& unit, int decimals = 0);
  void setPlaceholder(const QString& text);
  void fitToView();
  // The view transform: widget position = offset + scale x image position. Views that show
  // pictures of one image keep each other in step through viewChanged/setViewTransform.
  double viewScale() const { return scale_; }
  QPointF viewOffset() const { return offset_; }
  void setViewTransform(double scale, QPointF offset, bool fitted);
  // Image pixel under a widget position (pixel u covers [u, u + 1)).
  QPoint imagePixelAt(QPointF widget_pos) const;
  // Widget position of an image pixel's centre.
  QPointF widgetPosOf(QPointF image_pixel) const;
  // Sub-pixel image position (OpenCV convention) under a widget position, and back.
  QPointF imagePositionAt(QPointF widget_pos) const;
  QPointF widgetPosOfPosition(QPointF image_position) const;

  static QImage fromBgr(const cv::Mat& bgr);  // deep copy

 signals:
  void hovered(QPoint image_pixel);
  void viewChanged(double scale, QPointF offset, bool fitted);
  void clicked(QPoint image_pixel, Qt::MouseButton button);  // press and release without a drag
  // The same click at sub-pixel precision, in the OpenCV convention (integer coordinates at
  // pixel centres), with the keyboard modifiers held.
  void clickedAt(QPointF image_position, Qt::MouseButton button, Qt::KeyboardModifiers modifiers);
  void hoveredAt(QPointF image_position);  // sub-pixel, OpenCV convention

 protected:
  void paintEvent(QPaintEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  QPointF toImage(const QPointF& widget_pos) const;

  QImage image_;
  QImage legend_;
  double legend_low_ = 0.0, legend_high_ = 0.0;
  QString legend_unit_;
  int legend_decimals_ = 0;
  QString placeholder_;
  double scale_ = 1.0;
  QPointF offset_;  // widget position of image pixel (0, 0)'s top-left corner
  bool fitted_ = true;
  QPointF drag_start_;
  QPointF drag_offset_;
};

}  // namespace lchf::widgets
