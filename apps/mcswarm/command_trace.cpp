// `mcswarm trace --db results.sqlite --run ID -o run.trace`: the trace of a stored run, without
// storing traces.
//
// Runs are deterministic, so the trace of any stored run can be made again: the run's config (the
// store's config with the run's swept assignments) is re-simulated with a trace recorder, and its
// per-second metrics must equal the stored ones bit for bit, or the command fails naming the first
// difference (then the store was made by a program with other behaviour, or it was altered).
#include <fmt/format.h>

#include <memory>

#include "command.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/run.hpp"

namespace mcswarm::cli {
namespace {

struct TraceOptions {
  std::string database;
  std::size_t run_id = 0;
  std::string out;
};

/// What re-simulating a stored run needs.
struct StoredRunSource {
  ConfigSource config;                  ///< the experiment's config as the store keeps it
  std::vector<Assignment> assignments;  ///< the run's swept parameters
  std::vector<SecondSample> series;     ///< the stored per-second metrics
  std::string program_version;          ///< the program that stored it
};

/// The one place that knows how the result store keeps a run's config and results.
StoredRunSource load_stored_run(const std::string& database, std::size_t run_id) {
  const ResultStore store = ResultStore::open_existing(database);
  const std::vector<StoredRun> runs = store.load_runs();
  const auto run = std::find_if(runs.begin(), runs.end(), [&](const StoredRun& r) { return r.spec.run_id == run_id; });
  if (run == runs.end()) {
    if (runs.empty()) fail("--run {}: '{}' holds no runs", run_id, database);
    fail("--run {} is not in '{}' (it holds {} runs, ids {} .. {})", run_id, database, runs.size(), runs.front().spec.run_id,
         runs.back().spec.run_id);
  }
  const std::optional<std::string> config_text = store.meta("config_text");
  if (!config_text) fail("'{}' records no config_text, so its runs cannot be re-simulated", database);
  return {ConfigSource{.text = *config_text, .name = fmt::format("<config of {}>", database), .overrides = {}},
          run->spec.assignments, store.load_series(run_id), store.meta("program_version").value_or("(unknown)")};
}

void trace_command(const TraceOptions& options) {
  const StoredRunSource stored = load_stored_run(options.database, options.run_id);
  const ExperimentConfig config = parse_config(stored.config, stored.assignments);
  RunOptions run;
  run.trace = TraceRequest{.path = options.out, .config_text = effective_config_text(stored.config, stored.assignments), .settings = {}};
  const Simulation simulation = run_experiment(config, run);
  const std::string difference = first_series_difference(stored.series, simulation.series());
  if (!difference.empty()) {
    fail_runtime(
        "run {} of '{}' did not reproduce: the re-simulated metrics differ from the stored ones first at {} (stored "
        "against re-simulated; the store was written by mcswarm {}, this is {}). The trace written to '{}' is of the "
        "re-simulated run.",
        options.run_id, options.database, difference, stored.program_version, MCSWARM_VERSION, options.out);
  }
  fmt::print("mcswarm trace: run {} ({}) reproduced: {} samples equal the stored ones; trace in {}\n", options.run_id,
             RunSpec{.run_id = options.run_id, .assignments = stored.assignments}.key(), stored.series.size(), options.out);
}

void add_trace_command(CLI::App& app) {
  auto options = std::make_shared<TraceOptions>();
  CLI::App* command = app.add_subcommand(
      "trace", "Re-simulate a stored run and write its trace (to watch with mcswarm view), checking its metrics");
  command->add_option("--db", options->database, "The result store (SQLite) of mcswarm sweep or reproduce")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--run", options->run_id, "The run's id (runs.csv of mcswarm export lists them)")->required();
  command->add_option("-o,--out", options->out, "The trace file to write")->required();
  command->callback([options] { trace_command(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(32, mcswarm::cli::add_trace_command)
