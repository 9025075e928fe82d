// The detector's option table (lchf/detector_option_table.h) walked end to end: every default
// and preset validates, every limit is enforced by validate() with the member's name, and every
// option can be set from `lchf detect`'s flags (the studio's form is walked in
// tests/widgets/detector_form_test.cpp).
#include <gtest/gtest.h>

#include "detector_flags.h"
#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"
#include "option_table_checks.h"

namespace lchf::cli {
namespace {

using detector::DetectorOptions;
using detector::DetectorOptionSpec;
using detector::detectorOptionTable;

DetectorOptions parse(std::vector<std::string> args) {
  return test::parseFlags<DetectorOptions>(addDetectorFlags, {}, std::move(args));
}

TEST(DetectorOptionTable, DefaultsAndPresetsValidateAndEveryMemberAppearsOnce) {
  EXPECT_EQ(DetectorOptions{}.validate(), "");
  for (const std::string& name : detector::detectorPresetNames()) EXPECT_EQ(detector::detectorPreset(name).validate(), "") << name;
  // Every member a user sets (all but keep_trace, which the studio and --trace decide).
  EXPECT_EQ(test::expectWellFormed(detectorOptionTable()), 34u);  // a member added to DetectorOptions joins the table
}

TEST(DetectorOptionTable, ValidateEnforcesEveryLimitAndNamesTheMember) {
  test::expectValidateEnforcesEveryLimit(detectorOptionTable(), DetectorOptions{});
}

TEST(DetectorFlags, EveryOptionIsSettableFromTheCommandLine) {
  test::expectEverySettableFromItsFlag<DetectorOptions>(detectorOptionTable(), {}, parse);
}

TEST(DetectorFlags, APresetSetsItsValuesAndAFlagBesideItWins) {
  EXPECT_EQ(parse({"--preset", "fast"}).descent.in_plane_search, detector::detectorPreset("fast").descent.in_plane_search);
  const DetectorOptions mixed = parse({"--preset", "paper", "--iterations", "3", "--background-prior"});
  EXPECT_EQ(mixed.latent.iterations, 3);
  EXPECT_TRUE(mixed.latent.background_prior);
  EXPECT_EQ(mixed.verification.verify_rotations, 0);  // the paper's
  // Whatever the order on the command line.
  EXPECT_EQ(parse({"--iterations", "3", "--preset", "paper"}).latent.iterations, 3);
  EXPECT_THROW(parse({"--preset", "slow"}), CLI::ValidationError);
}

TEST(DetectorFlags, TheHelpNamesTheLimitsTheDefaultAndThePresetsThatDiffer) {
  for (const DetectorOptionSpec& spec : detectorOptionTable()) {
    if (spec.member != "descent.in_plane_search") continue;
    const std::string text = detector::describeOption(spec);
    EXPECT_NE(text.find("1, 2, 4 or 8"), std::string::npos) << text;
    EXPECT_NE(text.find("default 8"), std::string::npos) << text;
    EXPECT_NE(text.find("fast: 2"), std::string::npos) << text;
    EXPECT_NE(text.find("paper: 1"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace lchf::cli
