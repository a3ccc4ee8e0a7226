// The command-line options every experiment command shares: which config, and the overrides of its
// common parameters (--policy, --k, --seed, --duration, --set KEY=VALUE). They all become TOML
// overrides of the config document, so they are checked by the config's own rules, and an error
// in one names the flag that gave it ("--k -1: radio.link.k: -1 is out of range: must be > 0").
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mcswarm/experiment/config.hpp"

namespace mcswarm::cli {

struct ConfigOptions {
  std::string config_path;  ///< empty: the built-in paper config
  std::optional<std::string> policy;
  std::optional<std::string> k;
  std::optional<std::string> seed;
  std::optional<std::string> duration_s;
  std::vector<std::string> assignments;  ///< KEY=VALUE

  /// Adds --config and, if `run_overrides`, --policy/--k/--seed/--duration/--set to `command`.
  void add_to(CLI::App& command, bool run_overrides = true);
  /// Adds --config and --set only.
  void add_config_and_set(CLI::App& command);
  /// The config document with every override applied (in the order: flags, then --set).
  [[nodiscard]] ConfigSource source() const;
};

/// A check for an integer option: a whole number in [lo, hi], e.g. "--robot: -1 is out of range:
/// must be an integer in [0, 63]". (CLI11's own checks print unbounded ranges as 309 digits.)
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi);

/// A check for a finite number > 0 (`positive_number()`) or >= 0 (`non_negative_number()`),
/// e.g. "-1 is out of range: must be a finite number > 0".
CLI::Validator positive_number();
CLI::Validator non_negative_number();

}  // namespace mcswarm::cli
