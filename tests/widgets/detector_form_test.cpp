// The Detector form's preset menu: each preset sets every field, the members the form does not
// show keep the preset's values, and the form starts at the default (accurate) preset.
#include <gtest/gtest.h>

#include <QComboBox>

#include "detector_form.h"
#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"
#include "option_fields_checks.h"

namespace lchf::widgets {

TEST(DetectorForm, StartsAtTheAccuratePresetAndAppliesEachPreset) {
  DetectorForm form;
  const detector::DetectorOptions defaults;
  EXPECT_EQ(form.options().descent.in_plane_search, defaults.descent.in_plane_search);
  EXPECT_EQ(form.options().localisation.max_hypotheses, defaults.localisation.max_hypotheses);
  EXPECT_EQ(form.options().latent.iterations, defaults.latent.iterations);
  EXPECT_EQ(form.options().search.pose_search, defaults.search.pose_search);
  EXPECT_EQ(form.options().validate(), "");
  for (const std::string& name : detector::detectorPresetNames()) {
    form.applyPreset(name);
    const detector::DetectorOptions shown = form.options(), preset = detector::detectorPreset(name);
    EXPECT_EQ(shown.validate(), "") << name;
    EXPECT_EQ(shown.latent.iterations, preset.latent.iterations) << name;
    EXPECT_EQ(shown.descent.in_plane_search, preset.descent.in_plane_search) << name;
    EXPECT_EQ(shown.verification.verify_rotations, preset.verification.verify_rotations) << name;
    EXPECT_EQ(shown.search.pose_search, preset.search.pose_search) << name;
    EXPECT_EQ(shown.latent.background_prior, preset.latent.background_prior) << name;
    EXPECT_DOUBLE_EQ(shown.latent.foreground_update_rate, preset.latent.foreground_update_rate) << name;
    EXPECT_EQ(shown.turns.quarter_turns, preset.turns.quarter_turns) << name;  // not a field of the form
  }
  // Choosing from the menu as a user would.
  auto* menu = form.findChild<QComboBox*>("preset");
  ASSERT_NE(menu, nullptr);
  ASSERT_EQ(menu->itemText(0), "accurate");
  const int paper = menu->findText("paper");
  ASSERT_GE(paper, 0);
  menu->setCurrentIndex(paper);
  emit menu->activated(paper);
  EXPECT_EQ(form.options().verification.verify_rotations, 0);
  EXPECT_FALSE(form.options().latent.background_prior);
}

// The option table walked through the form: every option has a field named after its member,
// with the table's limits; setting the field sets the member; every preset shows every member.
TEST(DetectorForm, HasAFieldWithTheTablesLimitsForEveryOption) {
  DetectorForm form;
  test::expectFieldsFollowTheTable<detector::DetectorOptions>(&form, detector::detectorOptionTable(),
                                                              [&] { return form.options(); }, {});
  for (const std::string& name : detector::detectorPresetNames()) {
    form.applyPreset(name);
    const detector::DetectorOptions preset = detector::detectorPreset(name), shown = form.options();
    for (const detector::DetectorOptionSpec& spec : detector::detectorOptionTable())
      EXPECT_EQ(spec.get(shown), spec.get(preset)) << name << ": " << spec.member;
  }
}

}  // namespace lchf::widgets

