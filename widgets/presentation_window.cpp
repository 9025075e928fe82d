#include "presentation_window.h"

#include <QKeyEvent>
#include <QTimer>
#include <QVBoxLayout>

#include "image_view.h"

namespace lchf::widgets {

PresentationWindow::PresentationWindow(std::vector<PresentationItem> items, detector::ModelLookup models,
                                       std::vector<int> object_ids, PresentationOptions options, double fps, QWidget* parent)
    : QWidget(parent, Qt::Window),
      items_(std::move(items)),
      models_(std::move(models)),
      object_ids_(std::move(object_ids)),
      options_(options),
      fps_(fps) {
  setWindowTitle("LCHF Studio - Presentation");
  setAttribute(Qt::WA_DeleteOnClose);
  setStyleSheet("background: black");
  view_ = new ImageView;
  view_->setPlaceholder("No frames to present");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(view_);
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, [this] { showIndex((index_ + 1) % std::max(1, frameCount())); });
  setFps(fps);
  setToolTip("Space play/pause, Left/Right step, +/- frame rate, L layout, F full screen, Esc close");
  if (!items_.empty()) showIndex(0);
}

bool PresentationWindow::isPlaying() const { return timer_->isActive(); }
const QImage& PresentationWindow::shownImage() const { return view_->image(); }

void PresentationWindow::showIndex(int index) {
  if (items_.empty()) return;
  index_ = std::clamp(index, 0, frameCount() - 1);
  const PresentationItem& item = items_[index_];
  view_->setImage(ImageView::fromBgr(composePresentationFrame(item.frame, *item.detection, models_, object_ids_, options_)));
}

void PresentationWindow::setPlaying(bool playing) {
  if (playing) {
    timer_->start();
  } else {
    timer_->stop();
  }
}

void PresentationWindow::setFps(double fps) {
  fps_ = std::clamp(fps, 0.5, 60.0);
  timer_->setInterval(static_cast<int>(std::lround(1000.0 / fps_)));
}

void PresentationWindow::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Space: setPlaying(!isPlaying()); break;
    case Qt::Key_Right: showIndex(index_ + 1); break;
    case Qt::Key_Left: showIndex(index_ - 1); break;
    case Qt::Key_Plus:
    case Qt::Key_Equal: setFps(fps_ * 1.5); break;
    case Qt::Key_Minus: setFps(fps_ / 1.5); break;
    case Qt::Key_L:
      options_.layout = static_cast<PresentationLayout>((static_cast<int>(options_.layout) + 1) % 3);
      showIndex(index_);
      break;
    case Qt::Key_F: isFullScreen() ? showNormal() : showFullScreen(); break;
    case Qt::Key_Escape: close(); break;
    default: QWidget::keyPressEvent(event); return;
  }
  event->accept();
}

}  // namespace lchf::widgets
