// Runs many independent runs on a pool of worker threads.
//
// Each run is single-threaded and deterministic, so parallelism is across runs: `jobs` worker
// threads each ask a source for the next spec, call the run function, and hand the record to a
// sink (the result store). The source and the sink are called by one thread at a time. Records
// reach the sink in completion order, which varies between executions; results do not, because a
// run's id is a function of what the run is and every reader sorts by it. The outcome says where
// the threads' time went (WorkerTimes: running, handing out, storing, waiting for the lock), which
// `mcswarm sweep` reports: the measure of whether the store holds the workers back.
//
// The source says, for each request, "run this", "nothing now, ask again later" (another process
// holds a claim on the only runs left; experiment/run_claims.hpp) or "nothing left". A thread
// told to ask later sleeps `retry_interval_s` without holding any lock, so the others keep storing.
//
// Failures: an exception from a run (or from the source or the sink) stops the handing out of new
// runs; runs already in progress finish and are stored; then run_batch throws an Error naming the
// failed run. Cancellation is cooperative: when the `cancel` flag becomes true (the CLI sets it from
// a SIGINT handler; a lock-free atomic may be written there), no new run starts, the runs in
// progress finish and are stored, and run_batch returns with `cancelled` set. Either way, nothing
// that finished is lost, and a resumed sweep redoes only what is missing.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "mcswarm/experiment/progress.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

struct BatchOptions {
  unsigned jobs = 0;                          ///< worker threads; 0: one per usable CPU (core/cpu_count.hpp)
  const std::atomic<bool>* cancel = nullptr;  ///< optional; when true, no further run starts
  double retry_interval_s = 0.5;              ///< how long a thread waits after "ask again later"
};

/// One answer of a SpecSource: a spec to run; or no spec and `exhausted` (nothing left: the thread
/// ends); or no spec and not exhausted (ask again after BatchOptions::retry_interval_s).
struct SourceAnswer {
  std::optional<RunSpec> spec;
  bool exhausted = false;
};

/// Hands out the runs; called by one thread at a time.
using SpecSource = std::function<SourceAnswer()>;

/// Computes one run. Must be safe to call from several threads at once (share nothing mutable).
/// It fills policy, k, seed and series; the runner sets the record's spec and wall_seconds.
using RunFunction = std::function<RunRecord(const RunSpec&)>;

/// Receives each finished record; called by one thread at a time.
using RecordSink = std::function<void(const RunRecord&)>;

/// Where the worker threads' time went, in seconds of wall time summed over the threads: what
/// shows whether handing out runs and storing them holds the workers back.
struct WorkerTimes {
  double running = 0.0;       ///< in the run function
  double handing_out = 0.0;   ///< in the source (a store's claims)
  double storing = 0.0;       ///< in the sink (a store's writes)
  double waiting = 0.0;       ///< for the lock on the source and the sink, while another thread had it
  [[nodiscard]] double total() const { return running + handing_out + storing + waiting; }
};

struct BatchOutcome {
  std::size_t finished = 0;  ///< records handed to the sink
  bool cancelled = false;    ///< stopped by the cancel flag before the source was exhausted
  WorkerTimes times;         ///< not counting the sleeps of threads told to ask later
};

/// The number of worker threads `jobs` means: itself, or one per usable CPU (at least 1) for 0.
[[nodiscard]] unsigned resolve_jobs(unsigned jobs);

/// Runs what `source` hands out until it is exhausted (or cancelled), passing each record to `sink`
/// and counting it in `progress` (if given; finish() is called at the end). Uses
/// resolve_jobs(jobs) threads. Throws Error after the pool stopped if a run, the source or the sink threw.
BatchOutcome run_batch(const SpecSource& source, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress = nullptr);

/// The same for a fixed list: every spec of `specs` once, in order of hand-out, with
/// min(resolve_jobs(jobs), specs.size()) threads.
BatchOutcome run_batch(const std::vector<RunSpec>& specs, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress = nullptr);

}  // namespace mcswarm
