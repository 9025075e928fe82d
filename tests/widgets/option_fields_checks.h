#pragma once
// The fields of an option table in a form (widgets/option_fields.h) walked as a user would:
// every option has a field named after its member, with the table's limits and a tooltip;
// changing the field changes that member of what the form reads, to a valid value.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <cmath>
#include <functional>
#include <vector>

#include "util/option_table.h"

namespace lchf::test {

// `root` holds the form, `read` returns what it shows now, `defaults` what it showed at first.
template <class Owner>
void expectFieldsFollowTheTable(QWidget* root, const std::vector<OptionSpec<Owner>>& table,
                                const std::function<Owner()>& read, const Owner& defaults) {
  for (const OptionSpec<Owner>& spec : table) {
    QWidget* field = root->findChild<QWidget*>(QString::fromStdString(spec.member));
    ASSERT_NE(field, nullptr) << spec.member;
    EXPECT_FALSE(field->toolTip().isEmpty()) << spec.member;
    double other = 0.0;
    if (spec.isSwitch()) {
      auto* box = qobject_cast<QCheckBox*>(field);
      ASSERT_NE(box, nullptr) << spec.member;
      box->setChecked(!box->isChecked());
      other = box->isChecked() ? 1.0 : 0.0;
    } else if (!spec.choices.empty()) {
      auto* menu = qobject_cast<QComboBox*>(field);
      ASSERT_NE(menu, nullptr) << spec.member;
      ASSERT_EQ(menu->count(), static_cast<int>(spec.choices.size())) << spec.member;
      for (int i = 0; i < menu->count(); ++i) EXPECT_EQ(menu->itemData(i).toInt(), spec.choices[i]) << spec.member;
      menu->setCurrentIndex(menu->currentIndex() == 0 ? menu->count() - 1 : 0);
      other = menu->currentData().toInt();
    } else if (spec.isInteger()) {
      auto* box = qobject_cast<QSpinBox*>(field);
      ASSERT_NE(box, nullptr) << spec.member;
      EXPECT_EQ(box->minimum(), spec.low) << spec.member;
      EXPECT_EQ(box->maximum(), spec.high) << spec.member;
      box->setValue(box->value() == box->maximum() ? box->minimum() : box->maximum());
      other = box->value();
    } else {
      auto* box = qobject_cast<QDoubleSpinBox*>(field);
      ASSERT_NE(box, nullptr) << spec.member;
      // The open end: one step of the shown decimals inside it.
      EXPECT_NEAR(box->minimum(), spec.low_open ? spec.low + std::pow(10.0, -spec.decimals) : spec.low, 1e-12) << spec.member;
      EXPECT_EQ(box->maximum(), spec.high) << spec.member;
      EXPECT_TRUE(spec.accepts(box->minimum())) << spec.member;
      box->setValue(box->value() == box->maximum() ? box->minimum() : box->maximum());
      other = box->value();
    }
    const Owner shown = read();
    EXPECT_EQ(spec.get(shown), other) << spec.member;
    EXPECT_NE(spec.get(shown), spec.get(defaults)) << spec.member;
    EXPECT_EQ(shown.validate(), "") << spec.member;
  }
}

}  // namespace lchf::test
