#include "detector_form.h"

#include "lchf/detector_presets.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSpinBox>
#include <algorithm>

namespace lchf::widgets {
namespace {

QSpinBox* intField(int low, int high, const QString& tip) {
  auto* box = new QSpinBox;
  box->setRange(low, high);
  box->setToolTip(tip);
  return box;
}

QDoubleSpinBox* realField(double low, double high, double step, int decimals, const QString& tip) {
  auto* box = new QDoubleSpinBox;
  box->setRange(low, high);
  box->setSingleStep(step);
  box->setDecimals(decimals);
  box->setToolTip(tip);
  return box;
}

}  // namespace

DetectorForm::DetectorForm(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  form->setContentsMargins(0, 0, 0, 0);
  iterations_ = intField(0, 20, "Latent-class iterations before the final vote (Algorithm 1); 0 = plain Hough forest");
  trees_ = intField(0, 100, "Trees of each forest that vote: the first n (0 = all)");
  trees_per_iteration_ = intField(0, 100, "Trees voting per iteration: 0 splits the forest in two halves that alternate "
                                          "(co-training); k draws k trees at random (bagging)");
  update_rate_ = realField(0.05, 1.0, 0.05, 2, "Damping of the latent-class update: p_fg moves this far towards the "
                                              "round's foreground fraction (1 = the paper's Eq. 9)");
  hypotheses_ = intField(1, 100, "N: vote peaks kept per object (non-maximum suppression in the 2D vote map)");
  stride_ = intField(1, 32, "Patch centres every n pixels (only pixels with valid depth)");
  min_score_ = realField(0.0, 1.0, 0.01, 3, "Vote score a hypothesis needs to be valid during the iterations "
                                            "(about the fraction of the object's patches agreeing on the pose)");
  verify_ = intField(0, 20, "Rotation modes per hypothesis verified by rendering against the depth (0 = the "
                            "paper's single rotation mode)");
  min_verification_ = realField(0.0, 1.0, 0.05, 2, "With verification: score a final hypothesis needs to be valid");
  silhouette_scoring_ = new QCheckBox;
  silhouette_scoring_->setToolTip("With verification: score hypotheses by how much their silhouette stands out of the "
                                  "measured depth and how much of them the depth confirms (rejects meshes fitted into "
                                  "real clutter)");
  min_contrast_ = realField(0.0, 1.0, 0.05, 2, "With silhouette scoring: share of the measured pixels just outside a "
                                               "valid hypothesis' silhouette that must lie behind it (0 = any)");
  pose_search_ = intField(0, 20, "With verification: poses found by searching the depth and colour around each peak "
                                 "that join the verified candidates (0 = the vote modes only); for piles");
  axis_turns_ = intField(0, 360, "With verification: for an object that is nearly a surface of revolution (a cup), the "
                                 "chosen pose turned about its axis in n steps joins the candidates (0 = off)");
  explain_away_ = intField(0, 10, "With verification: passes in which the patches on pixels the valid hypotheses explain "
                                 "stop voting and the peaks of the remaining votes are verified too (instances side by "
                                 "side in a pile; 0 = off)");
  verify_iterations_ = new QCheckBox;
  verify_iterations_->setToolTip("Verify in every iteration, so only verified hypotheses label foreground (about 5x slower)");
  in_plane_search_ = new QComboBox;
  for (int n : {1, 2, 4, 8}) in_plane_search_->addItem(n == 1 ? QString("off (the paper)") : QString("%1 turns of %2 deg").arg(n).arg(360 / n), n);
  in_plane_search_->setToolTip("Also match the templates turned about the viewing ray: finds objects at in-plane "
                               "rotations the training views do not show (lying in a bin), at a multiple of the time");
  background_prior_ = new QCheckBox;
  background_prior_->setToolTip("Start the leaves from the forest's background and colour priors (learnt at training from "
                                "generic background frames) instead of the paper's p_fg = 1");
  icp_ = new QCheckBox;
  icp_->setToolTip("Refine final hypotheses with ICP (PCL) on the scene points of their occlusion-aware masks");
  seed_ = intField(0, 1 << 30, "Random seed of the tree bagging");
  preset_ = new QComboBox;
  preset_->setObjectName("preset");
  QString preset_tip = "Sets every field below to a named configuration (the fields stay editable):";
  for (const std::string& name : detector::detectorPresetNames()) {
    preset_->addItem(QString::fromStdString(name));
    preset_tip += QString("\n%1: %2").arg(QString::fromStdString(name), QString::fromStdString(detector::detectorPresetSummary(name)));
  }
  preset_->setToolTip(preset_tip);
  form->addRow("Preset", preset_);
  form->addRow("Iterations", iterations_);
  form->addRow("Trees", trees_);
  form->addRow("Trees per iteration", trees_per_iteration_);
  form->addRow("Update rate", update_rate_);
  form->addRow("Hypotheses", hypotheses_);
  form->addRow("Stride (px)", stride_);
  form->addRow("Min score", min_score_);
  form->addRow("Verified rotations", verify_);
  form->addRow("Min verification", min_verification_);
  form->addRow("Silhouette scoring", silhouette_scoring_);
  form->addRow("Min silhouette contrast", min_contrast_);
  form->addRow("Pose search", pose_search_);
  form->addRow("Turns about the axis", axis_turns_);
  form->addRow("Explaining away", explain_away_);
  form->addRow("Verify every iteration", verify_iterations_);
  form->addRow("In-plane search", in_plane_search_);
  form->addRow("Background priors", background_prior_);
  form->addRow("ICP refinement", icp_);
  form->addRow("Seed", seed_);
  setOptions({});
  for (QSpinBox* box : {iterations_, trees_, trees_per_iteration_, hypotheses_, stride_, verify_, pose_search_, axis_turns_, explain_away_, seed_}) {
    connect(box, &QSpinBox::valueChanged, this, &DetectorForm::changed);
  }
  for (QDoubleSpinBox* box : {min_score_, min_verification_, min_contrast_, update_rate_}) connect(box, &QDoubleSpinBox::valueChanged, this, &DetectorForm::changed);
  for (QCheckBox* box : {icp_, verify_iterations_, background_prior_, silhouette_scoring_}) connect(box, &QCheckBox::toggled, this, &DetectorForm::changed);
  connect(in_plane_search_, &QComboBox::currentIndexChanged, this, &DetectorForm::changed);
  connect(preset_, &QComboBox::activated, this, [this](int index) {
    setOptions(detector::detectorPreset(preset_->itemText(index).toStdString()));
  });
}

void DetectorForm::applyPreset(const std::string& name) {
  const int index = preset_->findText(QString::fromStdString(name));
  if (index < 0) return;
  preset_->setCurrentIndex(index);
  setOptions(detector::detectorPreset(name));
}

detector::DetectorOptions DetectorForm::options() const {
  detector::DetectorOptions o = base_;  // the fields the form does not show stay as set
  o.iterations = iterations_->value();
  o.trees_per_iteration = trees_per_iteration_->value();
  o.foreground_update_rate = update_rate_->value();
  o.max_hypotheses = hypotheses_->value();
  o.stride_px = stride_->value();
  o.min_score = min_score_->value();
  o.verify_rotations = verify_->value();
  o.min_verification = min_verification_->value();
  o.silhouette_scoring = silhouette_scoring_->isChecked();
  o.min_silhouette_contrast = min_contrast_->value();
  o.pose_search = pose_search_->value();
  o.axis_turns = axis_turns_->value();
  o.explain_away_passes = explain_away_->value();
  o.verify_iterations = verify_iterations_->isChecked();
  o.in_plane_search = in_plane_search_->currentData().toInt();
  o.background_prior = background_prior_->isChecked();
  o.icp_refine = icp_->isChecked();
  o.seed = static_cast<uint64_t>(seed_->value());
  o.keep_trace = true;  // the inspector shows it
  return o;
}

void DetectorForm::setOptions(const detector::DetectorOptions& o) {
  base_ = o;
  iterations_->setValue(o.iterations);
  trees_per_iteration_->setValue(o.trees_per_iteration);
  update_rate_->setValue(o.foreground_update_rate);
  hypotheses_->setValue(o.max_hypotheses);
  stride_->setValue(o.stride_px);
  min_score_->setValue(o.min_score);
  verify_->setValue(o.verify_rotations);
  min_verification_->setValue(o.min_verification);
  silhouette_scoring_->setChecked(o.silhouette_scoring);
  min_contrast_->setValue(o.min_silhouette_contrast);
  pose_search_->setValue(o.pose_search);
  axis_turns_->setValue(o.axis_turns);
  explain_away_->setValue(o.explain_away_passes);
  verify_iterations_->setChecked(o.verify_iterations);
  in_plane_search_->setCurrentIndex(std::max(0, in_plane_search_->findData(o.in_plane_search)));
  background_prior_->setChecked(o.background_prior);
  icp_->setChecked(o.icp_refine);
  seed_->setValue(static_cast<int>(o.seed));
}

int DetectorForm::maxTrees() const { return trees_->value(); }
void DetectorForm::setIterations(int iterations) { iterations_->setValue(iterations); }

}  // namespace lchf::widgets
