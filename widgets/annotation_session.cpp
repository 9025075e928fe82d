#include "annotation_session.h"

#include <QTimer>
#include <QUndoCommand>
#include <system_error>

#include "util/error.h"

namespace lchf::widgets {

// One edit: the whole state before and after.
class ProjectStateCommand : public QUndoCommand {
 public:
  ProjectStateCommand(AnnotationSession* session, const QString& text, annotation::AnnotationProject before,
                      annotation::AnnotationProject after, int merge_key = -1)
      : QUndoCommand(text), session_(session), before_(std::move(before)), after_(std::move(after)), merge_key_(merge_key) {}
  void undo() override { session_->setState(before_); }
  void redo() override { session_->setState(after_); }
  int id() const override { return merge_key_; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* next = static_cast<const ProjectStateCommand*>(other);  // same id: same class
    after_ = next->after_;
    return true;
  }

 private:
  AnnotationSession* session_;
  annotation::AnnotationProject before_, after_;
  int merge_key_;
};

AnnotationSession::AnnotationSession(QObject* parent) : QObject(parent) {
  timer_ = new QTimer(this);
  timer_->setInterval(30000);
  connect(timer_, &QTimer::timeout, this, [this] {
    if (!stack_.isClean()) autosave();
  });
}

std::filesystem::path AnnotationSession::autosaveFile() const { return project_file_.string() + ".autosave"; }

void AnnotationSession::setAutosaveInterval(int ms) { timer_->setInterval(ms); }

void AnnotationSession::open(const std::filesystem::path& project_file, const annotation::AnnotationProject& fresh) {
  project_file_ = project_file;
  project_ = std::filesystem::exists(project_file) ? annotation::loadProject(project_file) : fresh;
  stack_.clear();
  stack_.setClean();
  timer_->start();
  emit changed();
}

bool AnnotationSession::hasRecoverableAutosave() const {
  std::error_code ec;
  const auto autosave = autosaveFile();
  if (!std::filesystem::exists(autosave, ec)) return false;
  if (std::filesystem::exists(project_file_, ec) &&
      std::filesystem::last_write_time(project_file_, ec) > std::filesystem::last_write_time(autosave, ec)) {
    return false;
  }
  try {
    return !(annotation::loadProject(autosave) == project_);
  } catch (const DataError&) {
    return false;  // a foreign or broken autosave is not work to recover
  }
}

void AnnotationSession::restoreAutosave() {
  const annotation::AnnotationProject saved = annotation::loadProject(autosaveFile());
  stack_.push(new ProjectStateCommand(this, "Restore autosaved work", project_, saved));
}

void AnnotationSession::save() {
  annotation::saveProject(project_file_, project_);
  stack_.setClean();
  std::error_code ec;
  std::filesystem::remove(autosaveFile(), ec);
}

void AnnotationSession::setState(const annotation::AnnotationProject& state) {
  project_ = state;
  emit changed();
  // Every edit, undo and redo is a significant step: the autosave follows at once.
  if (!project_file_.empty()) autosave();
}

void AnnotationSession::autosave() {
  annotation::saveProject(autosaveFile(), project_);
  ++autosaves_;
}

void AnnotationSession::apply(const QString& what, const std::function<void(annotation::AnnotationProject&)>& edit,
                              int merge_key) {
  annotation::AnnotationProject after = project_;
  edit(after);
  if (after == project_) return;  // nothing changed: no command
  stack_.push(new ProjectStateCommand(this, what, project_, std::move(after), merge_key));
}

int AnnotationSession::addKeypointObservation(int keypoint_id, int im_id, const annotation::KeypointObservation& observation) {
  const int id = keypoint_id > 0 ? keypoint_id : project_.nextKeypointId();
  apply(QString("Keypoint %1 in image %2").arg(id).arg(im_id),
        [&](annotation::AnnotationProject& p) { p.keypoints[id].observations[im_id] = observation; });
  return id;
}

void AnnotationSession::removeKeypointObservation(int keypoint_id, int im_id) {
  apply(QString("Remove keypoint %1 from image %2").arg(keypoint_id).arg(im_id), [&](annotation::AnnotationProject& p) {
    const auto it = p.keypoints.find(keypoint_id);
    if (it == p.keypoints.end()) return;
    it->second.observations.erase(im_id);
    if (it->second.observations.empty()) p.keypoints.erase(it);
  });
}

void AnnotationSession::setCameraRegistrations(const std::map<int, annotation::CameraRegistration>& cameras, const QString& what) {
  apply(what, [&](annotation::AnnotationProject& p) { p.cameras = cameras; });
}

int AnnotationSession::addInstance(const annotation::ObjectInstance& instance) {
  const int id = project_.nextInstanceId();
  apply(QString("Add instance %1 (obj %2)").arg(id).arg(instance.obj_id), [&](annotation::AnnotationProject& p) { p.instances[id] = instance; });
  return id;
}

void AnnotationSession::setInstancePose(int instance_id, const Rigid3d& world_from_model, annotation::Provenance provenance,
                                        const QString& what) {
  apply(what, [&](annotation::AnnotationProject& p) {
    const auto it = p.instances.find(instance_id);
    if (it == p.instances.end()) return;
    it->second.world_from_model = world_from_model;
    it->second.provenance = provenance;
    it->second.timestamp = annotation::timestampNow();
  });
}

void AnnotationSession::removeInstance(int instance_id) {
  apply(QString("Remove instance %1").arg(instance_id), [&](annotation::AnnotationProject& p) { p.instances.erase(instance_id); });
}

void AnnotationSession::setNotes(const std::string& notes) {
  apply("Edit notes", [&](annotation::AnnotationProject& p) { p.notes = notes; });
}

}  // namespace lchf::widgets
