#pragma once
// Command-line flags made from an option table (util/option_table.h): one flag per option,
// bound to the member; a switch is --<flag> and --no-<flag>. The help text is the caller's
// (describe), so it can name defaults and presets.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "util/option_table.h"

namespace lchf::cli {

template <class Owner>
void addOptionFlags(CLI::App* cmd, const std::vector<OptionSpec<Owner>>& table, Owner* target,
                    const std::function<std::string(const OptionSpec<Owner>&)>& describe) {
  for (const OptionSpec<Owner>& spec : table) {
    const std::string help = describe(spec);
    spec.visitMember(*target, [&](auto& member) {
      using T = std::remove_reference_t<decltype(member)>;
      if constexpr (std::is_same_v<T, bool>) {
        cmd->add_flag("--" + spec.flag + ",!--no-" + spec.flag, member, help);
      } else {
        cmd->add_option("--" + spec.flag, member, help);
      }
    });
  }
}

}  // namespace lchf::cli
