#include "config_options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <system_error>

#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::cli {

namespace {

void add_set_option(CLI::App& command, std::vector<std::string>& assignments) {
  command.add_option("--set", assignments,
                     "Override any config key: KEY=VALUE with any TOML value, e.g. --set radio.link.model=perfect, "
                     "--set 'radio.link.k=0.5', --set 'radio.mac.buffers=[{name=\"position\"}]' (repeatable; a bare "
                     "word is a string)")
      ->type_name("KEY=VALUE");
}

}  // namespace

void ConfigOptions::add_to(CLI::App& command, bool run_overrides) {
  command.add_option("--config", config_path,
                     "Experiment config (TOML). Default: the built-in paper config (configs/paper.toml)")
      ->type_name("FILE");
  if (!run_overrides) return;
  command.add_option("--policy", policy, fmt::format("Cohesion policy: {}; sets explorer.cohesion", cohesion_policy_names()))
      ->type_name("NAME");
  command.add_option("--k", k, "Link-model scaling factor k in 1/m (PDR = pdr_max/(1+(k(d-d0))^2)); sets radio.link.k")
      ->type_name("K");
  command.add_option("--seed", seed, "Arena and run seed (an integer >= 0); sets experiment.seed")->type_name("N");
  command.add_option("--duration", duration_s, "Simulated seconds; sets experiment.duration_s")->type_name("S");
  add_set_option(command, assignments);
}

void ConfigOptions::add_config_and_set(CLI::App& command) {
  add_to(command, /*run_overrides=*/false);
  add_set_option(command, assignments);
}

ConfigSource ConfigOptions::source() const {
  ConfigSource source = config_path.empty() ? builtin_config_source() : read_config_file(config_path);
  const auto flag = [&source](const std::optional<std::string>& value, const char* key, const char* name) {
    if (value) source.overrides.emplace_back(key, *value, fmt::format("{} {}", name, abbreviated(*value)));
  };
  flag(policy, "explorer.cohesion", "--policy");
  flag(k, "radio.link.k", "--k");
  flag(seed, "experiment.seed", "--seed");
  flag(duration_s, "experiment.duration_s", "--duration");
  for (const auto& text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& value) -> std::string {
        std::int64_t parsed = 0;
        const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
        if (error == std::errc{} && end == value.data() + value.size() && parsed >= lo && parsed <= hi) return {};
        return fmt::format("{} is out of range: must be an integer in [{}, {}]", value, lo, hi);
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

namespace {

CLI::Validator number_check(bool zero_allowed) {
  return CLI::Validator(
      [zero_allowed](std::string& value) -> std::string {
        double parsed = 0.0;
        if (CLI::detail::lexical_cast(value, parsed) && std::isfinite(parsed) &&
            (zero_allowed ? parsed >= 0.0 : parsed > 0.0)) {
          return {};
        }
        return fmt::format("{} is out of range: must be a finite number {} 0", value, zero_allowed ? ">=" : ">");
      },
      zero_allowed ? "NUMBER >= 0" : "NUMBER > 0");
}

}  // namespace

CLI::Validator positive_number() { return number_check(false); }
CLI::Validator non_negative_number() { return number_check(true); }

}  // namespace mcswarm::cli
