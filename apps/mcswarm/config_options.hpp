// The command-line options every experiment command shares: which config, and the overrides of its
// common parameters (--policy, --k, --seed, --duration, --set KEY=VALUE). They all become TOML
// assignments applied to the config document, so they are checked by the config's own rules.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "mcswarm/experiment/config.hpp"

namespace mcswarm::cli {

struct ConfigOptions {
  std::string config_path;  ///< empty: the built-in paper config
  std::optional<std::string> policy;
  std::optional<double> k;
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> duration_s;
  std::vector<std::string> assignments;  ///< KEY=VALUE

  /// Adds --config and, if `run_overrides`, --policy/--k/--seed/--duration/--set to `command`.
  void add_to(CLI::App& command, bool run_overrides = true);
  /// The config document with every override applied (in the order: flags, then --set).
  [[nodiscard]] ConfigSource source() const;
};

}  // namespace mcswarm::cli
