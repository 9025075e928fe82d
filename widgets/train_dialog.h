#pragma once
// The Train Forest form: every TrainRequest field a user sets, with tooltips, and the output
// file. Accepting validates with the core's TrainRequest::validate() and shows its message in
// the dialog instead of closing.
#include <QDialog>
#include <vector>

#include "lchf/train_object.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace lchf::widgets {

class TrainDialog : public QDialog {
  Q_OBJECT
 public:
  // `default_dir` is where forests go unless the user says otherwise (next to the dataset).
  TrainDialog(const std::vector<int>& object_ids, const QString& default_dir, QWidget* parent = nullptr);

  detector::TrainRequest request() const;
  QString outputPath() const;
  // Empty when the form is valid, else the core's message (or the output path's problem).
  QString validationError() const;

  // For tests and scripted use.
  void setObject(int obj_id);
  void setTrees(int trees);
  void setViewpointLevel(int level);
  void setOutputPath(const QString& path);
  QLabel* errorLabel() const { return error_; }

  void accept() override;

 private:
  void updateDefaultPath();

  QString default_dir_;
  QComboBox* object_ = nullptr;
  QSpinBox* trees_ = nullptr;
  QComboBox* patch_fraction_ = nullptr;
  QSpinBox* level_ = nullptr;
  QSpinBox* in_plane_ = nullptr;
  QCheckBox* upper_ = nullptr;
  QCheckBox* sensor_ = nullptr;
  QSpinBox* background_frames_ = nullptr;
  QSpinBox* depth_ = nullptr;
  QSpinBox* min_samples_ = nullptr;
  QSpinBox* candidates_ = nullptr;
  QSpinBox* stride_ = nullptr;
  QComboBox* features_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QLineEdit* output_ = nullptr;
  QLabel* error_ = nullptr;
  bool output_edited_ = false;
};

}  // namespace lchf::widgets
