// The Detector form's preset menu: each preset sets every field, the members the form does not
// show keep the preset's values, and the form starts at the default (accurate) preset.
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <cmath>

#include "detector_form.h"
#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"

namespace lchf::widgets {

TEST(DetectorForm, StartsAtTheAccuratePresetAndAppliesEachPreset) {
  DetectorForm form;
  const detector::DetectorOptions defaults;
  EXPECT_EQ(form.options().in_plane_search, defaults.in_plane_search);
  EXPECT_EQ(form.options().max_hypotheses, defaults.max_hypotheses);
  EXPECT_EQ(form.options().iterations, defaults.iterations);
  EXPECT_EQ(form.options().pose_search, defaults.pose_search);
  EXPECT_EQ(form.options().validate(), "");
  for (const std::string& name : detector::detectorPresetNames()) {
    form.applyPreset(name);
    const detector::DetectorOptions shown = form.options(), preset = detector::detectorPreset(name);
    EXPECT_EQ(shown.validate(), "") << name;
    EXPECT_EQ(shown.iterations, preset.iterations) << name;
    EXPECT_EQ(shown.in_plane_search, preset.in_plane_search) << name;
    EXPECT_EQ(shown.verify_rotations, preset.verify_rotations) << name;
    EXPECT_EQ(shown.pose_search, preset.pose_search) << name;
    EXPECT_EQ(shown.background_prior, preset.background_prior) << name;
    EXPECT_DOUBLE_EQ(shown.foreground_update_rate, preset.foreground_update_rate) << name;
    EXPECT_EQ(shown.quarter_turns, preset.quarter_turns) << name;  // not a field of the form
  }
  // Choosing from the menu as a user would.
  auto* menu = form.findChild<QComboBox*>("preset");
  ASSERT_NE(menu, nullptr);
  ASSERT_EQ(menu->itemText(0), "accurate");
  const int paper = menu->findText("paper");
  ASSERT_GE(paper, 0);
  menu->setCurrentIndex(paper);
  emit menu->activated(paper);
  EXPECT_EQ(form.options().verify_rotations, 0);
  EXPECT_FALSE(form.options().background_prior);
}

// The option table walked through the form: every option has a field named after its member,
// with the table's limits; setting the field sets the member; every preset shows every member.
TEST(DetectorForm, HasAFieldWithTheTablesLimitsForEveryOption) {
  DetectorForm form;
  for (const detector::DetectorOptionSpec& spec : detector::detectorOptionTable()) {
    QWidget* field = form.findChild<QWidget*>(QString::fromStdString(spec.member));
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
    const detector::DetectorOptions shown = form.options();
    EXPECT_EQ(spec.get(shown), other) << spec.member;
    EXPECT_NE(spec.get(shown), spec.get(detector::DetectorOptions{})) << spec.member;
    EXPECT_EQ(shown.validate(), "") << spec.member;
  }
  for (const std::string& name : detector::detectorPresetNames()) {
    form.applyPreset(name);
    const detector::DetectorOptions preset = detector::detectorPreset(name), shown = form.options();
    for (const detector::DetectorOptionSpec& spec : detector::detectorOptionTable())
      EXPECT_EQ(spec.get(shown), spec.get(preset)) << name << ": " << spec.member;
  }
}

}  // namespace lchf::widgets

