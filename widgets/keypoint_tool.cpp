// The Keypoints tab (keypoint_tool.h).
#include "keypoint_tool.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "annotation/keypoint_lift.h"
#include "annotation/project_registration.h"
#include "annotation/registration_icp.h"
#include "annotation_session.h"
#include "table_cell.h"

namespace lchf::widgets {
namespace {

QString mm(double value) { return QString::number(value, 'f', 2); }

QTableWidget* makeTable(const QStringList& headers, const QString& tooltip) {
  auto* table = new QTableWidget(0, static_cast<int>(headers.size()));
  table->setHorizontalHeaderLabels(headers);
  table->verticalHeader()->setVisible(false);
  table->setSelectionBehavior(QAbstractItemView::SelectRows);
  table->setSelectionMode(QAbstractItemView::SingleSelection);
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table->horizontalHeader()->setStretchLastSection(true);
  table->setToolTip(tooltip);
  return table;
}

}  // namespace

KeypointTool::KeypointTool(AnnotationContext& context, QWidget* parent) : QWidget(parent), context_(context) {
  auto* layout = new QVBoxLayout(this);
  active_label_ = new QLabel;
  auto* buttons = new QHBoxLayout;
  auto* new_button = new QPushButton("New Keypoint (N)");
  new_button->setToolTip("The next click starts a new keypoint");
  auto* remove_button = new QPushButton("Remove From Frame");
  remove_button->setToolTip("Removes the selected keypoint's click in this frame (or shift+click it)");
  auto* reference_button = new QPushButton("Reference = This Frame");
  reference_button->setToolTip("This frame's camera defines the world; register again afterwards");
  buttons->addWidget(new_button);
  buttons->addWidget(remove_button);
  buttons->addWidget(reference_button);
  keypoint_table_ = makeTable({"Keypoint", "Frames", "Used", "RMSE mm", "RMSE px"},
                              "Residuals of every keypoint in the joint registration; click one to make it active");
  frame_table_ = makeTable({"Image", "Camera", "Keypoints", "Shared", "RMSE mm", "RMSE px", "Tracking", "Warnings"},
                           "Per frame: its keypoints and the residuals of the joint registration, and how the last "
                           "tracking aligned it (share of its depth that agrees, RMS mm); red: badly constrained or "
                           "not tracked. Double-click to go to the frame");
  auto* solve = new QHBoxLayout;
  auto* track_button = new QPushButton("Track Cameras");
  track_button->setToolTip("Registers every frame automatically by RGB-D odometry and loop constraints, no keypoint "
                           "needed; a frame it fails on is repaired by one keypoint clicked there and in a tracked frame");
  solve->addWidget(track_button);
  auto* register_button = new QPushButton("Register Frames");
  register_button->setToolTip("Writes the joint keypoint registration shown above as the frames' cameras");
  auto* refine_button = new QPushButton("Refine With Depth (ICP)");
  refine_button->setToolTip("Aligns every registered frame's depth to all the others at once (point-to-plane)");
  solve->addWidget(register_button);
  solve->addWidget(refine_button);
  layout->addWidget(active_label_);
  layout->addLayout(buttons);
  layout->addWidget(new QLabel("Keypoints"));
  layout->addWidget(keypoint_table_, 1);
  layout->addWidget(new QLabel("Frames"));
  layout->addWidget(frame_table_, 2);
  layout->addLayout(solve);

  connect(new_button, &QPushButton::clicked, this, [this] { setActive(0); });
  connect(remove_button, &QPushButton::clicked, this, [this] {
    if (active_ > 0) context_.session()->removeKeypointObservation(active_, context_.currentImId());
  });
  connect(reference_button, &QPushButton::clicked, this, &KeypointTool::setReferenceToCurrentFrame);
  connect(track_button, &QPushButton::clicked, this, &KeypointTool::trackCameras);
  connect(register_button, &QPushButton::clicked, this, &KeypointTool::registerFrames);
  connect(refine_button, &QPushButton::clicked, this, &KeypointTool::refineRegistration);
  connect(keypoint_table_, &QTableWidget::cellClicked, this,
          [this](int row, int) { setActive(keypoint_table_->item(row, 0)->data(Qt::UserRole).toInt()); });
  connect(frame_table_, &QTableWidget::cellDoubleClicked, this,
          [this](int row, int) { emit frameRequested(frame_table_->item(row, 0)->data(Qt::UserRole).toInt()); });
}

void KeypointTool::reset() {
  active_ = 0;
  preview_ = {};
  tracking_.clear();
  preview_keypoints_.clear();
  preview_reference_ = -1;
}

void KeypointTool::frameShown(int im_id) {
  // The natural order: the first keypoint not yet clicked in this frame is the next one.
  active_ = 0;
  for (const auto& [id, keypoint] : context_.session()->project().keypoints) {
    if (!keypoint.observations.contains(im_id)) {
      active_ = id;
      break;
    }
  }
}

void KeypointTool::projectChanged() {
  const auto& project = context_.session()->project();
  if (active_ != 0 && !project.keypoints.contains(active_)) active_ = 0;
  if (project.keypoints == preview_keypoints_ && project.reference_im_id == preview_reference_) return;
  preview_keypoints_ = project.keypoints;
  preview_reference_ = project.reference_im_id;
  preview_ = annotation::registerSequence(annotation::sightingsOf(project), context_.frameIntrinsics(), project.reference_im_id);
}

// --- keypoints and registration -------------------------------------------------------------

void KeypointTool::setActive(int keypoint_id) {
  active_ = context_.session()->project().keypoints.contains(keypoint_id) ? keypoint_id : 0;
  refresh();
  context_.refreshImage();
}

int KeypointTool::click(QPointF position) {
  const int im_id = context_.currentImId();
  const Frame* f = context_.frame(im_id);
  if (f == nullptr) return 0;
  annotation::KeypointObservation observation;
  observation.pixel = {position.x(), position.y()};
  if (f->hasDepth()) {
    const annotation::LiftResult lift = annotation::liftKeypoint(f->depth_mm, f->camera.intrinsics, observation.pixel);
    if (lift.ok()) {
      observation.lifted = annotation::LiftedPoint{*lift.point_in_cam, lift.depth_gradient, lift.plane_rmse_mm};
    } else {
      context_.showStatus(QString("No depth at (%1, %2): %3; the click is kept but cannot be used to register")
                     .arg(position.x(), 0, 'f', 1).arg(position.y(), 0, 'f', 1).arg(QString::fromStdString(lift.failure)));
    }
  }
  const int id = context_.session()->addKeypointObservation(active_, im_id, observation);
  // Next: the following keypoint not yet clicked in this frame, else a new one.
  int next = 0;
  for (const auto& [other, keypoint] : context_.session()->project().keypoints) {
    if (other > id && !keypoint.observations.contains(im_id)) {
      next = other;
      break;
    }
  }
  setActive(next);
  return id;
}

bool KeypointTool::removeNearest(QPointF position, double max_distance_px) {
  const int im_id = context_.currentImId();
  int nearest = 0;
  double best = max_distance_px;
  for (const auto& [id, keypoint] : context_.session()->project().keypoints) {
    const auto it = keypoint.observations.find(im_id);
    if (it == keypoint.observations.end()) continue;
    const double d = (it->second.pixel - Eigen::Vector2d(position.x(), position.y())).norm();
    if (d <= best) {
      best = d;
      nearest = id;
    }
  }
  if (nearest == 0) return false;
  context_.session()->removeKeypointObservation(nearest, im_id);
  return true;
}

bool KeypointTool::registerFrames() {
  if (!preview_.ok()) {
    context_.showError("Cannot register: " + QString::fromStdString(preview_.failure));
    return false;
  }
  if (preview_.world_from_cam.size() < 2) {
    context_.showError("Cannot register: no frame shares 3 or more keypoints with the reference frame's group yet");
    return false;
  }
  const annotation::RegistrationResult result = preview_;
  context_.session()->apply(QString("Register %1 frames from keypoints").arg(result.world_from_cam.size()),
                  [&](annotation::AnnotationProject& p) { annotation::applyRegistration(&p, result, annotation::timestampNow()); });
  context_.showStatus(QString("Registered %1 frames").arg(result.world_from_cam.size()));
  return true;
}

bool KeypointTool::refineRegistration() {
  auto depths = context_.registeredDepths();
  if (depths.size() < 2) {
    context_.showError("Refine With Depth needs two or more registered frames with depth");
    return false;
  }
  const int reference = context_.session()->project().reference_im_id;
  auto result = std::make_shared<annotation::RegistrationIcpResult>();
  return context_.startTask("Refining the registration on the depth images",
                   [depths, reference, result](ProgressSink* progress) {
                     progress->report("Depth ICP of all frames", 0, 1);
                     *result = annotation::refineRegistrationWithIcp(depths, reference);
                     progress->report("Depth ICP of all frames", 1, 1);
                   },
                   [this, result] {
                     int refined = 0;
                     for (const auto& [im_id, f] : result->frames) refined += f.failure.empty() && im_id != context_.session()->project().reference_im_id;
                     context_.session()->apply("Refine the registration with depth", [&](annotation::AnnotationProject& p) {
                       const std::string now = annotation::timestampNow();
                       for (const auto& [im_id, pose] : result->world_from_cam) {
                         const auto f = result->frames.find(im_id);
                         auto camera = p.cameras.find(im_id);
                         if (camera == p.cameras.end() || im_id == p.reference_im_id) continue;
                         if (f == result->frames.end() || !f->second.failure.empty()) continue;
                         camera->second = {pose, annotation::Provenance::kIcp, now};
                       }
                     });
                     context_.showStatus(QString("Depth refinement moved %1 frames").arg(refined));
                   });
}

bool KeypointTool::trackCameras() {
  if (!context_.dataset()) return false;
  const std::shared_ptr<const Dataset> dataset = context_.dataset();
  const int scene_id = context_.sceneId();
  const int reference = context_.session()->project().reference_im_id;
  const std::vector<annotation::KeypointSighting> sightings = annotation::sightingsOf(context_.session()->project());
  auto result = std::make_shared<annotation::TrackingResult>();
  return context_.startTask("Tracking the cameras",
                   [dataset, scene_id, reference, sightings, result](ProgressSink* progress) {
                     const auto frames = annotation::trackingFramesOf(*dataset, scene_id, progress);
                     *result = annotation::trackCameras(frames, reference, sightings, {}, progress);
                   },
                   [this, result] {
                     tracking_ = result->frames;
                     context_.session()->apply(QString("Track %1 cameras").arg(result->world_from_cam.size()),
                                     [&](annotation::AnnotationProject& p) {
                                       annotation::applyTracking(&p, *result, annotation::timestampNow());
                                     });
                     const int failed = result->failed();
                     if (failed > 0) {
                       context_.showError(QString("Tracked %1 of %2 frames; %3 failed (red in the table): click one keypoint in "
                                         "each and in a tracked frame, then track again")
                                     .arg(result->world_from_cam.size())
                                     .arg(result->frames.size())
                                     .arg(failed));
                     } else {
                       context_.showStatus(QString("Tracked all %1 frames").arg(result->world_from_cam.size()));
                     }
                     refresh();
                   });
}

void KeypointTool::setReferenceToCurrentFrame() {
  const int im_id = context_.currentImId();
  context_.session()->apply(QString("Reference frame = image %1").arg(im_id), [&](annotation::AnnotationProject& p) {
    p.reference_im_id = im_id;
    // Without a camera yet, the new reference defines the world; with one, the world stays.
    if (!p.cameras.contains(im_id)) {
      p.cameras.clear();
      p.cameras[im_id] = {Rigid3d(), annotation::Provenance::kReference, annotation::timestampNow()};
    }
  });
}

// --- tables ---------------------------------------------------------------------------------

void KeypointTool::refresh() {
  const auto& project = context_.session()->project();
  const int shown = context_.currentImId();
  active_label_->setText(active_ == 0 ? "Next click: a new keypoint"
                                               : QString("Next click: keypoint %1").arg(active_));
  keypoint_table_->setRowCount(0);
  for (const auto& [id, keypoint] : project.keypoints) {
    const int row = keypoint_table_->rowCount();
    keypoint_table_->insertRow(row);
    const auto report = preview_.keypoints.find(id);
    const bool have = report != preview_.keypoints.end();
    auto* name = readOnlyCell(QString::number(id) + (keypoint.label.empty() ? "" : " " + QString::fromStdString(keypoint.label)));
    name->setData(Qt::UserRole, id);
    keypoint_table_->setItem(row, 0, name);
    keypoint_table_->setItem(row, 1, readOnlyCell(QString::number(keypoint.observations.size())));
    keypoint_table_->setItem(row, 2, readOnlyCell(have ? QString::number(report->second.inliers) : "-"));
    keypoint_table_->setItem(row, 3, readOnlyCell(have && report->second.inliers > 1 ? mm(report->second.rmse_mm) : "-"));
    keypoint_table_->setItem(row, 4, readOnlyCell(have && report->second.inliers > 1 ? mm(report->second.rmse_px) : "-"));
    if (id == active_) keypoint_table_->selectRow(row);
  }
  frame_table_->setRowCount(0);
  for (const auto& [im_id, k] : context_.frameIntrinsics()) {
    const int row = frame_table_->rowCount();
    frame_table_->insertRow(row);
    const auto report = preview_.frames.find(im_id);
    const auto camera = project.cameras.find(im_id);
    auto* image = readOnlyCell(QString::number(im_id) + (im_id == shown ? " (shown)" : ""));
    image->setData(Qt::UserRole, im_id);
    frame_table_->setItem(row, 0, image);
    QString state = camera == project.cameras.end() ? "-" : annotation::provenanceName(camera->second.provenance);
    if (im_id == project.reference_im_id) state = "reference";
    const bool solved = report != preview_.frames.end() && report->second.registered;
    if (camera == project.cameras.end() && solved) state = "solvable";
    frame_table_->setItem(row, 1, readOnlyCell(state));
    if (const auto t = tracking_.find(im_id); t != tracking_.end()) {
      const annotation::TrackedCamera& tc = t->second;
      const QString text = !tc.tracked ? QString::fromStdString("failed: " + tc.failure)
                           : tc.aligned_to < 0 ? QString("reference")
                                               : QString("%1 %, %2 mm%3")
                                                     .arg(100.0 * tc.agreement, 0, 'f', 0)
                                                     .arg(tc.residual_mm, 0, 'f', 2)
                                                     .arg(tc.from_keypoints ? " (keypoints)" : "");
      frame_table_->setItem(row, 6, readOnlyCell(text, !tc.tracked));
    }
    if (report == preview_.frames.end()) continue;
    const auto& r = report->second;
    const bool warn = r.keypoints > 0 && r.badlyConstrained();
    frame_table_->setItem(row, 2, readOnlyCell(QString::number(r.keypoints)));
    frame_table_->setItem(row, 3, readOnlyCell(QString::number(r.shared), warn));
    frame_table_->setItem(row, 4, readOnlyCell(r.registered && r.inliers > 0 ? mm(r.rmse_mm) : "-", warn));
    frame_table_->setItem(row, 5, readOnlyCell(r.registered && r.inliers > 0 ? mm(r.rmse_px) : "-", warn));
    QStringList warnings;
    for (const auto& w : r.warnings) warnings << QString::fromStdString(w);
    frame_table_->setItem(row, 7, readOnlyCell(r.keypoints > 0 ? warnings.join("; ") : "", warn));
  }
}

}  // namespace lchf::widgets
