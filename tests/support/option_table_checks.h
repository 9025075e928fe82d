#pragma once
// Checks that walk an option table (util/option_table.h), for every table the project declares
// (the detector's, the training request's): well formed, every limit enforced by the owner's
// validate() with the member's name, every option settable from the command-line flags made
// from it. `base` is a valid owner (the defaults, or a request with an object).
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "util/option_table.h"

namespace lchf::test {

// A valid value other than `base`'s (the far end of the range, or another choice).
template <class Owner>
double otherValue(const OptionSpec<Owner>& spec, const Owner& base) {
  const double now = spec.get(base);
  if (spec.isSwitch()) return now != 0.0 ? 0.0 : 1.0;
  if (!spec.choices.empty()) return spec.choices.front() != now ? spec.choices.front() : spec.choices.back();
  return now != spec.high ? spec.high : (spec.low_open ? spec.high / 2 : spec.low);
}

// Members and flags unique, help and label given, limits ordered; returns the member count.
template <class Owner>
size_t expectWellFormed(const std::vector<OptionSpec<Owner>>& table) {
  std::set<std::string> members, flags;
  for (const OptionSpec<Owner>& spec : table) {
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
  return members.size();
}

// Every value beyond a limit makes validate() fail naming the member ("<member>: must be ...");
// both ends of each range and every choice pass.
template <class Owner>
void expectValidateEnforcesEveryLimit(const std::vector<OptionSpec<Owner>>& table, const Owner& base) {
  ASSERT_EQ(base.validate(), "");
  for (const OptionSpec<Owner>& spec : table) {
    if (spec.isSwitch()) continue;
    Owner o = base;
    std::vector<double> bad;
    if (!spec.choices.empty()) {
      const auto [low, high] = std::minmax_element(spec.choices.begin(), spec.choices.end());
      bad = {*low - 1.0, *high + 1.0};
      for (int c = *low; c <= *high; ++c)
        if (std::find(spec.choices.begin(), spec.choices.end(), c) == spec.choices.end()) bad.push_back(c);
    } else {
      bad = {spec.high + (spec.isReal() ? 1e-6 * (spec.high - spec.low) + 1e-9 : 1.0)};
      // Below the low end; an unsigned member cannot go below 0.
      if (spec.low > 0.0 || spec.low_open || !spec.isUnsigned()) bad.push_back(spec.low_open ? spec.low : spec.low - 1.0);
      if (spec.isReal()) bad.push_back(std::nan(""));
    }
    for (double value : bad) {
      spec.set(&o, value);
      const std::string e = o.validate();
      EXPECT_EQ(e.rfind(spec.member + ": must be ", 0), 0u) << spec.member << " = " << value << ": '" << e << "'";
      spec.set(&o, spec.get(base));
    }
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

// Every option set from its flag alone (a switch by --x or --no-x) reaches its member.
// `parse` runs the flags on a fresh command and returns what they set.
template <class Owner>
void expectEverySettableFromItsFlag(const std::vector<OptionSpec<Owner>>& table, const Owner& base,
                                    const std::function<Owner(std::vector<std::string>)>& parse) {
  for (const OptionSpec<Owner>& spec : table) {
    const double value = otherValue(spec, base);
    std::vector<std::string> args;
    if (spec.isSwitch()) {
      args = {value != 0.0 ? "--" + spec.flag : "--no-" + spec.flag};
    } else {
      args = {"--" + spec.flag, spec.format(value)};
    }
    const Owner parsed = parse(args);
    EXPECT_EQ(spec.get(parsed), value) << spec.member << " from " << args.front();
    EXPECT_EQ(parsed.validate(), "") << spec.member;
  }
}

// Runs `add`'s flags on `args` (CLI11 takes them last first).
template <class Owner>
Owner parseFlags(const std::function<void(CLI::App*, Owner*)>& add, Owner start, std::vector<std::string> args) {
  CLI::App app;
  add(&app, &start);
  std::reverse(args.begin(), args.end());
  app.parse(args);
  return start;
}

}  // namespace lchf::test
