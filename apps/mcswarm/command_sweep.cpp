// `mcswarm sweep`: every run of a config's sweep into a result store, in parallel and resumably.
#include <memory>

#include "command.hpp"
#include "config_options.hpp"
#include "sweep_options.hpp"

namespace mcswarm::cli {
namespace {

struct SweepCommandOptions {
  ConfigOptions config;
  StudyCliOptions study;
  std::string database;
};

void run_sweep_command(const SweepCommandOptions& options) {
  const StudyOutcome outcome = run_study_with_progress(options.config.source(), options.study, options.database);
  report_study(outcome, options.database);
}

void add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run every run of the config's sweep axes (by default the paper's 4 policies x 4 k x 100 arenas) into a "
      "SQLite result store; run it again after an interruption to finish the rest");
  options->config.add_to(*command, /*run_overrides=*/false);
  command->add_option("--db", options->database, "The result store (SQLite); created if missing")->required();
  options->study.add_to(*command);
  command->callback([options] { run_sweep_command(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(30, mcswarm::cli::add_sweep_command)
