#include "image_view.h"

#include <QContextMenuEvent>
#include <QFileDialog>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <cmath>

namespace lchf::widgets {

ImageView::ImageView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 120);
  setMouseTracking(true);
  setAutoFillBackground(false);
}

QImage ImageView::fromBgr(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  QImage image(bgr.data, bgr.cols, bgr.rows, static_cast<qsizetype>(bgr.step), QImage::Format_BGR888);
  return image.copy();
}

void ImageView::setImage(const QImage& image) {
  const bool size_changed = image.size() != image_.size();
  image_ = image;
  placeholder_.clear();
  if (size_changed || fitted_) fitToView();
  update();
}

void ImageView::setLegend(const QImage& colour_bar, double low, double high, const QString& unit, int decimals) {
  legend_decimals_ = decimals;
  legend_ = colour_bar;
  legend_low_ = low;
  legend_high_ = high;
  legend_unit_ = unit;
  update();
}

void ImageView::setPlaceholder(const QString& text) {
  image_ = QImage();
  legend_ = QImage();
  placeholder_ = text;
  update();
}

void ImageView::fitToView() {
  fitted_ = true;
  if (image_.isNull()) return;
  scale_ = std::min(width() / double(image_.width()), height() / double(image_.height()));
  offset_ = QPointF((width() - scale_ * image_.width()) / 2.0, (height() - scale_ * image_.height()) / 2.0);
  update();
  emit viewChanged(scale_, offset_, true);
}

void ImageView::setViewTransform(double scale, QPointF offset, bool fitted) {
  if (fitted) {
    if (!fitted_ || image_.isNull()) fitToView();  // each view fits its own size
    fitted_ = true;
    return;
  }
  if (scale == scale_ && offset == offset_ && !fitted_) return;
  scale_ = scale;
  offset_ = offset;
  fitted_ = false;
  update();
}

QPoint ImageView::imagePixelAt(QPointF widget_pos) const {
  const QPointF p = toImage(widget_pos);
  return QPoint(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

QPointF ImageView::widgetPosOf(QPointF image_pixel) const { return offset_ + (image_pixel + QPointF(0.5, 0.5)) * scale_; }

QPointF ImageView::imagePositionAt(QPointF widget_pos) const { return toImage(widget_pos) - QPointF(0.5, 0.5); }

QPointF ImageView::widgetPosOfPosition(QPointF image_position) const { return widgetPosOf(image_position); }

void ImageView::contextMenuEvent(QContextMenuEvent* event) {
  if (image_.isNull()) return;
  QMenu menu(this);
  menu.addAction("Save Image as PNG...", this, [this] {
    QString file = QFileDialog::getSaveFileName(this, "Save Image", "view.png", "PNG images (*.png)");
    if (file.isEmpty()) return;
    if (!file.endsWith(".png", Qt::CaseInsensitive)) file += ".png";
    if (!image_.save(file, "PNG")) QMessageBox::warning(this, "LCHF Studio", "Could not write " + file);
  });
  menu.exec(event->globalPos());
}

QPointF ImageView::toImage(const QPointF& p) const { return (p - offset_) / scale_; }

void ImageView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(30, 32, 36));
  if (image_.isNull()) {
    painter.setPen(QColor(180, 180, 180));
    painter.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, placeholder_);
    return;
  }
  painter.setRenderHint(QPainter::SmoothPixmapTransform, scale_ < 1.0);
  painter.drawImage(QRectF(offset_, QSizeF(image_.width() * scale_, image_.height() * scale_)), image_);
  if (!legend_.isNull()) {
    const int bar_w = 14, bar_h = std::max(60, height() / 2);
    const QRect bar(width() - bar_w - 58, (height() - bar_h) / 2, bar_w, bar_h);
    painter.fillRect(bar.adjusted(-4, -18, 56, 18), QColor(0, 0, 0, 150));
    // The bar image runs from low (row 0) to high (last row); draw high at the top.
    painter.drawImage(bar, legend_.mirrored(false, true));
    painter.setPen(Qt::white);
    QFont font = painter.font();
    font.setPointSizeF(8.0);
    painter.setFont(font);
    for (int i = 0; i <= 4; ++i) {
      const double v = legend_low_ + (legend_high_ - legend_low_) * i / 4.0;
      const int y = bar.bottom() - (bar.height() - 1) * i / 4;
      painter.drawLine(bar.right() + 1, y, bar.right() + 4, y);
      painter.drawText(bar.right() + 6, y + 4, QString::number(v, 'f', legend_decimals_));
    }
    painter.drawText(bar.left() - 2, bar.top() - 6, legend_unit_);
  }
}

void ImageView::wheelEvent(QWheelEvent* event) {
  if (image_.isNull()) return;
  const double factor = std::pow(1.0015, event->angleDelta().y());
  const QPointF anchor = event->position();
  const QPointF at = toImage(anchor);
  scale_ = std::clamp(scale_ * factor, 0.05, 64.0);
  offset_ = anchor - at * scale_;
  fitted_ = false;
  update();
  emit viewChanged(scale_, offset_, false);
}

void ImageView::mousePressEvent(QMouseEvent* event) {
  drag_start_ = event->position();
  drag_offset_ = offset_;
}

void ImageView::mouseMoveEvent(QMouseEvent* event) {
  if (event->buttons() & (Qt::LeftButton | Qt::MiddleButton)) {
    offset_ = drag_offset_ + (event->position() - drag_start_);
    fitted_ = false;
    update();
    emit viewChanged(scale_, offset_, false);
  }
  emit hovered(imagePixelAt(event->position()));
  emit hoveredAt(imagePositionAt(event->position()));
}

void ImageView::mouseReleaseEvent(QMouseEvent* event) {
  if ((event->position() - drag_start_).manhattanLength() < 3.0) {
    emit clicked(imagePixelAt(event->position()), event->button());
    emit clickedAt(imagePositionAt(event->position()), event->button(), event->modifiers());
  }
}

void ImageView::mouseDoubleClickEvent(QMouseEvent*) { fitToView(); }

void ImageView::resizeEvent(QResizeEvent*) {
  if (fitted_) fitToView();
}

}  // namespace lchf::widgets
