#pragma once
// File > Import Recording...: where the recording is (a folder in the TUM RGB-D layout or with
// color/ and depth/ folders, or one colour and one depth file), which dataset it goes into, the
// camera's intrinsics (a calibration file or the numbers), the depth units and which frames to
// keep. The import itself runs in the background (MainWindow::importRecording).
#include <QDialog>

#include <filesystem>
#include <vector>

#include "recording/recording_import.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace lchf::widgets {

class ImportRecordingDialog : public QDialog {
  Q_OBJECT

 public:
  // `dataset`: the dataset open in the studio, offered as the target.
  explicit ImportRecordingDialog(const QString& dataset, QWidget* parent = nullptr);

  // The recording as listRecording wants it: the folder, or the colour and the depth file.
  std::vector<std::filesystem::path> sources() const;
  recording::ImportOptions options() const;
  double maxTimeDifference() const;

  // Tests fill the fields as a user would type them.
  QLineEdit* sourceEdit() const { return source_; }
  QLineEdit* depthFileEdit() const { return depth_file_; }
  QLineEdit* datasetEdit() const { return dataset_; }
  QLineEdit* calibrationEdit() const { return calibration_; }
  QDoubleSpinBox* depthScaleBox() const { return depth_scale_; }
  QDoubleSpinBox* focalBox(int i) const { return intrinsics_[i]; }  // fx, fy, cx, cy

 private:
  void updateState();

  QLineEdit* source_ = nullptr;
  QLineEdit* depth_file_ = nullptr;
  QLineEdit* dataset_ = nullptr;
  QSpinBox* scene_ = nullptr;
  QLineEdit* calibration_ = nullptr;
  QDoubleSpinBox* intrinsics_[4] = {};
  QDoubleSpinBox* depth_scale_ = nullptr;
  QSpinBox* every_ = nullptr;
  QDoubleSpinBox* min_sharpness_ = nullptr;
  QDoubleSpinBox* min_motion_ = nullptr;
  QDoubleSpinBox* max_time_ = nullptr;
  QCheckBox* keep_going_ = nullptr;
  QLabel* problem_ = nullptr;
  QWidget* ok_ = nullptr;
};

}  // namespace lchf::widgets
