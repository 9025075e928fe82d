#pragma once
// The studio's main window: open a BOP dataset, browse scenes and frames, see the colour image
// with ground-truth overlays, the colour-mapped depth and the 3D point cloud with meshes; train
// and load forests, detect (in the background) and inspect the detection iteration by
// iteration; present a sequence full screen or export it as a video.
// main_window.cpp holds the dataset browsing, main_window_detection.cpp the detector side.
#include <QMainWindow>
#include <QPointer>
#include <QString>
#include <array>
#include <map>
#include <memory>
#include <optional>

#include "dataset/dataset.h"
#include "lchf/detect_frame.h"
#include "lchf/train_object.h"
#include "present/presentation_frame.h"
#include "recording/recording_import.h"

class QCheckBox;
class QDockWidget;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTabWidget;
class QListWidget;
class QListWidgetItem;
class QMenu;
class QSlider;

namespace lchf::widgets {

class AnnotationPanel;
class BackgroundTask;
class DetectionModel;
class DetectorForm;
class FrameView3d;
class ImageView;
class InspectorView;
class PresentationWindow;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a dataset; on failure shows the error in the window and returns false.
  bool openDataset(const QString& path);
  // Shows the index-th frame of the current scene (clamped).
  void showFrameIndex(int index);
  int frameIndex() const;
  int frameCount() const;
  void setObjectVisible(int obj_id, bool visible);

  // For tests and screenshots.
  ImageView* colourView() const { return colour_view_; }
  ImageView* depthView() const { return depth_view_; }
  FrameView3d* view3d() const { return view_3d_; }
  const cv::Mat& instanceIds() const { return instance_ids_; }
  const std::optional<Frame>& currentFrame() const { return frame_; }
  QString lastError() const { return last_error_; }
  InspectorView* inspector() const { return inspector_; }
  AnnotationPanel* annotation() const { return annotation_; }
  DetectorForm* detectorForm() const { return detector_form_; }
  BackgroundTask* task() const { return task_; }
  QTabWidget* tabs() const { return tabs_; }
  PresentationWindow* presentation() const;

  // Detector side (main_window_detection.cpp). All long work runs on task(); these return
  // false when they could not start (error shown in the window).
  bool loadForest(const QString& path);
  bool startTraining(const detector::TrainRequest& request, const QString& out_path);
  bool detectCurrentFrame();
  bool detectFrames(int first_index, int last_index);
  void cancelTask();
  void showTrainDialog();
  bool startPresentation();
  bool exportPresentation(const QString& path);
  bool exportTrace(const QString& dir);
  // File > Import Recording... (main_window_import.cpp): the dialog, then importRecording.
  void showImportDialog();
  // Imports a recording in the background (recording/recording_import.h); when done, opens
  // the dataset at the new scene in the Annotate tab. False when it could not start.
  bool importRecording(const std::vector<std::filesystem::path>& sources, const recording::ImportOptions& options,
                       double max_time_difference_s = 0.02);
  int forestCount() const;
  // The forests, the detections so far and the prepared objects (detection_model.h).
  DetectionModel* detectionModel() const { return detection_model_; }
  // Cached detection of a frame of the current scene (nullptr when not detected yet).
  std::shared_ptr<const detector::FrameDetection> cachedDetection(int im_id) const;
  // Milliseconds from pressing Detect to the first drawn result, and of the last iteration
  // switch (slider move to views redrawn); -1 before the first.
  double detectToDrawMs() const { return detect_to_draw_ms_; }
  double iterationSwitchMs() const { return iteration_switch_ms_; }

  static constexpr int kMaxRecentDatasets = 8;

 signals:
  void frameShown(int scene_id, int im_id);
  void detectionShown(int scene_id, int im_id);
  void taskFinished(bool ok, bool cancelled);

 private:
  void buildMenus();
  void buildDocks();
  void chooseAndOpenDataset();
  void rememberRecent(const QString& path);
  void refreshRecentMenu();
  void selectScene(int combo_index);
  void updateColourView();
  void showError(const QString& message);
  void showHoverInfo(QPoint pixel);
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

  // Detector side.
  void buildDetectorDock();
  void buildDetectorMenu();
  void onForestsChanged();  // the model's forests changed: the list and the inspector
  void chooseAndLoadForests();
  void updateFrameRange();  // the Detect Frames range: the whole scene
  void updateForestList();
  void showDetectionOfCurrentFrame();
  void update3dMeshes();
  std::vector<std::shared_ptr<const detector::Forest>> votingForests() const;
  detector::ModelLookup modelLookup() const;
  bool startTask(const QString& name, std::function<void(ProgressSink*)> work, std::function<void()> done);
  void onTaskFinished(bool ok, bool cancelled, const QString& error);
  PresentationOptions presentationOptions() const;
  // The frames a job over the scene left out (no depth, unreadable), in the status bar.
  void showSkippedFrames(const std::vector<std::string>& skipped);
  struct SceneJob;
  std::optional<SceneJob> sceneJob(const QString& purpose);

  std::shared_ptr<Dataset> dataset_;
  std::vector<int> image_ids_;  // of the current scene
  int scene_id_ = -1;
  std::optional<Frame> frame_;
  cv::Mat instance_ids_;        // GT instance ids of the current frame
  std::map<int, bool> object_visible_;
  QString last_error_;

  ImageView* colour_view_ = nullptr;
  ImageView* depth_view_ = nullptr;
  FrameView3d* view_3d_ = nullptr;
  QComboBox* scene_combo_ = nullptr;
  QListWidget* frame_list_ = nullptr;
  QSlider* frame_slider_ = nullptr;
  QListWidget* object_list_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QLabel* hover_label_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QDockWidget* view_3d_dock_ = nullptr;
  QDockWidget* detector_dock_ = nullptr;
  // The Annotate tab has its own 3D view and tools: the detector's docks make way for it and
  // come back as they were when another tab is chosen.
  std::optional<std::pair<bool, bool>> docks_before_annotate_;
  void onTabChanged(int index);
  bool restored_layout_ = false;  // a remembered dock layout was applied
  bool shown_once_ = false;

  // Detector side: the state in the model, the window shows it. The objects prepared for the
  // current options by the first detection of a generation are kept for the next ones: a
  // detection per frame change then loads no pose-search table.
  DetectionModel* detection_model_ = nullptr;
  BackgroundTask* task_ = nullptr;
  InspectorView* inspector_ = nullptr;
  AnnotationPanel* annotation_ = nullptr;
  DetectorForm* detector_form_ = nullptr;
  QListWidget* forest_list_ = nullptr;
  QCheckBox* auto_detect_ = nullptr;
  QSpinBox* range_from_ = nullptr;
  QSpinBox* range_to_ = nullptr;
  QCheckBox* colour_by_foreground_ = nullptr;
  QComboBox* present_layout_ = nullptr;
  QDoubleSpinBox* present_fps_ = nullptr;
  QProgressBar* task_progress_ = nullptr;
  QPushButton* task_cancel_ = nullptr;
  QLabel* task_label_ = nullptr;
  QPointer<PresentationWindow> presentation_;  // deletes itself when closed
  std::array<int, 4> cloud_key_ = {-1, -1, -1, -1};  // what the 3D view's cloud shows
  double detect_to_draw_ms_ = -1.0;
  double iteration_switch_ms_ = -1.0;
};

}  // namespace lchf::widgets
