// Options shared by `mcswarm sweep` and `mcswarm reproduce`, and how both run a study and report it.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "mcswarm/experiment/study.hpp"

namespace mcswarm::cli {

struct StudyCliOptions {
  unsigned jobs = 0;
  std::optional<std::int64_t> arenas;
  std::optional<std::int64_t> duration_s;
  std::vector<std::string> assignments;
  std::optional<std::string> shard;
  bool allow_mixed_versions = false;

  /// Adds --jobs, --arenas, --duration, --set, --shard and --allow-mixed-versions.
  void add_to(CLI::App& command);
  /// `source` with --duration and --set applied.
  [[nodiscard]] ConfigSource apply(ConfigSource source) const;
  /// The library's options for a study into `database` (progress on stderr, Ctrl-C wired to stop it).
  [[nodiscard]] StudyOptions study_options(const std::string& database) const;
};

/// Runs the study with a progress bar (or plain lines) on stderr and Ctrl-C wired to stop it.
StudyOutcome run_study_with_progress(const ConfigSource& source, const StudyCliOptions& options,
                                     const std::string& database);

/// Prints the store's warnings (stderr) and what the study did (stdout); if it was interrupted,
/// says how to resume and ends the program with exit status 130.
void report_study(const StudyOutcome& outcome, const std::string& database);

}  // namespace mcswarm::cli
