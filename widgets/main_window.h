#pragma once
// The studio's main window: open a BOP dataset, browse scenes and frames, see the colour image
// with ground-truth overlays, the colour-mapped depth and the 3D point cloud with meshes.
#include <QMainWindow>
#include <QString>
#include <map>
#include <memory>
#include <optional>

#include "dataset/dataset.h"

class QComboBox;
class QLabel;
class QListWidget;
class QListWidgetItem;
class QMenu;
class QSlider;

namespace lchf::widgets {

class FrameView3d;
class ImageView;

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

  static constexpr int kMaxRecentDatasets = 8;

 signals:
  void frameShown(int scene_id, int im_id);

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
};

}  // namespace lchf::widgets
