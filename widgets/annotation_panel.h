#pragma once
// The studio's annotation tools for one BOP scene (the "Annotate" tab): register the frames of
// a handheld RGB-D sequence from clicked keypoints, place object instances in the world by
// point pairs, PnP, the gizmo, nudges or numbers, refine them by ICP, see them projected into
// every registered frame with fit feedback, and export the scene to BOP.
//
// The project is edited through an AnnotationSession (every edit undoable, autosaved). Each
// tab is a tool of its own behind AnnotationContext (annotation_context.h), the small interface
// the panel gives its tools: KeypointTool (keypoints, the registration preview, tracking),
// InstanceTool (placing, picks, ICP fits, import and export), ProposalTool (the detector's
// instance proposals). The panel holds the scene, the frames, the views, the gizmo and the
// task; it routes the clicks of the image and 3D views to the tool of the current mode.
//
// annotation_panel.cpp: layout, project lifecycle, frames, the context; annotation_panel_views.cpp:
// the pictures; annotation_panel_{keypoints,instances,proposals}.cpp: the clicks and the panel's
// entry points to each tool (the tests and the main window call them).
#include <QPointer>
#include <QWidget>
#include <array>
#include <functional>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "annotation/camera_tracking.h"
#include "annotation/instance_placement.h"
#include "annotation/project.h"
#include "annotation/sequence_registration.h"
#include "dataset/dataset.h"
#include "lchf/detect_frame.h"
#include "annotation_context.h"
#include "instance_tool.h"
#include "keypoint_tool.h"
#include "proposal_tool.h"
#include "proposals/instance_proposals.h"
#include "util/progress.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QSpinBox;
class QPushButton;
class QTableWidget;
class QTableWidgetItem;
class QTabWidget;
class QUndoView;

namespace lchf::widgets {

class AnnotationSession;
class BackgroundTask;
class FrameView3d;
class ImageView;
class InstanceGizmo;
class Magnifier;

// The panel is its tools' AnnotationContext (annotation_context.h).
class AnnotationPanel : public QWidget, private AnnotationContext {
  Q_OBJECT
 public:
  using Tool = AnnotationTool;  // annotation_context.h

  explicit AnnotationPanel(QWidget* parent = nullptr);
  ~AnnotationPanel() override;

  // The scene to annotate. Opens its project (<scene folder>/lchf_annotation.json) or starts a
  // fresh one (reference = first frame); an autosave of an unfinished session is offered in a
  // banner. Returns false with lastError() when the project cannot be read.
  bool setScene(std::shared_ptr<Dataset> dataset, int scene_id);
  void showFrame(int im_id);
  static std::filesystem::path projectFileFor(const Dataset& dataset, int scene_id);

  void setTool(Tool tool);
  Tool tool() const override { return tool_; }

  // Keypoints and registration.
  int activeKeypoint() const;  // 0: the next click makes a new one
  void setActiveKeypoint(int keypoint_id);
  // Adds (or moves) the active keypoint's observation in the current frame at a sub-pixel
  // position, lifting it from the depth; what a click does in the keypoint tool.
  int clickKeypoint(QPointF image_position);
  bool removeNearestKeypoint(QPointF image_position, double max_distance_px = 10.0);
  const annotation::RegistrationResult& registrationPreview() const;
  bool registerFrames();       // writes the preview's cameras (one undoable edit)
  bool refineRegistration();   // depth ICP of all registered frames, in the background
  // Every frame's camera by automatic tracking (annotation/camera_tracking.h), in the background,
  // with the project's keypoints repairing frames the tracking fails on; one undoable edit.
  bool trackCameras();
  const std::map<int, annotation::TrackedCamera>& trackingReport() const;
  void setReferenceToCurrentFrame();

  // Instances.
  int addInstance(int obj_id);  // at the measured surface in the middle of the current frame
  void selectInstance(int instance_id) override;
  int selectedInstance() const;
  void removeSelectedInstance();
  int duplicateSelectedInstance();
  // Point pairs / image points of the pick tools, for the selected instance.
  void addModelPick(const Eigen::Vector3d& point_in_model);
  void addScenePick(const Eigen::Vector3d& point_in_world);
  void addImagePick(const Eigen::Vector2d& pixel);
  void clearPicks();
  int pendingPairs() const;
  const std::vector<Eigen::Vector3d>& modelPicks() const;
  bool fitSelectedFromPairs();
  bool solveSelectedPnp();
  bool refineSelected(bool all_frames);  // ICP in the background
  // axis 0..2 in the current camera's frame; mm, or degrees about the instance's centre.
  void nudgeSelected(int axis, double step, bool rotate);
  void setSelectedPoseNumerically(const Eigen::Vector3d& translation_world_mm, const Eigen::Vector3d& euler_xyz_deg);
  std::optional<annotation::InstanceFit> fitOf(int instance_id) const;

  // A mesh file (any format assimp reads) added to the dataset's models/ as the next object,
  // scaled to millimetres; returns its id, 0 on failure (lastError()).
  int addObjectModel(const QString& mesh_file, double scale_to_mm);

