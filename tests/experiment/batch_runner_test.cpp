#include "mcswarm/experiment/batch_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "store_test_support.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using testing::failure_of;

using ::testing::HasSubstr;

std::vector<RunSpec> small_sweep() { return expand_sweep(testing::paper_axes({0.25, 1.0}, 3)); }  // 24 runs

RunRecord quick_run(const RunSpec& spec) { return testing::synthetic_run(spec, 5); }

TEST(ResolveJobs, ZeroMeansOnePerCore) {
  EXPECT_GE(resolve_jobs(0), 1U);
  EXPECT_EQ(resolve_jobs(3), 3U);
}

class RunBatchJobs : public ::testing::TestWithParam<unsigned> {};

TEST_P(RunBatchJobs, EverySpecReachesTheSinkExactlyOnceWithItsSpec) {
  const auto specs = small_sweep();
  std::vector<std::size_t> seen;
  const BatchOutcome outcome = run_batch(specs, {.jobs = GetParam()}, quick_run, [&](const RunRecord& record) {
    EXPECT_EQ(record.spec, specs[record.spec.position]);
    EXPECT_EQ(record.series.size(), 5U);
    EXPECT_GE(record.wall_seconds, 0.0);
    seen.push_back(record.spec.position);
  });
  EXPECT_EQ(outcome.finished, specs.size());
  EXPECT_FALSE(outcome.cancelled);
  std::sort(seen.begin(), seen.end());
  std::vector<std::size_t> expected(specs.size());
  for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = i;
  EXPECT_EQ(seen, expected);
}

INSTANTIATE_TEST_SUITE_P(Jobs, RunBatchJobs, ::testing::Values(1U, 2U, 7U, 100U));

TEST(RunBatch, TheRunnerSetsSpecAndWallTime) {
  const auto specs = small_sweep();
  run_batch(
      {specs[4]}, {.jobs = 1}, [](const RunSpec&) { return RunRecord{}; },
      [&](const RunRecord& record) {
        EXPECT_EQ(record.spec, specs[4]);
        EXPECT_GE(record.wall_seconds, 0.0);
      });
}

TEST(RunBatch, WorkerTimesSayWhereTheThreadsTimeWent) {
  // Sleeps are lower bounds: 6 runs of at least 20 ms and 6 stores of at least 5 ms, over 2 threads.
  std::vector<RunSpec> specs = small_sweep();
  specs.resize(6);
  const auto slow_run = [](const RunSpec& spec) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return quick_run(spec);
  };
  const BatchOutcome outcome = run_batch(specs, {.jobs = 2}, slow_run, [](const RunRecord&) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  });
  EXPECT_GE(outcome.times.running, 6 * 0.020);
  EXPECT_GE(outcome.times.storing, 6 * 0.005);
  EXPECT_LT(outcome.times.storing, outcome.times.running);
  EXPECT_GE(outcome.times.handing_out, 0.0);
  EXPECT_GE(outcome.times.waiting, 0.0);
  EXPECT_DOUBLE_EQ(outcome.times.total(), outcome.times.running + outcome.times.handing_out + outcome.times.storing +
                                              outcome.times.waiting);
}

TEST(RunBatch, LawTheSinkIsNeverCalledConcurrently) {
  const auto specs = small_sweep();
  std::atomic<int> inside{0};
  std::atomic<int> most{0};
  run_batch(specs, {.jobs = 4}, quick_run, [&](const RunRecord&) {
    const int now = ++inside;
    most = std::max(most.load(), now);
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // widen any race window
    --inside;
  });
  EXPECT_EQ(most.load(), 1);
}

