#include "inspector_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QSplitter>
#include <QTimer>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "image_view.h"
#include "render/heat_map.h"
#include "render/hypothesis_overlay.h"
#include "render/overlay.h"

namespace lchf::widgets {
namespace {

QImage infernoBar(int height) {
  cv::Mat ramp(height, 1, CV_32F);
  for (int i = 0; i < height; ++i) ramp.at<float>(i) = static_cast<float>(i);
  return ImageView::fromBgr(colouriseHeat(ramp, height - 1));
}

QSlider* opacitySlider(int percent, const QString& tip) {
  auto* s = new QSlider(Qt::Horizontal);
  s->setRange(0, 100);
  s->setValue(percent);
  s->setMaximumWidth(90);
  s->setToolTip(tip);
  return s;
}

QWidget* titled(const QString& title, QWidget* view) {
  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(1);
  auto* label = new QLabel(title);
  label->setStyleSheet("font-weight: bold");
  layout->addWidget(label);
  layout->addWidget(view, 1);
  return box;
}

}  // namespace

InspectorView::InspectorView(QWidget* parent) : QWidget(parent) {
  for (auto*& v : views_) v = new ImageView;
  views_[0]->setToolTip("Colour image with the iteration's hypotheses: filled = valid, grey outline = rejected");
  views_[1]->setToolTip("2D Hough vote map (smoothed vote mass), its peaks ringed");
  views_[2]->setToolTip("Per-pixel foreground probability: mean p_fg of the leaves the pixel's patch reached");
  views_[3]->setToolTip("Consensus patches of each hypothesis (filled) and final segmentation masks (outlined)");
  slider_ = new QSlider(Qt::Horizontal);
  slider_->setRange(0, 0);
  slider_->setToolTip("Iteration (0 .. K; K is the final vote). [ and ] step, P plays");
  iteration_label_ = new QLabel("-");
  iteration_label_->setMinimumWidth(60);
  timing_label_ = new QLabel;
  timing_label_->setToolTip("Time of the shown object's detection by stage (DetectionResult::stages)");
  play_ = new QPushButton("Play");
  play_->setCheckable(true);
  play_->setToolTip("Step through the iterations (P)");
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(600);
  object_ = new QComboBox;
  object_->setToolTip("Object whose vote, foreground and mask maps are shown");
  opacity_[0] = opacitySlider(70, "Opacity of the vote map over the colour image");
  opacity_[1] = opacitySlider(70, "Opacity of the foreground probability over the colour image");
  opacity_[2] = opacitySlider(60, "Opacity of the masks over the colour image");
  show_rejected_ = new QCheckBox("Rejected");
  show_rejected_->setChecked(true);
  show_rejected_->setToolTip("Also draw hypotheses below the validity threshold (grey outlines)");

  auto* controls = new QHBoxLayout;
  controls->addWidget(new QLabel("Iteration"));
  controls->addWidget(slider_, 1);
  controls->addWidget(iteration_label_);
  controls->addWidget(play_);
  auto* looks = new QHBoxLayout;
  looks->addWidget(new QLabel("Maps of"));
  looks->addWidget(object_);
  looks->addWidget(new QLabel("Votes"));
  looks->addWidget(opacity_[0]);
  looks->addWidget(new QLabel("Foreground"));
  looks->addWidget(opacity_[1]);
  looks->addWidget(new QLabel("Masks"));
  looks->addWidget(opacity_[2]);
  looks->addWidget(show_rejected_);
  looks->addWidget(timing_label_, 1);

  auto* grid_widget = new QWidget;
  auto* grid = new QGridLayout(grid_widget);
  grid->setContentsMargins(0, 0, 0, 0);
  grid->addWidget(titled("Hypotheses", views_[0]), 0, 0);
  grid->addWidget(titled("Hough votes", views_[1]), 0, 1);
  grid->addWidget(titled("Foreground probability", views_[2]), 1, 0);
  grid->addWidget(titled("Consensus / segmentation", views_[3]), 1, 1);
  table_ = new HypothesisTable;
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(grid_widget);
  split->addWidget(table_);
  split->setSizes({700, 180});
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  looks->addStretch(1);
  layout->addLayout(controls);
  layout->addLayout(looks);
  layout->addWidget(split, 1);

  // Same zoom and pan everywhere: a change in one view is pushed to the others.
  for (ImageView* v : views_) {
    connect(v, &ImageView::viewChanged, this, [this, v](double scale, QPointF offset, bool fitted) {
      if (syncing_) return;
      syncing_ = true;
      for (ImageView* other : views_)
        if (other != v) other->setViewTransform(scale, offset, fitted);
      syncing_ = false;
    });
    connect(v, &ImageView::hovered, this, &InspectorView::hovered);
  }
  connect(slider_, &QSlider::valueChanged, this, [this] {
    // Hypotheses are localised anew every iteration: row k is another hypothesis now.
    dropSelection();
    refresh();
  });
  connect(object_, &QComboBox::currentIndexChanged, this, [this] { refresh(); });
  for (QSlider* s : opacity_) connect(s, &QSlider::valueChanged, this, [this] { refresh(); });
  connect(show_rejected_, &QCheckBox::toggled, this, [this] { refresh(); });
  connect(table_, &HypothesisTable::rowSelected, this, [this](int row) {
    selected_ = row;
    refresh();
    emit hypothesisSelected(row);
  });
  connect(play_, &QPushButton::toggled, this, &InspectorView::setPlaying);
  connect(play_timer_, &QTimer::timeout, this, [this] {
    if (iteration() >= iterationCount() - 1) {
      setPlaying(false);
      return;
    }
    setIteration(iteration() + 1);
  });
  clear("Train or load a forest, then Detect (Ctrl+D)");
}

void InspectorView::dropSelection() {
  if (selected_ < 0) return;
  selected_ = -1;
  table_->blockSignals(true);
  table_->clearSelection();
  table_->blockSignals(false);
  emit hypothesisSelected(-1);
}

void InspectorView::clear(const QString& message) {
  detection_.reset();
  frame_.reset();
  selected_ = -1;
  for (ImageView* v : views_) v->setPlaceholder(message);
  table_->setRows({}, false);
  slider_->setRange(0, 0);
  iteration_label_->setText("-");
}

void InspectorView::setDetection(const Frame& frame, std::shared_ptr<const detector::FrameDetection> detection,
                                 std::shared_ptr<const Dataset> dataset) {
  const int keep_iteration = iteration();
  const int keep_object = objectIndex();
  frame_ = frame;
  detection_ = std::move(detection);
  dataset_ = std::move(dataset);
  dropSelection();
  object_->blockSignals(true);
  object_->clear();
  for (const auto& o : detection_->objects) object_->addItem(QString("obj %1").arg(o.obj_id));
  object_->setCurrentIndex(std::clamp(keep_object, 0, std::max(0, object_->count() - 1)));
  object_->blockSignals(false);
  int count = 0;
  for (const auto& o : detection_->objects) count = std::max(count, static_cast<int>(o.result.trace.size()));
  slider_->blockSignals(true);
  slider_->setRange(0, std::max(0, count - 1));
  slider_->setValue(keep_iteration <= count - 1 && keep_iteration >= 0 ? keep_iteration : count - 1);
  slider_->blockSignals(false);
  table_->clearSelection();
  refresh();
}

int InspectorView::iteration() const { return slider_->value(); }
int InspectorView::iterationCount() const { return detection_ ? slider_->maximum() + 1 : 0; }
void InspectorView::setIteration(int iteration) { slider_->setValue(std::clamp(iteration, 0, slider_->maximum())); }
int InspectorView::objectIndex() const { return std::max(0, object_->currentIndex()); }
void InspectorView::setObjectIndex(int index) { object_->setCurrentIndex(index); }
void InspectorView::setOpacities(double votes, double foreground, double masks) {
  const double values[3] = {votes, foreground, masks};
  for (int i = 0; i < 3; ++i) opacity_[i]->setValue(static_cast<int>(std::lround(values[i] * 100.0)));
}
double InspectorView::votesOpacity() const { return opacity_[0]->value() / 100.0; }
double InspectorView::foregroundOpacity() const { return opacity_[1]->value() / 100.0; }
double InspectorView::masksOpacity() const { return opacity_[2]->value() / 100.0; }

void InspectorView::selectHypothesis(int row) {
  if (row < 0 || row >= table_->rowCount()) {
    table_->clearSelection();
  } else {
    table_->selectRow(row);
  }
}

void InspectorView::setPlaying(bool playing) {
  if (playing && detection_ && iteration() >= iterationCount() - 1) setIteration(0);
  play_->blockSignals(true);
  play_->setChecked(playing);
  play_->setText(playing ? "Pause" : "Play");
  play_->blockSignals(false);
  if (playing) {
    play_timer_->start();
  } else {
    play_timer_->stop();
  }
}

bool InspectorView::isPlaying() const { return play_timer_->isActive(); }

const detector::IterationTrace* InspectorView::shownTrace(int object_index) const {
  if (!detection_ || object_index < 0 || object_index >= static_cast<int>(detection_->objects.size())) return nullptr;
  const auto& trace = detection_->objects[object_index].result.trace;
  if (trace.empty()) return nullptr;
  return &trace[std::min<size_t>(iteration(), trace.size() - 1)];
}

std::vector<const detector::Hypothesis*> InspectorView::shownHypotheses(int object_index) const {
  std::vector<const detector::Hypothesis*> out;
  if (const auto* t = shownTrace(object_index)) {
    for (const auto& h : t->hypotheses) out.push_back(&h);
  }
  return out;
}

cv::Point2d InspectorView::peakOf(const detector::Hypothesis& h, const Intrinsics& k) {
  const Eigen::Vector2d p = k.project(h.centre_in_cam);
  return {p.x(), p.y()};
}

cv::Mat InspectorView::hypothesesImage() const {
  std::vector<HypothesisDrawing> drawings;
  std::vector<std::shared_ptr<const ObjectModel>> models;
  const std::vector<int> ids = dataset_->objectIds();
  for (size_t r = 0; r < table_->rows().size(); ++r) {
    const HypothesisRow& row = table_->rows()[r];
    const detector::Hypothesis& h = *row.hypothesis;
    if (!dataset_->modelsInfo().count(h.obj_id)) continue;
    models.push_back(dataset_->model(h.obj_id));
    char label[48];
    std::snprintf(label, sizeof label, "obj %d  %.2f", h.obj_id, h.score);
    drawings.push_back({models.back().get(), h.cam_from_model, objectColour(ids, h.obj_id), h.valid,
                        static_cast<int>(r) == selected_, label});
  }
  HypothesisStyle style;
  style.rejected = show_rejected_->isChecked();
  return drawHypotheses(frame_->colour, frame_->camera.intrinsics, drawings, style);
}

cv::Mat InspectorView::votesImage() const {
  const auto* t = shownTrace(objectIndex());
  if (t == nullptr || t->vote_map.size() != frame_->colour.size()) return frame_->colour.clone();
  cv::Mat out = blendOver(frame_->colour, colouriseHeat(t->vote_map, mapMaximum(t->vote_map)), votesOpacity());
  std::vector<cv::Point2d> peaks;
  int highlighted = -1;
  for (size_t i = 0; i < t->hypotheses.size(); ++i) {
    peaks.push_back(peakOf(t->hypotheses[i], frame_->camera.intrinsics));
    if (selected_ >= 0 && table_->rows()[selected_].object_index == objectIndex() &&
        table_->rows()[selected_].hypothesis_index == static_cast<int>(i)) {
      highlighted = static_cast<int>(i);
    }
  }
  markPoints(out, peaks, highlighted);
  return out;
}

cv::Mat InspectorView::foregroundImage() const {
  const auto* t = shownTrace(objectIndex());
  if (t == nullptr || t->foreground_probability.size() != frame_->colour.size()) return frame_->colour.clone();
  return blendOver(frame_->colour, colouriseHeat(t->foreground_probability, 1.0), foregroundOpacity());
}

cv::Mat InspectorView::masksImage() const {
  cv::Mat out = frame_->colour.clone();
  const std::vector<int> ids = dataset_->objectIds();
  const double alpha = masksOpacity();
  for (size_t r = 0; r < table_->rows().size(); ++r) {
    const detector::Hypothesis& h = *table_->rows()[r].hypothesis;
    const bool highlighted = static_cast<int>(r) == selected_;
    const cv::Vec3b c = highlighted ? cv::Vec3b(255, 255, 255) : objectColour(ids, h.obj_id);
    if (!h.consensus_mask.empty() && h.consensus_mask.size() == out.size()) {
      cv::Mat tinted = out.clone();
      tinted.setTo(cv::Scalar(c[0], c[1], c[2]), h.consensus_mask);
      cv::addWeighted(tinted, alpha, out, 1.0 - alpha, 0.0, out);
    }
    if (!h.segmentation.empty() && h.segmentation.size() == out.size()) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(h.segmentation.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(out, contours, -1, cv::Scalar(c[0], c[1], c[2]), highlighted ? 3 : 1, cv::LINE_AA);
    }
  }
  return out;
}

void InspectorView::refreshTable() {
  std::vector<const std::vector<detector::Hypothesis>*> per_object;
  static const std::vector<detector::Hypothesis> kNone;
  for (size_t k = 0; k < detection_->objects.size(); ++k) {
    const auto* t = shownTrace(static_cast<int>(k));
    per_object.push_back(t ? &t->hypotheses : &kNone);
  }
  table_->setRows(hypothesisRows(per_object, *frame_, *dataset_), !frame_->gt.empty());
  if (selected_ >= table_->rowCount()) dropSelection();
}

void InspectorView::refresh() {
  if (!detection_ || !frame_) return;
  refreshTable();
  views_[0]->setImage(ImageView::fromBgr(hypothesesImage()));
  views_[1]->setImage(ImageView::fromBgr(votesImage()));
  views_[2]->setImage(ImageView::fromBgr(foregroundImage()));
  views_[3]->setImage(ImageView::fromBgr(masksImage()));
  static const QImage bar = infernoBar(256);
  const auto* t = shownTrace(objectIndex());
  views_[1]->setLegend(bar, 0.0, t ? mapMaximum(t->vote_map) : 0.0, "votes", 2);
  views_[2]->setLegend(bar, 0.0, 1.0, "p_fg", 2);
  const int last = iterationCount() - 1;
  iteration_label_->setText(iteration() == last ? QString("%1 / %2 final").arg(iteration()).arg(last)
                                                : QString("%1 / %2").arg(iteration()).arg(last));
  timing_label_->setText(timingText());
  emit iterationShown(iteration());
}

QString InspectorView::timingText() const {
  if (!detection_ || objectIndex() >= static_cast<int>(detection_->objects.size())) return {};
  const detector::DetectionResult& r = detection_->objects[objectIndex()].result;
  const detector::StageSeconds& s = r.stages;
  return QString("%1 ms: descent %2, voting %3, localisation %4, verification %5, labelling %6, segmentation %7")
      .arg(r.seconds * 1e3, 0, 'f', 0)
      .arg(s.descent * 1e3, 0, 'f', 0)
      .arg(s.voting * 1e3, 0, 'f', 0)
      .arg(s.localisation * 1e3, 0, 'f', 0)
      .arg(s.verification * 1e3, 0, 'f', 0)
      .arg(s.labelling * 1e3, 0, 'f', 0)
      .arg(s.refinement * 1e3, 0, 'f', 0);
}

QString InspectorView::describePixel(QPoint p) const {
  if (!frame_ || p.x() < 0 || p.y() < 0 || p.x() >= frame_->colour.cols || p.y() >= frame_->colour.rows) return {};
  QString text = QString("pixel (%1, %2)").arg(p.x()).arg(p.y());
  if (frame_->hasDepth() && p.x() < frame_->depth_mm.cols && p.y() < frame_->depth_mm.rows) {
    text += QString("  depth %1 mm").arg(frame_->depth_mm.at<float>(p.y(), p.x()), 0, 'f', 1);
  }
  // The maps are depth-sized; check each one's own bounds.
  const auto inside = [&](const cv::Mat& m) { return !m.empty() && p.x() < m.cols && p.y() < m.rows; };
  if (const auto* t = shownTrace(objectIndex())) {
    if (inside(t->foreground_probability)) text += QString("  p_fg %1").arg(t->foreground_probability.at<float>(p.y(), p.x()), 0, 'f', 3);
    if (inside(t->vote_map)) text += QString("  votes %1").arg(t->vote_map.at<float>(p.y(), p.x()), 0, 'f', 3);
  }
  return text;
}

}  // namespace lchf::widgets
