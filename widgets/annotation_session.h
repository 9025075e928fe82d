#pragma once
// The annotation project being edited in the studio: every edit is an undoable command on a
// QUndoStack (each command holds the project's whole state before and after, so undo gives back
// exactly the previous state; a project is a few kilobytes), and the work is autosaved beside
// the project file after every edit and every `autosave_interval_ms`, so a crash or a kill loses
// nothing: reopening finds the autosave newer than the project and offers it.
//
// Files: <project>.json (saved on Save) and <project>.json.autosave. Both are written by the
// core's saveProject, which writes a temporary file, flushes it and renames it over the target:
// what QSaveFile does, shared with the CLI.
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <filesystem>
#include <functional>

#include "annotation/project.h"

class QTimer;

namespace lchf::widgets {

class AnnotationSession : public QObject {
  Q_OBJECT
 public:
  explicit AnnotationSession(QObject* parent = nullptr);

  // Starts a session on `project_file` (created on the first save). Loads it when it exists;
  // throws DataError when it is unreadable. `fresh` is the state of a new project.
  void open(const std::filesystem::path& project_file, const annotation::AnnotationProject& fresh);
  // An autosave newer than the project file and different from it: the work of a session that
  // did not end with Save.
  bool hasRecoverableAutosave() const;
  void restoreAutosave();  // takes the autosaved state (undoable)
  void save();             // the project file; the autosave goes
  bool isModified() const { return !stack_.isClean(); }

  const annotation::AnnotationProject& project() const { return project_; }
  QUndoStack* undoStack() { return &stack_; }
  std::filesystem::path projectFile() const { return project_file_; }
  std::filesystem::path autosaveFile() const;
  void setAutosaveInterval(int ms);
  int autosaveCount() const { return autosaves_; }

  // Edits (each one undoable command).
  int addKeypointObservation(int keypoint_id, int im_id, const annotation::KeypointObservation& observation);  // id 0: new
  void removeKeypointObservation(int keypoint_id, int im_id);
  void setCameraRegistrations(const std::map<int, annotation::CameraRegistration>& cameras, const QString& what);
  int addInstance(const annotation::ObjectInstance& instance);
  void setInstancePose(int instance_id, const Rigid3d& world_from_model, annotation::Provenance provenance, const QString& what);
  void removeInstance(int instance_id);
  void setNotes(const std::string& notes);
  // Any other change: `edit` mutates a copy of the project; one command.
  // Consecutive edits with the same merge_key >= 0 (e.g. nudges of one instance) merge into one
  // command, so one undo takes back the whole run of them.
  void apply(const QString& what, const std::function<void(annotation::AnnotationProject&)>& edit, int merge_key = -1);

 signals:
  void changed();  // after every edit, undo and redo

 private:
  friend class ProjectStateCommand;
  void setState(const annotation::AnnotationProject& state);  // by the commands
  void autosave();

  annotation::AnnotationProject project_;
  std::filesystem::path project_file_;
  QUndoStack stack_;
  QTimer* timer_ = nullptr;
  int autosaves_ = 0;
};

}  // namespace lchf::widgets
