#pragma once
// The annotation panel's Keypoints tab: clicking keypoints (the active one, then the next not yet
// clicked in the frame), their and the frames' residual tables, registering the frames from
// them (the preview is the joint registration of the keypoints as they are, recomputed when
// they change), refining the registration on the depth, and tracking the cameras
// automatically. Every edit goes through the session (undoable); the panel draws the
// keypoints from preview() and active() (annotation_panel_views.cpp).
#include <QPointF>
#include <QWidget>
#include <map>

#include "annotation/camera_tracking.h"
#include "annotation/project.h"
#include "annotation/sequence_registration.h"
#include "annotation_context.h"

class QLabel;
class QTableWidget;

namespace lchf::widgets {

class KeypointTool : public QWidget {
  Q_OBJECT
 public:
  explicit KeypointTool(AnnotationContext& context, QWidget* parent = nullptr);

  int active() const { return active_; }  // 0: the next click makes a new one
  void setActive(int keypoint_id);
  // Adds (or moves) the active keypoint's observation in the shown frame at a sub-pixel
  // position, lifting it from the depth; returns its id.
  int click(QPointF image_position);
  bool removeNearest(QPointF image_position, double max_distance_px);
  const annotation::RegistrationResult& preview() const { return preview_; }
  bool registerFrames();  // writes the preview's cameras (one undoable edit)
  bool refineRegistration();  // depth ICP of all registered frames, in the background
  bool trackCameras();        // in the background, with the keypoints repairing failed frames
  const std::map<int, annotation::TrackedCamera>& trackingReport() const { return tracking_; }
  void setReferenceToCurrentFrame();

  void reset();                // a new scene: nothing active, no preview, no tracking report
  void frameShown(int im_id);  // the first keypoint not yet clicked in it becomes active
  void projectChanged();       // the active keypoint if it is gone, the preview
  void refresh();              // the tables

  QTableWidget* keypointTable() const { return keypoint_table_; }
  QTableWidget* frameTable() const { return frame_table_; }

 signals:
  void frameRequested(int im_id);  // a row of the frames table was activated

 private:
  AnnotationContext& context_;
  int active_ = 0;
  annotation::RegistrationResult preview_;
  std::map<int, annotation::Keypoint> preview_keypoints_;  // what preview_ was computed from
  int preview_reference_ = -1;
  std::map<int, annotation::TrackedCamera> tracking_;  // the last tracking's report, per frame
  QLabel* active_label_ = nullptr;
  QTableWidget* keypoint_table_ = nullptr;
  QTableWidget* frame_table_ = nullptr;
};

}  // namespace lchf::widgets
