#include "sweep_options.hpp"

#include <fmt/format.h>

#include <iostream>
#include <limits>

#include "config_options.hpp"
#include "interrupt.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config_limits.hpp"
#include "mcswarm/experiment/progress.hpp"

namespace mcswarm::cli {

void StudyCliOptions::add_to(CLI::App& command) {
  command.add_option("--jobs,-j", jobs, "Worker threads, one run each (0: one per core). Results do not depend on it")
      ->capture_default_str()
      ->check(integer_in(0, 4096));
  command.add_option("--arenas", arenas, "Use arenas (seeds) 1..N instead of the config's seed axis")
      ->check(integer_in(1, static_cast<std::int64_t>(kMaxSweepRuns)));
  command.add_option("--duration", duration_s, "Simulated seconds per run; sets experiment.duration_s")
      ->check(integer_in(1, std::numeric_limits<std::int64_t>::max()));
  command.add_option("--set", assignments, "Override any config key, e.g. --set radio.mac.expiry=always (repeatable)");
}

ConfigSource StudyCliOptions::apply(ConfigSource source) const {
  if (duration_s) source.overrides.emplace_back("experiment.duration_s", SweepValue{*duration_s}, fmt::format("--duration {}", *duration_s));
  for (const auto& text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

StudyOutcome run_study_with_progress(const ConfigSource& source, const StudyCliOptions& options,
                                     const std::string& database) {
  StudyOptions study;
  study.database = database;
  study.jobs = options.jobs;
  study.arenas = options.arenas;
  study.cancel = &interrupt_flag();
  study.progress = &std::cerr;
  study.terminal = stderr_is_terminal();
  return run_study(options.apply(source), study);
}

void report_study(const StudyOutcome& outcome, const std::string& database) {
  const std::size_t stored = outcome.already_done + outcome.finished;
  if (outcome.cancelled) {
    fail("interrupted: {} of {} runs are stored in {}; run the same command again to do the other {}", stored,
         outcome.total, database, outcome.total - stored);
  }
  fmt::print("{} runs in {}: {} were already there, {} run now in {:.1f} s", outcome.total, database,
             outcome.already_done, outcome.finished, outcome.wall_seconds);
  if (outcome.finished > 0 && outcome.wall_seconds > 0) {
    fmt::print(" ({:.2f} runs/s)", static_cast<double>(outcome.finished) / outcome.wall_seconds);
  }
  fmt::print("\n");
}

}  // namespace mcswarm::cli
