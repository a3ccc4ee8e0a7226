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

  /// Adds --jobs, --arenas, --duration and --set.
  void add_to(CLI::App& command);
  /// `source` with --duration and --set applied.
  [[nodiscard]] ConfigSource apply(ConfigSource source) const;
};

/// Runs the study with a progress bar (or plain lines) on stderr and Ctrl-C wired to stop it.
StudyOutcome run_study_with_progress(const ConfigSource& source, const StudyCliOptions& options,
                                     const std::string& database);

/// Prints what the study did; throws Error (exit 1) naming how to resume if it was interrupted.
void report_study(const StudyOutcome& outcome, const std::string& database);

}  // namespace mcswarm::cli
