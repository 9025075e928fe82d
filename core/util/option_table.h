#pragma once
// An options struct's fields as data: name, flag, label, help, limits. The checks (validate()),
// the command-line flags and the studio's forms are all made from this one declaration, so they
// cannot disagree (the models: COLMAP's OptionManager, MeshLab's parameter lists). Defaults are
// not repeated here: they are the struct's own initialisers, read through `get`.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace lchf {

template <class Owner>
struct OptionSpec {
  using Field = std::variant<int Owner::*, double Owner::*, bool Owner::*, uint64_t Owner::*>;

  std::string member;  // the struct member's name: validate()'s messages, the studio's object names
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

  bool isSwitch() const { return std::holds_alternative<bool Owner::*>(field); }
  bool isReal() const { return std::holds_alternative<double Owner::*>(field); }
  bool isInteger() const { return !isSwitch() && !isReal(); }

  double get(const Owner& o) const {
    return std::visit([&](auto m) { return static_cast<double>(o.*m); }, field);
  }
  // Integers are rounded; a switch is on for any value but 0.
  void set(Owner* o, double value) const {
    std::visit(
        [&](auto m) {
          using T = std::remove_reference_t<decltype(o->*m)>;
          if constexpr (std::is_same_v<T, bool>) {
            o->*m = value != 0.0;
          } else if constexpr (std::is_integral_v<T>) {
            o->*m = static_cast<T>(std::llround(value));
          } else {
            o->*m = static_cast<T>(value);
          }
        },
        field);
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

}  // namespace lchf
