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

}  // namespace

unsigned resolve_jobs(unsigned jobs) {
  if (jobs > 0) return jobs;
  return available_cpus();
}

BatchOutcome run_batch(const std::vector<RunSpec>& specs, const BatchOptions& options, const RunFunction& run,
                       const RecordSink& sink, ProgressReporter* progress) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards the sink, the progress reporter and everything below
  std::size_t finished = 0;
  std::optional<std::string> first_failure;
  std::size_t failures = 0;

  const auto should_stop = [&] { return failed.load() || (options.cancel != nullptr && options.cancel->load()); };

  const auto work = [&] {
    while (!should_stop()) {
      const std::size_t index = next.fetch_add(1);
      if (index >= specs.size()) return;
      const RunSpec& spec = specs[index];
      const char* stage = "failed";
      try {
        const auto started = std::chrono::steady_clock::now();
        RunRecord record = run(spec);
        record.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        record.spec = spec;
        stage = "could not be stored";
        const std::lock_guard lock(mutex);
        sink(record);
        ++finished;
        if (progress != nullptr) progress->run_finished();
      } catch (...) {
        const std::string message = current_exception_message();
        const std::lock_guard lock(mutex);
        failed = true;
        ++failures;
        if (!first_failure) first_failure = fmt::format("run {} ({}) {}: {}", spec.run_id, spec.key(), stage, message);
      }
    }
  };

  {
    const auto threads = std::min<std::size_t>(resolve_jobs(options.jobs), specs.size());
    std::vector<std::jthread> pool;
    pool.reserve(threads);
    for (std::size_t i = 0; i < threads; ++i) pool.emplace_back(work);
  }  // the jthreads join here

  if (progress != nullptr) progress->finish();
  if (first_failure) {
    if (failures > 1) fail("{} (and {} more runs failed)", *first_failure, failures - 1);
    fail("{}", *first_failure);
  }
  return {finished, finished < specs.size()};
}

}  // namespace mcswarm
