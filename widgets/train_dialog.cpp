#include "train_dialog.h"

#include <QCheckBox>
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
#include <QSpinBox>

namespace lchf::widgets {
namespace {

QSpinBox* intField(int low, int high, int value, const QString& tip) {
  auto* box = new QSpinBox;
  box->setRange(low, high);
  box->setValue(value);
  box->setToolTip(tip);
  return box;
}

}  // namespace

TrainDialog::TrainDialog(const std::vector<int>& object_ids, const QString& default_dir, QWidget* parent)
    : QDialog(parent), default_dir_(default_dir) {
  setWindowTitle("Train Forest");
  const detector::TrainRequest defaults;
  object_ = new QComboBox;
  for (int id : object_ids) object_->addItem(QString("obj %1").arg(id), id);
  object_->setToolTip("The object of the open dataset to train for (its mesh from models/)");
  trees_ = intField(1, 100, defaults.forest.trees, "Number of trees (the paper uses 10)");
  patch_fraction_ = new QComboBox;
  for (const auto& [label, value] : std::vector<std::pair<QString, double>>{{"1/3", 1.0 / 3}, {"1/2", 0.5}, {"2/3", 2.0 / 3},
                                                                          {"4/5", 0.8}, {"1", 1.0}}) {
    patch_fraction_->addItem(label, value);
  }
  patch_fraction_->setCurrentIndex(2);
  patch_fraction_->setToolTip("Patch side as a fraction of the object's largest bounding-box side (Eq. 5)");
  level_ = intField(0, 4, defaults.training.viewpoints.level, "Icosahedron subdivision level of the training views: 12, 42, 162, 642, 2562");
  in_plane_ = intField(1, 36, defaults.training.viewpoints.in_plane_rotations, "Camera rolls per viewpoint");
  upper_ = new QCheckBox;
  upper_->setChecked(defaults.training.viewpoints.upper_hemisphere_only);
  upper_->setToolTip("Train on views from above only (objects standing on a table)");
  sensor_ = new QCheckBox;
  sensor_->setChecked(defaults.training.simulate_sensor);
  sensor_->setToolTip("Pass the training renders through the depth-sensor model (noise, quantisation, dropout at "
                      "edges), so the depth features learn from depth as a sensor gives it");
  background_frames_ = intField(0, 1000, defaults.background_frames,
                                "Generic background frames (bins and tables with clutter, no object) the leaves' "
                                "background and colour priors are learnt from (0 = the paper: every leaf starts at p_fg = 1)");
  depth_ = intField(1, 30, defaults.forest.max_depth, "Maximum tree depth");
  min_samples_ = intField(1, 10000, defaults.forest.min_samples, "A node with fewer patches becomes a leaf");
  candidates_ = intField(1, 1000, defaults.forest.candidate_templates, "Random templates tried per node");
  stride_ = intField(1, 64, defaults.training.patch_stride_px, "Training patch centres every n pixels on the object");
  features_ = new QComboBox;
  features_->addItem("RGB-D (gradients + normals)", "rgbd");
  features_->addItem("RGB (gradients only)", "rgb");
  features_->addItem("Depth (normals only)", "depth");
  features_->setToolTip("Modalities of the patch features (the paper's modality study)");
  seed_ = intField(0, 1 << 30, static_cast<int>(defaults.forest.seed), "Random seed: training is deterministic for a seed");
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
  form->addRow("Trees", trees_);
  form->addRow("Patch fraction", patch_fraction_);
  form->addRow("Viewpoint level", level_);
  form->addRow("In-plane rotations", in_plane_);
  form->addRow("Upper hemisphere only", upper_);
  form->addRow("Simulate the depth sensor", sensor_);
  form->addRow("Background frames", background_frames_);
  form->addRow("Max depth", depth_);
  form->addRow("Min samples", min_samples_);
  form->addRow("Candidate templates", candidates_);
  form->addRow("Patch stride (px)", stride_);
  form->addRow("Features", features_);
  form->addRow("Seed", seed_);
  form->addRow("Output", out_row);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText("Train");
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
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
  detector::TrainRequest r;
  r.obj_id = object_->currentData().toInt();
  r.patch_fraction = patch_fraction_->currentData().toDouble();
  r.forest.trees = trees_->value();
  r.forest.max_depth = depth_->value();
  r.forest.min_samples = min_samples_->value();
  r.forest.candidate_templates = candidates_->value();
  r.forest.seed = static_cast<uint64_t>(seed_->value());
  r.training.viewpoints.level = level_->value();
  r.training.viewpoints.in_plane_rotations = in_plane_->value();
  r.training.viewpoints.upper_hemisphere_only = upper_->isChecked();
  r.training.simulate_sensor = sensor_->isChecked();
  r.training.patch_stride_px = stride_->value();
  r.background_frames = background_frames_->value();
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
void TrainDialog::setTrees(int trees) { trees_->setValue(trees); }
void TrainDialog::setViewpointLevel(int level) { level_->setValue(level); }
void TrainDialog::setOutputPath(const QString& path) {
  output_edited_ = true;
  output_->setText(path);
}

}  // namespace lchf::widgets
