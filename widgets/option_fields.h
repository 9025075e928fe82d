#pragma once
// The fields of an option table (util/option_table.h) in a Qt form: a check box for a switch, a
// menu for choices, a spin box with the table's limits otherwise; tooltip the caller's
// description, object name the member's. The Detector form and the Train Forest dialog are
// made with it, so their limits are the core's.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QSpinBox>
#include <QString>
#include <QToolButton>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "util/option_table.h"

namespace lchf::widgets {

// The "More options" part of such a form: a hidden form for the advanced rows and the toggle
// (object name "more_options") that shows and hides it. The caller lays out both.
struct MoreOptions {
  QToolButton* toggle = nullptr;
  QWidget* panel = nullptr;
  QFormLayout* form = nullptr;
};

inline MoreOptions makeMoreOptions() {
  MoreOptions m;
  m.panel = new QWidget;
  m.form = new QFormLayout(m.panel);
  m.form->setContentsMargins(0, 0, 0, 0);
  m.panel->setVisible(false);
  m.toggle = new QToolButton;
  m.toggle->setObjectName("more_options");
  m.toggle->setText("More options");
  m.toggle->setCheckable(true);
  m.toggle->setArrowType(Qt::RightArrow);
  m.toggle->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  QObject::connect(m.toggle, &QToolButton::toggled, m.toggle, [toggle = m.toggle, panel = m.panel](bool open) {
    panel->setVisible(open);
    toggle->setArrowType(open ? Qt::DownArrow : Qt::RightArrow);
  });
  return m;
}

template <class Owner>
class OptionFields {
 public:
  using Spec = OptionSpec<Owner>;
  using Describe = std::function<std::string(const Spec&)>;

  // One row per option of `table` in `form`, the advanced ones in `more` (when not null).
  OptionFields(const std::vector<Spec>& table, const Describe& describe, QFormLayout* form, QFormLayout* more)
      : table_(table) {
    for (const Spec& spec : table_) {
      QWidget* field = makeField(spec);
      field->setToolTip(QString::fromStdString(describe(spec)));
      (spec.advanced && more != nullptr ? more : form)->addRow(QString::fromStdString(spec.label), field);
      fields_.push_back(field);
    }
  }

  // `base` with every field's value. A real whose field shows `base`'s value at the field's
  // decimals keeps `base`'s own (2/3 stays 2/3, not the 0.667 shown).
  Owner read(Owner base) const {
    for (size_t i = 0; i < table_.size(); ++i) {
      const Spec& spec = table_[i];
      const double shown = value(fields_[i]);
      if (spec.isReal()) {
        const double scale = std::pow(10.0, spec.decimals);
        if (std::round(spec.get(base) * scale) == std::round(shown * scale)) continue;
      }
      spec.set(&base, shown);
    }
    return base;
  }

  void show(const Owner& o) {
    for (size_t i = 0; i < table_.size(); ++i) setValue(fields_[i], table_[i].get(o));
  }

  QWidget* field(const std::string& member) const {
    for (size_t i = 0; i < table_.size(); ++i)
      if (table_[i].member == member) return fields_[i];
    return nullptr;
  }
  const std::vector<QWidget*>& fields() const { return fields_; }

  // Calls `f` whenever a field's value changes.
  template <class F>
  void onChange(QObject* receiver, F f) const {
    for (QWidget* field : fields_) {
      if (auto* box = qobject_cast<QCheckBox*>(field)) QObject::connect(box, &QCheckBox::toggled, receiver, f);
      if (auto* menu = qobject_cast<QComboBox*>(field)) QObject::connect(menu, &QComboBox::currentIndexChanged, receiver, f);
      if (auto* box = qobject_cast<QSpinBox*>(field)) QObject::connect(box, &QSpinBox::valueChanged, receiver, f);
      if (auto* box = qobject_cast<QDoubleSpinBox*>(field)) QObject::connect(box, &QDoubleSpinBox::valueChanged, receiver, f);
    }
  }

  static double value(const QWidget* field) {
    if (auto* box = qobject_cast<const QCheckBox*>(field)) return box->isChecked() ? 1.0 : 0.0;
    if (auto* menu = qobject_cast<const QComboBox*>(field)) return menu->currentData().toInt();
    if (auto* box = qobject_cast<const QSpinBox*>(field)) return box->value();
    return qobject_cast<const QDoubleSpinBox*>(field)->value();
  }

  static void setValue(QWidget* field, double value) {
    if (auto* box = qobject_cast<QCheckBox*>(field)) return box->setChecked(value != 0.0);
    if (auto* menu = qobject_cast<QComboBox*>(field))
      return menu->setCurrentIndex(std::max(0, menu->findData(static_cast<int>(value))));
    if (auto* box = qobject_cast<QSpinBox*>(field)) return box->setValue(static_cast<int>(std::llround(value)));
    qobject_cast<QDoubleSpinBox*>(field)->setValue(value);
  }

 private:
  // An open lower limit starts one step of the shown decimals above it.
  static QWidget* makeField(const Spec& spec) {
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
    return field;
  }

  const std::vector<Spec>& table_;
  std::vector<QWidget*> fields_;  // one per row of the table, in its order
};

}  // namespace lchf::widgets
