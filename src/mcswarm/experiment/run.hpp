// Running configured runs: from a config (and a sweep's assignments) to a finished RunRecord.
//
// This is the glue between the experiment layer (configs, sweeps, the result store) and the
// simulation: `run_simulation` runs one ExperimentConfig to its end; `make_run_function` gives the
// batch runner a thread-safe function that parses the config with a RunSpec's assignments and runs
// it. Each run owns everything it touches, so runs are independent of each other and of threads.
#pragma once

#include <cstdint>
#include <optional>

#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/config.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {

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
