#include "sweep_options.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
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
  command.add_option("--shard", shard,
                     "Run only part I of N of the study's runs (e.g. 2/8, for job arrays: one store per part, then "
                     "`mcswarm merge`)");
  command.add_flag("--allow-mixed-versions", allow_mixed_versions,
                   "Add runs to a store that holds runs of another behaviour version (kept apart by --where "
                   "behaviour_version=N)");
}

ConfigSource StudyCliOptions::apply(ConfigSource source) const {
  if (duration_s) source.overrides.emplace_back("experiment.duration_s", SweepValue{*duration_s}, fmt::format("--duration {}", *duration_s));
  for (const auto& text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

StudyOptions StudyCliOptions::study_options(const std::string& database) const {
  StudyOptions study;
  study.database = database;
  study.jobs = jobs;
  study.arenas = arenas;
  if (shard) study.shard = Shard::parse(*shard);
  study.allow_mixed_versions = allow_mixed_versions;
  study.cancel = &interrupt_flag();
  study.progress = &std::cerr;
  study.terminal = stderr_is_terminal();
  return study;
}

StudyOutcome run_study_with_progress(const ConfigSource& source, const StudyCliOptions& options,
                                     const std::string& database) {
  return run_study(options.apply(source), options.study_options(database));
}

void report_study(const StudyOutcome& outcome, const std::string& database) {
  for (const std::string& warning : outcome.warnings) fmt::print(stderr, "mcswarm: warning: {}\n", warning);
  const std::size_t stored = outcome.already_done + outcome.finished + outcome.by_others;
  if (outcome.cancelled) {
    fmt::print(stderr, "mcswarm: interrupted: {} of {} runs are stored in {}; run the same command again to do the other {}\n",
               stored, outcome.total, database, outcome.total - stored);
    std::fflush(stdout);
    std::exit(130);
  }
  fmt::print("{} runs in {}: {} were already there, {} run now", outcome.total, database, outcome.already_done,
             outcome.finished);
  if (outcome.by_others > 0) fmt::print(", {} by other sweeps", outcome.by_others);
  if (outcome.computed_twice > 0) fmt::print(" ({} of them computed here too)", outcome.computed_twice);
  fmt::print(" in {:.1f} s", outcome.wall_seconds);
  if (outcome.finished > 0 && outcome.wall_seconds > 0) {
    fmt::print(" ({:.2f} runs/s)", static_cast<double>(outcome.finished) / outcome.wall_seconds);
  }
  fmt::print("\n");
  const WorkerTimes& times = outcome.worker_times;
  if (outcome.finished > 0 && times.total() > 0) {
    const auto share = [&](double seconds) { return 100.0 * seconds / times.total(); };
    fmt::print("workers' time: {:.1f} % running, {:.1f} % storing, {:.1f} % handing out runs, {:.1f} % waiting for each other\n",
               share(times.running), share(times.storing), share(times.handing_out), share(times.waiting));
  }
}

}  // namespace mcswarm::cli
