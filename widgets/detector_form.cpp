#include "detector_form.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"

namespace lchf::widgets {
namespace {

using detector::DetectorOptionSpec;

// The field of one option: a check box, a menu of the choices, or a spin box with the table's
// limits (an open lower limit starts one step of the shown decimals above it).
QWidget* makeField(const DetectorOptionSpec& spec) {
  QWidget* field = nullptr;
  if (spec.isSwitch()) {
    field = new QCheckBox;
  } else if (!spec.choices.empty()) {
    auto* menu = new QComboBox;
    for (size_t i = 0; i < spec.choices.size(); ++i) {
      const QString name = i < spec.choice_names.size() ? QString::fromStdString(spec.choice_names[i])
                                                         : QString::number(spec.choices[i]);
      menu->addItem(name, spec.choices[i]);
    }
    field = menu;
  } else if (spec.isInteger()) {
    auto* box = new QSpinBox;
    box->setRange(static_cast<int>(spec.low), static_cast<int>(spec.high));
    field = box;
  } else {
    auto* box = new QDoubleSpinBox;
    box->setDecimals(spec.decimals);
    box->setRange(spec.low_open ? spec.low + std::pow(10.0, -spec.decimals) : spec.low, spec.high);
    box->setSingleStep(spec.step);
    field = box;
  }
  field->setObjectName(QString::fromStdString(spec.member));
  field->setToolTip(QString::fromStdString(detector::describeOption(spec)));
  return field;
}

double fieldValue(const QWidget* field) {
  if (auto* box = qobject_cast<const QCheckBox*>(field)) return box->isChecked() ? 1.0 : 0.0;
  if (auto* menu = qobject_cast<const QComboBox*>(field)) return menu->currentData().toInt();
  if (auto* box = qobject_cast<const QSpinBox*>(field)) return box->value();
  return qobject_cast<const QDoubleSpinBox*>(field)->value();
}

void setFieldValue(QWidget* field, double value) {
  if (auto* box = qobject_cast<QCheckBox*>(field)) return box->setChecked(value != 0.0);
  if (auto* menu = qobject_cast<QComboBox*>(field))
    return menu->setCurrentIndex(std::max(0, menu->findData(static_cast<int>(value))));
  if (auto* box = qobject_cast<QSpinBox*>(field)) return box->setValue(static_cast<int>(std::llround(value)));
  qobject_cast<QDoubleSpinBox*>(field)->setValue(value);
}

}  // namespace

DetectorForm::DetectorForm(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  auto* more = new QWidget;
  auto* more_form = new QFormLayout(more);
  more_form->setContentsMargins(0, 0, 0, 0);
  preset_ = new QComboBox;
  preset_->setObjectName("preset");
  QString preset_tip = "Sets every field below to a named configuration (the fields stay editable):";
  for (const std::string& name : detector::detectorPresetNames()) {
    preset_->addItem(QString::fromStdString(name));
    preset_tip += QString("\n%1: %2").arg(QString::fromStdString(name), QString::fromStdString(detector::detectorPresetSummary(name)));
  }
  preset_->setToolTip(preset_tip);
  form->addRow("Preset", preset_);
  trees_ = new QSpinBox;
  trees_->setRange(0, 1000);
  trees_->setToolTip("Trees of each forest that vote: the first n (0 = all)");
  form->addRow("Trees", trees_);
  for (const DetectorOptionSpec& spec : detector::detectorOptionTable()) {
    QWidget* field = makeField(spec);
    (spec.advanced ? more_form : form)->addRow(QString::fromStdString(spec.label), field);
    fields_.push_back(field);
    if (auto* box = qobject_cast<QCheckBox*>(field)) connect(box, &QCheckBox::toggled, this, &DetectorForm::changed);
    if (auto* menu = qobject_cast<QComboBox*>(field))
      connect(menu, &QComboBox::currentIndexChanged, this, &DetectorForm::changed);
    if (auto* box = qobject_cast<QSpinBox*>(field)) connect(box, &QSpinBox::valueChanged, this, &DetectorForm::changed);
    if (auto* box = qobject_cast<QDoubleSpinBox*>(field))
      connect(box, &QDoubleSpinBox::valueChanged, this, &DetectorForm::changed);
  }
  auto* toggle = new QToolButton;
  toggle->setObjectName("more_options");
  toggle->setText("More options");
  toggle->setCheckable(true);
  toggle->setArrowType(Qt::RightArrow);
  toggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  more->setVisible(false);
  connect(toggle, &QToolButton::toggled, this, [toggle, more](bool open) {
    more->setVisible(open);
    toggle->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
  });
  layout->addLayout(form);
  layout->addWidget(toggle);
  layout->addWidget(more);
  setOptions({});
  connect(trees_, &QSpinBox::valueChanged, this, &DetectorForm::changed);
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
  detector::DetectorOptions o = base_;  // the members without a field stay as set
  const auto& table = detector::detectorOptionTable();
  for (size_t i = 0; i < table.size(); ++i) table[i].set(&o, fieldValue(fields_[i]));
  o.keep_trace = true;  // the inspector shows it
  return o;
}

void DetectorForm::setOptions(const detector::DetectorOptions& o) {
  base_ = o;
  const auto& table = detector::detectorOptionTable();
  for (size_t i = 0; i < table.size(); ++i) setFieldValue(fields_[i], table[i].get(o));
}

int DetectorForm::maxTrees() const { return trees_->value(); }

void DetectorForm::setIterations(int iterations) {
  const auto& table = detector::detectorOptionTable();
  for (size_t i = 0; i < table.size(); ++i)
    if (table[i].member == "iterations") setFieldValue(fields_[i], iterations);
}

}  // namespace lchf::widgets
