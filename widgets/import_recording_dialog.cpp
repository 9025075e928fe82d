#include "import_recording_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace lchf::widgets {
namespace {

// A line edit with a browse button beside it.
QWidget* withBrowse(QLineEdit* edit, const QString& label, std::function<QString()> choose) {
  auto* row = new QWidget;
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(edit, 1);
  auto* browse = new QPushButton(label);
  QObject::connect(browse, &QPushButton::clicked, edit, [edit, choose] {
    const QString chosen = choose();
    if (!chosen.isEmpty()) edit->setText(chosen);
  });
  layout->addWidget(browse);
  return row;
}

QDoubleSpinBox* numberBox(double low, double high, int decimals, double value, const QString& special = {}) {
  auto* box = new QDoubleSpinBox;
  box->setRange(low, high);
  box->setDecimals(decimals);
  box->setValue(value);
  if (!special.isEmpty()) box->setSpecialValueText(special);
  return box;
}

}  // namespace

ImportRecordingDialog::ImportRecordingDialog(const QString& dataset, QWidget* parent) : QDialog(parent) {
  setWindowTitle("Import Recording");
  auto* form = new QFormLayout;
  source_ = new QLineEdit;
  source_->setPlaceholderText("folder with rgb.txt and depth.txt (TUM), or color/ and depth/; or a colour image");
  form->addRow("Recording", withBrowse(source_, "Folder...", [this] {
                 return QFileDialog::getExistingDirectory(this, "Recording folder");
               }));
  depth_file_ = new QLineEdit;
  depth_file_->setPlaceholderText("only for a single pair: its depth image");
  form->addRow("Depth image", withBrowse(depth_file_, "File...", [this] {
                 return QFileDialog::getOpenFileName(this, "Depth image (16-bit)", {}, "Images (*.png *.tif *.tiff)");
               }));
  dataset_ = new QLineEdit(dataset);
  dataset_->setPlaceholderText("BOP dataset to add the scene to (created when new)");
  form->addRow("Into dataset", withBrowse(dataset_, "Folder...", [this] {
                 return QFileDialog::getExistingDirectory(this, "BOP dataset");
               }));
  scene_ = new QSpinBox;
  scene_->setRange(-1, 999999);
  scene_->setValue(-1);
  scene_->setSpecialValueText("next free");
  form->addRow("Scene id", scene_);
  calibration_ = new QLineEdit;
  calibration_->setPlaceholderText("OpenCV or ROS camera_info calibration file (or the numbers below)");
  form->addRow("Calibration", withBrowse(calibration_, "File...", [this] {
                 return QFileDialog::getOpenFileName(this, "Calibration", {}, "Calibration (*.yaml *.yml *.json *.xml)");
               }));
  auto* numbers = new QWidget;
  auto* numbers_layout = new QHBoxLayout(numbers);
  numbers_layout->setContentsMargins(0, 0, 0, 0);
  const char* names[4] = {"fx", "fy", "cx", "cy"};
  for (int i = 0; i < 4; ++i) {
    intrinsics_[i] = numberBox(0.0, 100000.0, 3, 0.0, QString(names[i]) + " from the file");
    intrinsics_[i]->setToolTip(QString(names[i]) + " in pixels; replaces the calibration file's");
    numbers_layout->addWidget(intrinsics_[i]);
  }
  form->addRow("fx fy cx cy", numbers);
  depth_scale_ = numberBox(0.0001, 1000.0, 4, 1.0);
  depth_scale_->setToolTip("Millimetres per stored depth unit: 1 for millimetre PNGs, 0.2 for TUM (5000 per metre)");
  form->addRow("Depth scale (mm per unit)", depth_scale_);
  every_ = new QSpinBox;
  every_->setRange(1, 1000);
  form->addRow("Keep every n-th frame", every_);
  min_sharpness_ = numberBox(0.0, 0.99, 2, 0.0, "keep all");
  min_sharpness_->setToolTip("Drop frames whose sharpness is below this share of the recording's median (e.g. 0.5)");
  form->addRow("Drop blurred frames below", min_sharpness_);
  min_motion_ = numberBox(0.0, 10000.0, 0, 0.0, "every frame");
  min_motion_->setToolTip("Keyframes by camera motion: the frames are tracked and one is kept when the camera moved "
                          "this many millimetres since the last one kept");
  form->addRow("Keyframes every (mm of motion)", min_motion_);
  max_time_ = numberBox(0.0, 1.0, 3, 0.02);
  max_time_->setToolTip("TUM layout: seconds between a colour and a depth image that still pair");
  form->addRow("Pairing tolerance (s)", max_time_);
  keep_going_ = new QCheckBox("Skip frames that cannot be read (they are reported)");
  form->addRow("", keep_going_);
  problem_ = new QLabel;
  problem_->setStyleSheet("color: #ef5350");
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText("Import");
  ok_ = buttons->button(QDialogButtonBox::Ok);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(problem_);
  layout->addWidget(buttons);
  for (QLineEdit* edit : {source_, depth_file_, dataset_, calibration_}) connect(edit, &QLineEdit::textChanged, this, &ImportRecordingDialog::updateState);
  for (QDoubleSpinBox* box : intrinsics_) connect(box, &QDoubleSpinBox::valueChanged, this, &ImportRecordingDialog::updateState);
  updateState();
}

void ImportRecordingDialog::updateState() {
  QString problem;
  bool any_number = false, all_numbers = true;
  for (QDoubleSpinBox* box : intrinsics_) any_number |= box->value() > 0.0, all_numbers &= box->value() > 0.0;
  if (source_->text().trimmed().isEmpty()) problem = "Choose the recording";
  else if (dataset_->text().trimmed().isEmpty()) problem = "Choose the dataset to import into";
  else if (calibration_->text().trimmed().isEmpty() && any_number && !all_numbers) problem = "Without a calibration file give fx, fy, cx and cy";
  problem_->setText(problem);
  ok_->setEnabled(problem.isEmpty());
}

std::vector<std::filesystem::path> ImportRecordingDialog::sources() const {
  std::vector<std::filesystem::path> out{source_->text().trimmed().toStdString()};
  if (!depth_file_->text().trimmed().isEmpty()) out.push_back(depth_file_->text().trimmed().toStdString());
  return out;
}

recording::ImportOptions ImportRecordingDialog::options() const {
  recording::ImportOptions o;
  o.dataset = dataset_->text().trimmed().toStdString();
  o.scene_id = scene_->value();
  if (!calibration_->text().trimmed().isEmpty()) o.calibration = calibration_->text().trimmed().toStdString();
  std::optional<double>* fields[4] = {&o.fx, &o.fy, &o.cx, &o.cy};
  for (int i = 0; i < 4; ++i) {
    if (intrinsics_[i]->value() > 0.0) *fields[i] = intrinsics_[i]->value();
  }
  o.depth_scale_mm = depth_scale_->value();
  o.every = every_->value();
  o.min_sharpness = min_sharpness_->value();
  o.min_motion_mm = min_motion_->value();
  o.keep_going = keep_going_->isChecked();
  return o;
}

double ImportRecordingDialog::maxTimeDifference() const { return max_time_->value(); }

}  // namespace lchf::widgets
