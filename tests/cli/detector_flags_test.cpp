// The detector's option table (lchf/detector_option_table.h) walked end to end: every default
// and preset validates, every limit is enforced by validate() with the member's name, and every
// option can be set from `lchf detect`'s flags (the studio's form is walked in
// tests/widgets/detector_form_test.cpp).
#include <gtest/gtest.h>

#include <set>

#include "detector_flags.h"
#include "lchf/detector_option_table.h"
#include "lchf/detector_presets.h"

namespace lchf::cli {
namespace {

using detector::DetectorOptions;
using detector::DetectorOptionSpec;
using detector::detectorOptionTable;

// A valid value other than the default (the far end of the range, or the other choice).
double otherValue(const DetectorOptionSpec& spec) {
  const double now = spec.get(DetectorOptions{});
  if (spec.isSwitch()) return now != 0.0 ? 0.0 : 1.0;
  if (!spec.choices.empty()) return spec.choices.front() != now ? spec.choices.front() : spec.choices.back();
  return now != spec.high ? spec.high : (spec.low_open ? spec.high / 2 : spec.low);
}

DetectorOptions parse(std::vector<std::string> args) {
  CLI::App app;
  DetectorOptions options;
  addDetectorFlags(&app, &options);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last first
  app.parse(args);
  return options;
}

TEST(DetectorOptionTable, DefaultsAndPresetsValidateAndEveryMemberAppearsOnce) {
  EXPECT_EQ(DetectorOptions{}.validate(), "");
  for (const std::string& name : detector::detectorPresetNames()) EXPECT_EQ(detector::detectorPreset(name).validate(), "") << name;
  std::set<std::string> members, flags;
  for (const DetectorOptionSpec& spec : detectorOptionTable()) {
    EXPECT_TRUE(members.insert(spec.member).second) << spec.member;
    EXPECT_TRUE(flags.insert(spec.flag).second) << spec.flag;
    EXPECT_FALSE(spec.help.empty()) << spec.member;
    EXPECT_FALSE(spec.label.empty()) << spec.member;
    if (!spec.isSwitch() && spec.choices.empty()) {
      EXPECT_LT(spec.low, spec.high) << spec.member;
    }
    if (!spec.choice_names.empty()) {
      EXPECT_EQ(spec.choice_names.size(), spec.choices.size()) << spec.member;
    }
  }
  // Every member a user sets (all but keep_trace, which the studio and --trace decide).
  EXPECT_EQ(members.size(), 31u);  // a member added to DetectorOptions joins the table
}

TEST(DetectorOptionTable, ValidateEnforcesEveryLimitAndNamesTheMember) {
  for (const DetectorOptionSpec& spec : detectorOptionTable()) {
    if (spec.isSwitch()) continue;
    DetectorOptions o;
    std::vector<double> bad;
    if (!spec.choices.empty()) {
      bad = {0.0, 3.0, 16.0};
    } else {
      bad = {spec.high + (spec.isReal() ? 1e-6 * (spec.high - spec.low) + 1e-9 : 1.0)};
      // Below the low end; an unsigned member cannot go below 0.
      if (spec.low > 0.0 || spec.low_open || std::holds_alternative<int DetectorOptions::*>(spec.field))
        bad.push_back(spec.low_open ? spec.low : spec.low - 1.0);
      if (spec.isReal()) bad.push_back(std::nan(""));
    }
    for (double value : bad) {
      spec.set(&o, value);
      const std::string e = o.validate();
      EXPECT_EQ(e.rfind(spec.member + ": must be ", 0), 0u) << spec.member << " = " << value << ": '" << e << "'";
      spec.set(&o, spec.get(DetectorOptions{}));
    }
    // Both ends of the range are accepted (the open one just inside).
    if (spec.choices.empty()) {
      spec.set(&o, spec.high);
      EXPECT_EQ(o.validate(), "") << spec.member;
      spec.set(&o, spec.low_open ? spec.low + 1e-3 * (spec.high - spec.low) : spec.low);
      EXPECT_EQ(o.validate(), "") << spec.member;
    } else {
      for (int c : spec.choices) {
        spec.set(&o, c);
        EXPECT_EQ(o.validate(), "") << spec.member << " = " << c;
      }
    }
  }
}

TEST(DetectorFlags, EveryOptionIsSettableFromTheCommandLine) {
  for (const DetectorOptionSpec& spec : detectorOptionTable()) {
    const double value = otherValue(spec);
    std::vector<std::string> args;
    if (spec.isSwitch()) {
      args = {value != 0.0 ? "--" + spec.flag : "--no-" + spec.flag};
    } else {
      args = {"--" + spec.flag, spec.format(value)};
    }
    const DetectorOptions parsed = parse(args);
    EXPECT_EQ(spec.get(parsed), value) << spec.member << " from " << args.front();
    EXPECT_EQ(parsed.validate(), "") << spec.member;
  }
}

TEST(DetectorFlags, APresetSetsItsValuesAndAFlagBesideItWins) {
  EXPECT_EQ(parse({"--preset", "fast"}).in_plane_search, detector::detectorPreset("fast").in_plane_search);
  const DetectorOptions mixed = parse({"--preset", "paper", "--iterations", "3", "--background-prior"});
  EXPECT_EQ(mixed.iterations, 3);
  EXPECT_TRUE(mixed.background_prior);
  EXPECT_EQ(mixed.verify_rotations, 0);  // the paper's
  // Whatever the order on the command line.
  EXPECT_EQ(parse({"--iterations", "3", "--preset", "paper"}).iterations, 3);
  EXPECT_THROW(parse({"--preset", "slow"}), CLI::ValidationError);
}

TEST(DetectorFlags, TheHelpNamesTheLimitsTheDefaultAndThePresetsThatDiffer) {
  for (const DetectorOptionSpec& spec : detectorOptionTable()) {
    if (spec.member != "in_plane_search") continue;
    const std::string text = detector::describeOption(spec);
    EXPECT_NE(text.find("1, 2, 4 or 8"), std::string::npos) << text;
    EXPECT_NE(text.find("default 8"), std::string::npos) << text;
    EXPECT_NE(text.find("fast: 1"), std::string::npos) << text;
    EXPECT_NE(text.find("paper: 1"), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace lchf::cli
