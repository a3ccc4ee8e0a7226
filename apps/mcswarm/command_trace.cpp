// `mcswarm trace --db results.sqlite --run ID -o run.trace`: the trace of a stored run, without
// storing traces.
//
// Runs are deterministic, so the trace of any stored run can be made again: the run's config (its
// effective config, as the store keeps it) is re-simulated with a trace recorder, and its
// per-second metrics must equal the stored ones bit for bit, or the command fails naming the first
// difference (then the store was made by a program with other behaviour, or it was altered).
#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <utility>

#include "command.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/run.hpp"

namespace mcswarm::cli {
namespace {

struct TraceOptions {
  std::string database;
  std::string run_id;
  std::string out;
};

/// The stored run `run_id` and its series: the one place that knows how the store keeps them.
std::pair<StoredRun, std::vector<SecondSample>> load_stored_run(const std::string& database, const std::string& run_id) {
  const ResultStore store = ResultStore::open_existing(database);
  const std::vector<StoredRun> runs = store.load_runs();
  const auto run = std::find_if(runs.begin(), runs.end(), [&](const StoredRun& r) { return r.run_id == run_id; });
  if (run == runs.end()) {
    if (runs.empty()) fail("--run {}: '{}' holds no runs", run_id, database);
    fail("--run {} is not in '{}' (it holds {} runs; runs.csv of `mcswarm export` lists their ids)", run_id, database,
         runs.size());
  }
  return {*run, store.load_series(run_id)};
}

void trace_command(const TraceOptions& options) {
  prepare_output_file(options.out, "--out trace file");
  const auto [stored, stored_series] = load_stored_run(options.database, options.run_id);
  if (stored.behaviour_version != kBehaviourVersion) {
    fail_runtime(
        "run {} of '{}' was computed with behaviour version {} (mcswarm {}), this program has behaviour version {}: "
        "its results cannot be reproduced here",
        options.run_id, options.database, stored.behaviour_version, stored.program_version, kBehaviourVersion);
  }
  // A stored run's config is its complete effective config: re-reading it gives the same run.
  const ConfigSource source{.text = stored.config_text,
                            .name = fmt::format("<run {} of {}>", options.run_id, options.database),
                            .overrides = {}};
  const ExperimentConfig config = parse_config(source);
  RunOptions run;
  run.trace = TraceRequest{.path = options.out, .config_text = stored.config_text, .settings = {}};
  const Simulation simulation = run_experiment(config, run);
  const std::string difference = first_series_difference(stored_series, simulation.series());
  if (!difference.empty()) {
    fail_runtime(
        "run {} of '{}' did not reproduce: the re-simulated metrics differ from the stored ones first at {} (stored "
        "against re-simulated; the store was written by mcswarm {}, this is {}). The trace written to '{}' is of the "
        "re-simulated run.",
        options.run_id, options.database, difference, stored.program_version, program_version(), options.out);
  }
  fmt::print("mcswarm trace: run {} ({}, k {}, seed {}) reproduced: {} samples equal the stored ones; trace in {}\n",
             options.run_id, stored.policy, stored.k, stored.seed, stored_series.size(), options.out);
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