TEST(RunBatch, AFailedRunIsReportedWithItsKeyAfterTheOthersAreStored) {
  const auto specs = small_sweep();
  std::vector<std::size_t> stored;
  const auto run = [](const RunSpec& spec) {
    if (spec.position == 3) throw std::runtime_error("the arena has no free cell");
    return quick_run(spec);
  };
  const std::string message = failure_of([&] {
    run_batch(specs, {.jobs = 1}, run, [&](const RunRecord& record) { stored.push_back(record.spec.position); });
  });
  // One worker takes the specs in order: 0, 1, 2 are stored, 3 fails, and no further run starts.
  EXPECT_EQ(message, "run #3 (" + specs[3].key() + ") failed: the arena has no free cell");
  EXPECT_EQ(stored, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(RunBatch, SeveralFailuresAreCounted) {
  const auto specs = small_sweep();
  std::atomic<int> started{0};
  const auto run = [&](const RunSpec& spec) -> RunRecord {
    ++started;
    // Both workers' first runs fail; each waits for the other to have started, so both fail.
    while (started.load() < 2) std::this_thread::yield();
    throw Error(fmt::format("bad {}", spec.position));
  };
  const std::string message = failure_of([&] { run_batch(specs, {.jobs = 2}, run, [](const RunRecord&) {}); });
  EXPECT_THAT(message, HasSubstr(") failed: bad "));
  EXPECT_THAT(message, HasSubstr("(and 1 more failures)"));
}

TEST(RunBatch, AFailingSinkIsReportedAsNotStored) {
  const auto specs = small_sweep();
  const std::string message =
      failure_of([&] { run_batch(specs, {.jobs = 1}, quick_run, [](const RunRecord&) { throw Error("disk full"); }); });
  EXPECT_EQ(message, "run #0 (" + specs[0].key() + ") could not be stored: disk full");
}

TEST(RunBatch, CancellationFinishesTheRunInProgressAndStartsNoOther) {
  const auto specs = small_sweep();
  std::atomic<bool> cancel{false};
  std::vector<std::size_t> stored;
  const auto run = [&](const RunSpec& spec) {
    if (spec.position == 2) cancel = true;  // as if SIGINT arrived during run 2
    return quick_run(spec);
  };
  const BatchOutcome outcome = run_batch(specs, {.jobs = 1, .cancel = &cancel}, run,
                                         [&](const RunRecord& record) { stored.push_back(record.spec.position); });
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_EQ(outcome.finished, 3U);
  EXPECT_EQ(stored, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(RunBatch, AlreadyCancelledRunsNothing) {
  const std::atomic<bool> cancel{true};
  int calls = 0;
  const BatchOutcome outcome =
      run_batch(small_sweep(), {.jobs = 2, .cancel = &cancel}, quick_run, [&](const RunRecord&) { ++calls; });
  EXPECT_TRUE(outcome.cancelled);
  EXPECT_EQ(outcome.finished, 0U);
  EXPECT_EQ(calls, 0);
}

TEST(RunBatch, NoSpecsIsNotCancelled) {
  const BatchOutcome outcome = run_batch(std::vector<RunSpec>{}, {}, quick_run, [](const RunRecord&) {});
  EXPECT_EQ(outcome.finished, 0U);
  EXPECT_FALSE(outcome.cancelled);
}

TEST(RunBatch, CountsEveryStoredRunInTheProgressAndFinishesIt) {
  const auto specs = small_sweep();
  std::ostringstream out;
  ProgressOptions options;
  options.line_steps = 1;  // plain output: only the final line
  ProgressReporter progress(specs.size() + 6, 6, out, options);
  run_batch(
      specs, {.jobs = 2}, quick_run, [](const RunRecord&) {}, &progress);
  EXPECT_EQ(progress.done(), 30U);
  EXPECT_THAT(out.str(), HasSubstr("30/30 runs"));
  EXPECT_THAT(out.str(), HasSubstr("done in"));
}

TEST(RunBatch, ARunWithAnIdIsNamedByIt) {
  auto specs = small_sweep();
  specs[0].run_id = "0123456789abcdef";
  const std::string message = failure_of(
      [&] { run_batch({specs[0]}, {.jobs = 1}, quick_run, [](const RunRecord&) { throw Error("disk full"); }); });
  EXPECT_EQ(message, "run 0123456789abcdef (" + specs[0].key() + ") could not be stored: disk full");
}

// A source that says "ask again later" makes the asking thread wait, without holding the others
// back, until it hands out a run or says it has none left.
TEST(RunBatchSource, AThreadToldToAskLaterWaitsAndTheOthersKeepStoring) {
  const auto specs = small_sweep();
  std::size_t next = 0;
  int later = 0;
  const SpecSource source = [&]() -> SourceAnswer {
    if (next == 5 && later < 3) {  // the 6th run is held by "another process" for three requests
      ++later;
      return {.spec = std::nullopt, .exhausted = false};
    }
    if (next == specs.size()) return {.spec = std::nullopt, .exhausted = true};
    return {.spec = specs[next++], .exhausted = false};
  };
  std::vector<std::size_t> stored;
  const BatchOutcome outcome = run_batch(source, {.jobs = 2, .retry_interval_s = 0.01}, quick_run,
                                         [&](const RunRecord& record) { stored.push_back(record.spec.position); });
  EXPECT_EQ(outcome.finished, specs.size());
  EXPECT_FALSE(outcome.cancelled);
  EXPECT_GE(later, 3);
  std::sort(stored.begin(), stored.end());
  for (std::size_t i = 0; i < stored.size(); ++i) EXPECT_EQ(stored[i], i);
}

TEST(RunBatchSource, AFailingSourceStopsTheBatchWithItsMessage) {
  const auto specs = small_sweep();
  std::size_t next = 0;
  const SpecSource source = [&]() -> SourceAnswer {
    if (next == 2) throw Error("the store is locked");
    return {.spec = specs[next++], .exhausted = false};
  };
  std::size_t stored = 0;
  EXPECT_EQ(failure_of([&] { run_batch(source, {.jobs = 1}, quick_run, [&](const RunRecord&) { ++stored; }); }),
            "handing out runs failed: the store is locked");
  EXPECT_EQ(stored, 2U);
}

// The determinism guarantee of `mcswarm sweep --jobs N`: workers finish runs in different orders,
// but ids come from the expansion and the export sorts by them, so the files are byte-identical.
TEST(RunBatch, ExportedResultsAreIdenticalForOneAndTwoJobs) {
  const testing::TempDir dir;
  const auto specs = testing::identified_sweep(testing::paper_axes({0.125, 1.0}, 4));  // 32 runs
  const auto sweep_into = [&](const std::string& name, unsigned jobs) {
    ResultStore store = ResultStore::open_study(dir / (name + ".sqlite"), testing::synthetic_study());
    // Uneven run times make the completion order differ between the two pools.
    const auto run = [](const RunSpec& spec) {
      std::this_thread::sleep_for(std::chrono::microseconds((spec.position * 7919) % 2000));
      return testing::synthetic_run(spec, 60);
    };
    std::vector<std::size_t> order;
    run_batch(specs, {.jobs = jobs}, run, [&](const RunRecord& record) {
      store.write_run(record, testing::synthetic_config(record.spec));
      order.push_back(record.spec.position);
    });
    store.export_csv(dir / name);
    return order;
  };
  const auto order1 = sweep_into("jobs1", 1);
  const auto order2 = sweep_into("jobs2", 2);
  EXPECT_TRUE(std::is_sorted(order1.begin(), order1.end()));
  const std::string runs1 = testing::read_file(dir / "jobs1" / "runs.csv");
  const std::string series1 = testing::read_file(dir / "jobs1" / "series.csv");
  EXPECT_EQ(std::count(series1.begin(), series1.end(), '\n'), 1 + 32 * 60);
  EXPECT_EQ(runs1, testing::read_file(dir / "jobs2" / "runs.csv"));
  EXPECT_EQ(series1, testing::read_file(dir / "jobs2" / "series.csv"));
}

}  // namespace
}  // namespace mcswarm
