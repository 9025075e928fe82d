#pragma once
// What a tool of the annotation panel (keypoints, instances, proposals) reads of the panel and
// asks of it: the project being edited (every edit through the session, undoable), the dataset,
// the panel's one background task, messages, and redrawing the views. The panel implements
// it; a tool holds its own widgets and state and knows nothing else of the panel (3D Slicer's
// logic/widget split, at the size of one panel).
#include <QString>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include <optional>

#include "annotation/registration_icp.h"
#include "dataset/dataset.h"
#include "geometry/rigid3d.h"
#include "model/object_model.h"
#include "util/progress.h"

namespace lchf::widgets {

// What a click in the image or the 3D view does.
enum class AnnotationTool {
  kNavigate,     // clicks do nothing; drag pans, wheel zooms
  kKeypoints,    // click: the active keypoint in this frame; shift+click: remove the nearest
  kPointPairs,   // click the model in the 3D view, then the same point in the scene (image or 3D)
  kImagePoints,  // click the model in the 3D view, then where it is seen in the image (PnP)
};

class AnnotationSession;

class AnnotationContext {
 public:
  virtual ~AnnotationContext() = default;
  virtual AnnotationSession* session() const = 0;
  virtual std::shared_ptr<Dataset> dataset() const = 0;  // null before a scene is set
  virtual int sceneId() const = 0;
  virtual int currentImId() const = 0;  // the frame shown, -1 before one is
  // A frame of the scene, loaded on first use; nullptr (error shown) when unreadable.
  virtual const Frame* frame(int im_id) = 0;
  virtual const std::map<int, Intrinsics>& frameIntrinsics() const = 0;  // every frame of the scene
  // The registered frames' depth with their cameras (for the depth ICP).
  virtual std::vector<annotation::RegisteredDepth> registeredDepths() = 0;
  virtual std::optional<Rigid3d> worldFromCam(int im_id) const = 0;  // none when not registered
  virtual std::shared_ptr<const ObjectModel> model(int obj_id) const = 0;  // null when unreadable
  virtual cv::Vec3b instanceColour(int instance_id) const = 0;  // as the views draw it
  virtual AnnotationTool tool() const = 0;
  // Runs `work` on the panel's worker thread with progress and Cancel, then `done` on the GUI
  // thread when it succeeded; false (error shown) when another task is running.
  virtual bool startTask(const QString& name, std::function<void(ProgressSink*)> work, std::function<void()> done) = 0;
  virtual void showError(const QString& message) = 0;
  virtual void showStatus(const QString& message) = 0;
  virtual void selectInstance(int instance_id) = 0;
  virtual void refreshViews() = 0;
  virtual void refreshImage() = 0;  // the image view only
};

}  // namespace lchf::widgets
