#include "mcswarm/experiment/batch_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "mcswarm/core/cpu_count.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

std::string current_exception_message() {
  try {
    throw;
  } catch (const std::exception& error) {
    return error.what();
  } catch (...) {
    return "unknown exception";
  }
}

// "run 3f2a... (explorer.cohesion=mixed;experiment.seed=4)": how messages name a run.
std::string describe_run(const RunSpec& spec) {
  const std::string id = spec.run_id.empty() ? fmt::format("#{}", spec.position) : spec.run_id;
  return fmt::format("run {} ({})", id, spec.key());
}

BatchOutcome run_pool(const SpecSource& source, std::size_t threads, const BatchOptions& options,
                      const RunFunction& run, const RecordSink& sink, ProgressReporter* progress) {
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards the source, the sink, the progress reporter and everything below
  std::size_t finished = 0;
  bool exhausted = false;
  std::optional<std::string> first_failure;
  std::size_t failures = 0;

  const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(); };
  const auto should_stop = [&] { return failed.load() || cancelled(); };
  const auto record_failure = [&](std::string message) {  // with the mutex held
    failed = true;
    ++failures;
    if (!first_failure) first_failure = std::move(message);
  };
  const auto retry_interval = std::chrono::duration<double>(options.retry_interval_s);

  WorkerTimes times;  // summed over the threads, with the mutex held
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };

  const auto work = [&] {
    while (!should_stop()) {
      std::optional<RunSpec> spec;
      {
        const auto asked = Clock::now();
        const std::lock_guard lock(mutex);
        times.waiting += seconds_since(asked);
        if (exhausted || should_stop()) return;
        const auto handing_out = Clock::now();
        try {
          SourceAnswer answer = source();
          spec = std::move(answer.spec);
          if (!spec && answer.exhausted) exhausted = true;
        } catch (...) {
          record_failure(fmt::format("handing out runs failed: {}", current_exception_message()));
          return;
        }
        times.handing_out += seconds_since(handing_out);
        if (exhausted) return;
      }
      if (!spec) {
        std::this_thread::sleep_for(retry_interval);
        continue;
      }
      const char* stage = "failed";
      try {
        const auto started = Clock::now();
        RunRecord record = run(*spec);
        record.wall_seconds = seconds_since(started);
        record.spec = *spec;
        stage = "could not be stored";
        const auto finished_at = Clock::now();
        const std::lock_guard lock(mutex);
        const auto storing = Clock::now();
        times.running += record.wall_seconds;
        times.waiting += std::chrono::duration<double>(storing - finished_at).count();
        sink(record);
        times.storing += seconds_since(storing);
        ++finished;
        if (progress != nullptr) progress->run_finished();
      } catch (...) {
        const std::string message = current_exception_message();
        const std::lock_guard lock(mutex);
        record_failure(fmt::format("{} {}: {}", describe_run(*spec), stage, message));
      }
    }
  };

  {
    std::vector<std::jthread> pool;
    pool.reserve(threads);
    for (std::size_t i = 0; i < threads; ++i) pool.emplace_back(work);
  }  // the jthreads join here

  if (progress != nullptr) progress->finish();
  if (first_failure) {
    if (failures > 1) fail_runtime("{} (and {} more failures)", *first_failure, failures - 1);
    fail_runtime("{}", *first_failure);
  }
  return {.finished = finished, .cancelled = !exhausted && cancelled(), .times = times};
}

}  // namespace

unsigned resolve_jobs(unsigned jobs) {
  if (jobs > 0) return jobs;
  return available_cpus();
}

BatchOutcome run_batch(const SpecSource& source, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress) {
  return run_pool(source, resolve_jobs(options.jobs), options, run, sink, progress);
}

BatchOutcome run_batch(const std::vector<RunSpec>& specs, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress) {
  std::size_t next = 0;
  const SpecSource source = [&]() -> SourceAnswer {
    if (next == specs.size()) return {.spec = std::nullopt, .exhausted = true};
    return {.spec = specs[next++], .exhausted = false};
  };
  const std::size_t threads = std::min<std::size_t>(resolve_jobs(options.jobs), specs.size());
  BatchOutcome outcome = run_pool(source, threads, options, run, sink, progress);
  outcome.cancelled = outcome.cancelled && outcome.finished < specs.size();  // cancelled after the last run: done
  return outcome;
}

}  // namespace mcswarm
