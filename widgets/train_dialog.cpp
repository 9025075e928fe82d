#include "train_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>

#include "lchf/train_option_table.h"

namespace lchf::widgets {

TrainDialog::TrainDialog(const std::vector<int>& object_ids, const QString& default_dir, QWidget* parent)
    : QDialog(parent), default_dir_(default_dir) {
  setWindowTitle("Train Forest");
  object_ = new QComboBox;
  for (int id : object_ids) object_->addItem(QString("obj %1").arg(id), id);
  object_->setObjectName("obj_id");
  object_->setToolTip("The object of the open dataset to train for (its mesh from models/)");
  features_ = new QComboBox;
  features_->setObjectName("patch.feature_set");
  features_->addItem("RGB-D (gradients + normals)", "rgbd");
  features_->addItem("RGB (gradients only)", "rgb");
  features_->addItem("Depth (normals only)", "depth");
  features_->setToolTip("Modalities of the patch features (the paper's modality study)");
  output_ = new QLineEdit;
  output_->setToolTip("Forest file to write (.lchf); written only when training completes");
  auto* browse = new QPushButton("...");
  browse->setToolTip("Choose where the forest file goes");
  auto* out_row = new QHBoxLayout;
  out_row->addWidget(output_);
  out_row->addWidget(browse);
  error_ = new QLabel;
  error_->setStyleSheet("color: #d04040");
  error_->setWordWrap(true);

  auto* form = new QFormLayout;
  form->addRow("Object", object_);
  const MoreOptions more = makeMoreOptions();
  // Every number and switch of the request, from the core's table (lchf/train_option_table.h).
  fields_ = std::make_unique<OptionFields<detector::TrainRequest>>(detector::trainOptionTable(),
                                                                   detector::describeTrainOption, form, more.form);
  fields_->show(base_);
  form->addRow("Features", features_);
  form->addRow("Output", out_row);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText("Train");
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(more.toggle);
  layout->addWidget(more.panel);
  layout->addWidget(error_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &TrainDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &TrainDialog::reject);
  connect(object_, &QComboBox::currentIndexChanged, this, &TrainDialog::updateDefaultPath);
  connect(output_, &QLineEdit::textEdited, this, [this] { output_edited_ = true; });
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString file = QFileDialog::getSaveFileName(this, "Forest File", output_->text(), "Forests (*.lchf)");
    if (!file.isEmpty()) setOutputPath(file);
  });
  updateDefaultPath();
}

void TrainDialog::updateDefaultPath() {
  if (output_edited_) return;
  output_->setText(QDir(default_dir_).filePath(QString("obj_%1.lchf").arg(object_->currentData().toInt(), 6, 10, QChar('0'))));
}

detector::TrainRequest TrainDialog::request() const {
  detector::TrainRequest r = fields_->read(base_);
  r.obj_id = object_->currentData().toInt();
  r.patch.feature_set = detector::parseFeatureSet(features_->currentData().toString().toStdString());
  return r;
}

QString TrainDialog::outputPath() const { return output_->text().trimmed(); }

QString TrainDialog::validationError() const {
  if (object_->count() == 0) return "the dataset has no objects to train for";
  if (std::string e = request().validate(); !e.empty()) return QString::fromStdString(e);
  const QFileInfo out(outputPath());
  if (outputPath().isEmpty()) return "choose an output file";
  if (!out.absoluteDir().exists()) return "the output folder does not exist: " + out.absolutePath();
  return {};
}

void TrainDialog::accept() {
  const QString e = validationError();
  error_->setText(e);
  if (e.isEmpty()) QDialog::accept();
}

void TrainDialog::setObject(int obj_id) { object_->setCurrentIndex(object_->findData(obj_id)); }
void TrainDialog::setRequest(const detector::TrainRequest& request) {
  base_ = request;
  fields_->show(request);
  if (const int index = object_->findData(request.obj_id); index >= 0) object_->setCurrentIndex(index);
  features_->setCurrentIndex(std::max(0, features_->findData(QString::fromStdString(detector::featureSetName(request.patch.feature_set)))));
}
void TrainDialog::setOutputPath(const QString& path) {
  output_edited_ = true;
  output_->setText(path);
}

}  // namespace lchf::widgets
