// Runs many independent runs on a pool of worker threads.
//
// Each run is single-threaded and deterministic, so parallelism is across runs: `jobs` worker
// threads take the next spec from a shared atomic index, call the run function, and hand the
// record to one sink (the result store) that is called by one thread at a time. Records reach the
// sink in completion order, which varies between executions; results do not, because a run's id
// comes from the sweep expansion and every reader sorts by it.
//
// Failures: an exception from a run (or from the sink) stops the handing out of new runs; runs
// already in progress finish and are stored; then run_batch throws an Error naming the failed
// run's id and key. Cancellation is cooperative: when the `cancel` flag becomes true (the CLI sets
// it from a SIGINT handler; a lock-free atomic may be written there), no new run starts, the runs in
// progress finish and are stored, and run_batch returns with `cancelled` set. Either way, nothing
// that finished is lost, and a resumed sweep redoes only what is missing.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

#include "mcswarm/experiment/progress.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

struct BatchOptions {
  unsigned jobs = 0;                          ///< worker threads; 0: one per usable CPU (core/cpu_count.hpp)
  const std::atomic<bool>* cancel = nullptr;  ///< optional; when true, no further run starts
};

/// Computes one run. Must be safe to call from several threads at once (share nothing mutable).
/// It fills policy, k, seed and series; the runner sets the record's spec and wall_seconds.
using RunFunction = std::function<RunRecord(const RunSpec&)>;

/// Receives each finished record; called by one thread at a time.
using RecordSink = std::function<void(const RunRecord&)>;

struct BatchOutcome {
  std::size_t finished = 0;  ///< records handed to the sink
  bool cancelled = false;    ///< stopped by the cancel flag before every spec ran
};

/// The number of worker threads `jobs` means: itself, or one per usable CPU (at least 1) for 0.
[[nodiscard]] unsigned resolve_jobs(unsigned jobs);

/// Runs every spec of `specs` (unless cancelled), passing each record to `sink` and counting it in
/// `progress` (if given; finish() is called at the end). Uses min(resolve_jobs(jobs), specs.size())
/// threads. Throws Error after the pool stopped if a run or the sink threw.
BatchOutcome run_batch(const std::vector<RunSpec>& specs, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress = nullptr);

}  // namespace mcswarm
