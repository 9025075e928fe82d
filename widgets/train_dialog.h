#pragma once
// The Train Forest form: the object, one field per row of the core's training option table
// (lchf/train_option_table.h: its limits, its help with the default as tooltip, the member as
// object name; the rarely changed ones under "More options"), the feature set and the output
// file. Accepting validates with the core's TrainRequest::validate() and shows its message in
// the dialog instead of closing.
#include <QDialog>
#include <memory>
#include <vector>

#include "lchf/train_object.h"
#include "option_fields.h"

class QComboBox;
class QLabel;
class QLineEdit;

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
  // Shows every field of `request` (the object when it is one of the dialog's).
  void setRequest(const detector::TrainRequest& request);
  void setOutputPath(const QString& path);
  QLabel* errorLabel() const { return error_; }

  void accept() override;

 private:
  void updateDefaultPath();

  QString default_dir_;
  detector::TrainRequest base_;  // the members without a field (radii, camera, background dataset)
  QComboBox* object_ = nullptr;
  std::unique_ptr<OptionFields<detector::TrainRequest>> fields_;
  QComboBox* features_ = nullptr;
  QLineEdit* output_ = nullptr;
  QLabel* error_ = nullptr;
  bool output_edited_ = false;
};

}  // namespace lchf::widgets
