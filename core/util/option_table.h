#pragma once
// An options struct's fields as data: name, flag, label, help, limits. The checks (validate()),
// the command-line flags and the studio's forms are all made from this one declaration, so they
// cannot disagree (the models: COLMAP's OptionManager, MeshLab's parameter lists). Defaults are
// not repeated here: they are the struct's own initialisers, read through `get`.
// A field is reached through an accessor, so a struct that holds others (a training request
// holding the forest's options) declares its table as its parts' tables lifted into it
// (liftOptions): each part's limits are still written once, in the part's own table.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace lchf {

template <class Owner>
struct OptionSpec {
  template <class T>
  using Access = std::function<T&(Owner&)>;
  // A member pointer (&Owner::trees) converts to its accessor.
  using Field = std::variant<Access<int>, Access<double>, Access<bool>, Access<uint64_t>>;

  std::string member;  // the member's name, "part.member" when lifted: validate()'s messages, the studio's object names
  std::string flag;    // command-line flag without the dashes; a switch also gets --no-<flag>
  std::string label;   // the studio's field label
  std::string help;    // what it does, one sentence (the CLI's help, the studio's tooltip)
  Field field;
  double low = 0.0, high = 0.0;  // limits of integers and reals, inclusive unless low_open
  bool low_open = false;         // low itself is excluded: (low, high]
  std::vector<int> choices;  // when not empty: the only values an integer may take
  std::vector<std::string> choice_names;  // the studio's names of the choices (default: the numbers)
  double step = 1.0;  // the studio's spin step (reals)
  int decimals = 2;   // the studio's decimals (reals)
  bool advanced = false;  // the studio shows it under "More options"

  bool isSwitch() const { return std::holds_alternative<Access<bool>>(field); }
  bool isReal() const { return std::holds_alternative<Access<double>>(field); }
  bool isUnsigned() const { return std::holds_alternative<Access<uint64_t>>(field); }
  bool isInteger() const { return !isSwitch() && !isReal(); }

  // The member itself, as `f(T&)` sees it (the CLI binds its flags to it).
  template <class F>
  decltype(auto) visitMember(Owner& o, F&& f) const {
    return std::visit([&](const auto& access) -> decltype(auto) { return f(access(o)); }, field);
  }

  double get(const Owner& o) const {
    // The accessors take the owner by reference to serve set() too; get() only reads.
    return visitMember(const_cast<Owner&>(o), [](auto& m) { return static_cast<double>(m); });
  }
  // Integers are rounded; a switch is on for any value but 0.
  void set(Owner* o, double value) const {
    visitMember(*o, [&](auto& m) {
      using T = std::remove_reference_t<decltype(m)>;
      if constexpr (std::is_same_v<T, bool>) {
        m = value != 0.0;
      } else if constexpr (std::is_integral_v<T>) {
        m = static_cast<T>(std::llround(value));
      } else {
        m = static_cast<T>(value);
      }
    });
  }

  std::string format(double value) const {
    if (isSwitch()) return value != 0.0 ? "on" : "off";
    char text[32];
    std::snprintf(text, sizeof text, isReal() ? "%g" : "%.0f", value);
    return text;
  }

  // "1 to 64", "1, 2, 4 or 8", "in (0, 1]"; empty for a switch.
  std::string limits() const {
    if (isSwitch()) return "";
    if (!choices.empty()) {
      std::string text;
      for (size_t i = 0; i < choices.size(); ++i) {
        text += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + std::to_string(choices[i]);
      }
      return text;
    }
    if (isInteger()) return format(low) + " to " + format(high);
    return std::string("in ") + (low_open ? "(" : "[") + format(low) + ", " + format(high) + "]";
  }

  bool accepts(double value) const {
    if (isSwitch()) return true;
    if (!choices.empty()) {
      for (int c : choices)
        if (value == c) return true;
      return false;
    }
    return (low_open ? value > low : value >= low) && value <= high;  // false for NaN
  }

  // "" or "<member>: must be <limits> (got <value>)".
  std::string check(const Owner& o) const {
    const double value = get(o);
    if (accepts(value)) return "";
    return member + ": must be " + limits() + " (got " + format(value) + ")";
  }
};

// The first option of `table` that `o` breaks, as check() says it; "" when none.
template <class Owner>
std::string validateByTable(const std::vector<OptionSpec<Owner>>& table, const Owner& o) {
  for (const OptionSpec<Owner>& spec : table) {
    if (std::string e = spec.check(o); !e.empty()) return e;
  }
  return "";
}

// Appends `part`'s table to `owner`'s as rows of `Owner`: the members named "<prefix><member>"
// (prefix "forest."), reached through `partOf`; flag, label, help and limits as the part
// declares them.
template <class Owner, class Part>
void liftOptions(const std::vector<OptionSpec<Part>>& part, const std::string& prefix, Part& (*partOf)(Owner&),
                 std::vector<OptionSpec<Owner>>* owner) {
  for (const OptionSpec<Part>& spec : part) {
    OptionSpec<Owner> row;
    row.member = prefix + spec.member;
    row.flag = spec.flag, row.label = spec.label, row.help = spec.help;
    row.low = spec.low, row.high = spec.high, row.low_open = spec.low_open;
    row.choices = spec.choices, row.choice_names = spec.choice_names;
    row.step = spec.step, row.decimals = spec.decimals, row.advanced = spec.advanced;
    std::visit(
        [&](const auto& access) {
          using T = std::remove_reference_t<decltype(access(std::declval<Part&>()))>;
          row.field = typename OptionSpec<Owner>::template Access<T>(
              [access, partOf](Owner& o) -> T& { return access(partOf(o)); });
        },
        spec.field);
    owner->push_back(std::move(row));
  }
}

}  // namespace lchf
