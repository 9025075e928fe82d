// The annotation panel's keypoints and registration: the Keypoints tab (keypoint_tool.h) does
// the work; these are the panel's own entry points to it (the views, the tests and the
// shortcuts call them), and the tables of every tool refreshed together.
#include <QTableWidget>

#include "annotation_panel.h"

namespace lchf::widgets {

int AnnotationPanel::activeKeypoint() const { return keypoints_->active(); }
void AnnotationPanel::setActiveKeypoint(int keypoint_id) { keypoints_->setActive(keypoint_id); }
int AnnotationPanel::clickKeypoint(QPointF image_position) { return keypoints_->click(image_position); }
bool AnnotationPanel::removeNearestKeypoint(QPointF image_position, double max_distance_px) {
  return keypoints_->removeNearest(image_position, max_distance_px);
}
const annotation::RegistrationResult& AnnotationPanel::registrationPreview() const { return keypoints_->preview(); }
bool AnnotationPanel::registerFrames() { return keypoints_->registerFrames(); }
bool AnnotationPanel::refineRegistration() { return keypoints_->refineRegistration(); }
bool AnnotationPanel::trackCameras() { return keypoints_->trackCameras(); }
const std::map<int, annotation::TrackedCamera>& AnnotationPanel::trackingReport() const { return keypoints_->trackingReport(); }
void AnnotationPanel::setReferenceToCurrentFrame() { keypoints_->setReferenceToCurrentFrame(); }
QTableWidget* AnnotationPanel::frameTable() const { return keypoints_->frameTable(); }
QTableWidget* AnnotationPanel::keypointTable() const { return keypoints_->keypointTable(); }

void AnnotationPanel::refreshTables() {
  keypoints_->refresh();
  instances_->refresh();
  proposals_->refresh();
}

}  // namespace lchf::widgets