  // Proposals: the detector run on the registered frames, one proposed instance per cluster
  // of agreeing detections (proposal_tool.h, the Proposals tab). The forests, meshes and
  // detector options come from `source` (the main window's loaded forests and detector form),
  // asked when Propose Instances is pressed.
  using DetectorInputs = ProposalTool::DetectorInputs;
  void setDetectorSource(std::function<DetectorInputs()> source);
  bool proposeInstances();
  int acceptProposal(int proposal_id);
  int acceptAllProposals();
  bool rejectProposal(int proposal_id);
  void selectProposal(int proposal_id);
  int selectedProposal() const;
  const proposals::ProposalRun& lastProposalRun() const;

  // Import / export.
  bool importExistingAnnotations();
  bool exportScene(const QString& scene_dir);  // in the background
  bool save();

  // Tests.
  AnnotationSession* session() const override { return session_; }
  ImageView* imageView() const { return image_view_; }
  ImageView* differenceView() const { return difference_view_; }
  FrameView3d* view3d() const { return view_3d_; }
  InstanceGizmo* gizmo() const { return gizmo_; }
  Magnifier* magnifier() const { return magnifier_; }
  QTableWidget* frameTable() const;
  QTableWidget* keypointTable() const;
  QTableWidget* instanceTable() const;
  QTableWidget* proposalTable() const;
  QSpinBox* proposalFramesField() const;
  QTabWidget* toolTabs() const { return tools_; }
  QPushButton* restoreButton() const { return restore_button_; }
  BackgroundTask* task() const { return task_; }
  int currentImId() const override { return im_id_; }
  QString lastError() const { return last_error_; }
  // Camera-frame pose of an instance in the current frame (none when it is not registered).
  std::optional<Rigid3d> camFromModel(int instance_id) const;

 signals:
  void refreshed();  // views redrawn after an edit, undo, redo or frame change
  void frameRequested(int im_id);  // a row of the frames table was activated
  void taskFinished(bool ok, bool cancelled);

 private:
  // A read-only table cell, red when `warn`.
  static QTableWidgetItem* cell(const QString& text, bool warn = false);
  void showEvent(QShowEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void buildLayout();
  void onProjectChanged();
  void refreshViews() override;
  void refreshImage() override;
  void refresh3d();
  void refreshDifferenceMap();
  void refreshTables();
  void onImageClicked(QPointF position, Qt::MouseButton button, Qt::KeyboardModifiers modifiers);
  void on3dClicked(QPointF widget_pos, Qt::MouseButton button, Qt::KeyboardModifiers modifiers);
  void onGizmoMoved(const Rigid3d& cam_from_model, bool final);
  void showError(const QString& message) override;
  void showStatus(const QString& message) override;
  bool startTask(const QString& name, std::function<void(ProgressSink*)> work, std::function<void()> done) override;
  std::shared_ptr<Dataset> dataset() const override { return dataset_; }
  int sceneId() const override { return scene_id_; }
  const Frame* frame(int im_id) override;  // loaded on first use; nullptr (error shown) when unreadable
  const std::map<int, Intrinsics>& frameIntrinsics() const override { return intrinsics_; }
  std::optional<Rigid3d> worldFromCam(int im_id) const override;
  std::vector<annotation::RegisteredDepth> registeredDepths() override;
  std::shared_ptr<const ObjectModel> model(int obj_id) const override;
  cv::Vec3b instanceColour(int instance_id) const override;

  std::shared_ptr<Dataset> dataset_;
  int scene_id_ = -1;
  int im_id_ = -1;
  std::map<int, Frame> frames_;
  std::map<int, Intrinsics> intrinsics_;  // every frame of the scene
  AnnotationSession* session_ = nullptr;
  BackgroundTask* task_ = nullptr;
  Tool tool_ = Tool::kKeypoints;
  std::optional<Rigid3d> dragging_cam_from_model_;  // live gizmo pose during a drag
  QString last_error_;
  bool views_dirty_ = true;
  bool view_framed_ = false;  // the 3D view was framed on the scene once  // the image and 3D views are redrawn only while shown
  std::vector<int> mesh_instances_;  // instance id of each mesh in the 3D view
  struct CloudKey {
    int im_id = -1;
    bool fused = false;
    std::map<int, annotation::CameraRegistration> cameras;  // only when fused
    bool operator==(const CloudKey&) const = default;
  };
  std::optional<CloudKey> cloud_key_;

  ImageView* image_view_ = nullptr;
  ImageView* difference_view_ = nullptr;
  Magnifier* magnifier_ = nullptr;
  FrameView3d* view_3d_ = nullptr;
  InstanceGizmo* gizmo_ = nullptr;
  QTabWidget* tools_ = nullptr;
  QComboBox* tool_combo_ = nullptr;
  QWidget* banner_widget_ = nullptr;  // the autosave banner's row
  QLabel* banner_ = nullptr;
  QPushButton* restore_button_ = nullptr;
  QPushButton* discard_button_ = nullptr;
  QLabel* project_label_ = nullptr;
  QLabel* status_label_ = nullptr;
  KeypointTool* keypoints_ = nullptr;  // the Keypoints tab
  InstanceTool* instances_ = nullptr;  // the Instances tab
  ProposalTool* proposals_ = nullptr;  // the Proposals tab
  QUndoView* history_ = nullptr;
  QPlainTextEdit* notes_ = nullptr;
};

}  // namespace lchf::widgets
