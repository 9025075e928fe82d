#include "detector_form.h"

#include <QComboBox>
#include <QFormLayout>
#include <QVBoxLayout>

#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"

namespace lchf::widgets {

DetectorForm::DetectorForm(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* form = new QFormLayout;
  const MoreOptions more = makeMoreOptions();
  preset_ = new QComboBox;
  preset_->setObjectName("preset");
  QString preset_tip = "Sets every field below to a named configuration (the fields stay editable):";
  for (const std::string& name : detector::detectorPresetNames()) {
    preset_->addItem(QString::fromStdString(name));
    preset_tip += QString("\n%1: %2").arg(QString::fromStdString(name), QString::fromStdString(detector::detectorPresetSummary(name)));
  }
  preset_->setToolTip(preset_tip);
  form->addRow("Preset", preset_);
  fields_ = std::make_unique<OptionFields<detector::DetectorOptions>>(detector::detectorOptionTable(),
                                                                      detector::describeOption, form, more.form);
  fields_->onChange(this, [this] { emit changed(); });
  layout->addLayout(form);
  layout->addWidget(more.toggle);
  layout->addWidget(more.panel);
  setOptions({});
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
  detector::DetectorOptions o = fields_->read(base_);  // the members without a field stay as set
  o.keep_trace = true;  // the inspector shows it
  return o;
}

void DetectorForm::setOptions(const detector::DetectorOptions& o) {
  base_ = o;
  fields_->show(o);
}


void DetectorForm::setIterations(int iterations) {
  OptionFields<detector::DetectorOptions>::setValue(fields_->field("latent.iterations"), iterations);
}

}  // namespace lchf::widgets
