#include "magnifier.h"

#include <QPainter>
#include <cmath>

namespace lchf::widgets {

Magnifier::Magnifier(QWidget* parent) : QWidget(parent) {
  setMinimumSize(120, 120);
  setToolTip("Magnified pixels under the cursor; the cross is where a click lands");
}

void Magnifier::setSource(const QImage& image) {
  source_ = image;
  update();
}

void Magnifier::setCentre(QPointF image_position) {
  centre_ = image_position;
  update();
}

void Magnifier::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(20, 20, 24));
  if (source_.isNull() || centre_.x() < -0.5 || centre_.y() < -0.5 || centre_.x() > source_.width() - 0.5 ||
      centre_.y() > source_.height() - 0.5) {
    painter.setPen(QColor(150, 150, 150));
    painter.drawText(rect(), Qt::AlignCenter, "magnifier");
    return;
  }
  const int side = std::min(width(), height());
  const double zoom = side / (2.0 * radius_ + 1.0);
  // Pixel centres at integer coordinates: pixel u covers [u - 0.5, u + 0.5).
  const QPointF top_left_in_image = centre_ - QPointF(radius_ + 0.5, radius_ + 0.5);
  const QPointF origin(width() / 2.0 - (centre_.x() - top_left_in_image.x()) * zoom,
                       height() / 2.0 - (centre_.y() - top_left_in_image.y()) * zoom);
  const int u0 = std::max(0, static_cast<int>(std::floor(top_left_in_image.x() + 0.5)));
  const int v0 = std::max(0, static_cast<int>(std::floor(top_left_in_image.y() + 0.5)));
  const int u1 = std::min(source_.width() - 1, u0 + 2 * radius_ + 2);
  const int v1 = std::min(source_.height() - 1, v0 + 2 * radius_ + 2);
  painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
  const QRect source_rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  const QRectF target(origin.x() + (u0 - 0.5 - top_left_in_image.x()) * zoom,
                      origin.y() + (v0 - 0.5 - top_left_in_image.y()) * zoom, source_rect.width() * zoom,
                      source_rect.height() * zoom);
  painter.drawImage(target, source_, source_rect);
  // The cross hair, open at the centre so the pixel there stays visible: a dark halo, then cyan.
  const QPointF c(width() / 2.0, height() / 2.0);
  for (const QPen& pen : {QPen(QColor(0, 0, 0, 200), 3), QPen(QColor(0, 255, 255), 1)}) {
    painter.setPen(pen);
    painter.drawLine(c - QPointF(side / 2.0, 0), c - QPointF(4, 0));
    painter.drawLine(c + QPointF(4, 0), c + QPointF(side / 2.0, 0));
    painter.drawLine(c - QPointF(0, side / 2.0), c - QPointF(0, 4));
    painter.drawLine(c + QPointF(0, 4), c + QPointF(0, side / 2.0));
  }
  painter.setPen(Qt::white);
  painter.drawText(rect().adjusted(4, 2, -4, -2), Qt::AlignLeft | Qt::AlignBottom,
                   QString("(%1, %2)").arg(centre_.x(), 0, 'f', 1).arg(centre_.y(), 0, 'f', 1));
}

}  // namespace lchf::widgets
