// Running configured runs: from a config (and a sweep's assignments) to a finished RunRecord.
//
// This is the glue between the experiment layer (configs, sweeps, the result store) and the
// simulation: `run_experiment` runs one ExperimentConfig to its end, optionally recording a trace
// (trace/) and calling an observer after every step; `make_run_function` gives the batch runner a
// thread-safe function that parses the config with a RunSpec's assignments and runs it. Each run
// owns everything it touches, so runs are independent of each other and of threads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/config.hpp"
#include "mcswarm/sim/simulation.hpp"
#include "mcswarm/trace/trace_format.hpp"
#include "mcswarm/trace/trace_recorder.hpp"

namespace mcswarm {

/// Record the run into a trace file (docs/trace-format.md), written as the run goes on.
struct TraceRequest {
  std::filesystem::path path;
  std::string config_text;  ///< what the trace records as the run's config (effective_config_text)
  TraceSettings settings;
};

struct RunOptions {
  std::optional<TraceRequest> trace;
  /// Called with the initial state and after every step (after the trace recorder), e.g. to
  /// snapshot a map at some tick.
  std::function<void(const Simulation&)> observer;
};

/// Runs `config` to the end of its duration as `options` ask and returns the finished simulation.
Simulation run_experiment(const ExperimentConfig& config, const RunOptions& options = {});

/// The header of a trace of `config` (program version, seed, labels) with `config_text`.
TraceHeader make_trace_header(const ExperimentConfig& config, std::string config_text);

/// Whole-run figures printed after `mcswarm run`.
struct RunSummary {
  double hi_time_fraction = 0.0;  ///< robot-ticks in HI / (robots x ticks)
  std::uint64_t switches_to_hi = 0;
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_confirmed = 0;
  std::uint64_t messages_expired = 0;
};

RunSummary summarise(const Simulation& simulation);

/// The coverage sample at `second`, if the run lasted that long.
std::optional<double> coverage_at(const std::vector<SecondSample>& series, int second);

/// A RunRecord (policy, k, seed, series) for a finished simulation of `config`.
RunRecord make_run_record(const ExperimentConfig& config, const Simulation& simulation);

/// For the batch runner: parses `source` with the spec's assignments, runs it, returns the record.
RunFunction make_run_function(ConfigSource source);

}  // namespace mcswarm
