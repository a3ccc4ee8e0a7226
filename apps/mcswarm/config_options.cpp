#include "config_options.hpp"

namespace mcswarm::cli {

void ConfigOptions::add_to(CLI::App& command, bool run_overrides) {
  command.add_option("--config", config_path,
                     "Experiment config (TOML). Default: the built-in paper config (configs/paper.toml)")
      ->check(CLI::ExistingFile);
  if (!run_overrides) return;
  command.add_option("--policy", policy,
                     "Cohesion policy: none, constant, half, mixed (or nc, cc, hc, mc); sets explorer.cohesion");
  command.add_option("--k", k, "Link-model scaling factor k in 1/m (PDR = pdr_max/(1+(k(d-d0))^2)); sets radio.link.k")
      ->check(CLI::PositiveNumber);
  command.add_option("--seed", seed, "Arena and run seed; sets experiment.seed")->check(CLI::NonNegativeNumber);
  command.add_option("--duration", duration_s, "Simulated seconds; sets experiment.duration_s")
      ->check(CLI::PositiveNumber);
  command.add_option("--set", assignments,
                     "Override any config key, e.g. --set radio.mac.expiry=always (repeatable; value as TOML "
                     "or a bare word)");
}

ConfigSource ConfigOptions::source() const {
  ConfigSource source = config_path.empty() ? builtin_config_source() : read_config_file(config_path);
  if (policy) source.overrides.push_back({"explorer.cohesion", *policy});
  if (k) source.overrides.push_back({"radio.link.k", *k});
  if (seed) source.overrides.push_back({"experiment.seed", static_cast<std::int64_t>(*seed)});
  if (duration_s) source.overrides.push_back({"experiment.duration_s", *duration_s});
  for (const auto& text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

}  // namespace mcswarm::cli
