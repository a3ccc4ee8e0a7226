// How long the result store takes per run, next to the < 0.1 s a run's simulation should take.
//
// BM_WriteRun: one finished run of 1200 per-second samples, written in one transaction (the
// paper's study writes 1600 of these). BM_WriteRunTmpfs: the same on tmpfs, which separates
// SQLite's own work from the fsync at each commit. BM_ClaimAndStore: what a sweep's store side (and
// MPI rank 0) does per run of the paper's study: claim it, then store it; its rate is rank 0's
// commit throughput (docs/cluster.md). BM_ExportCsv: the export of
// 100 runs (120000 series rows).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/study.hpp"

namespace mcswarm {
namespace {

// The effective config of run `index`: about the size of the paper config's (3-4 kB).
std::string config_of(std::size_t index) {
  std::string text = fmt::format("[experiment]\nseed = {}\n", index);
  for (int key = 0; key < 100; ++key) text += fmt::format("[table{}]\nkey = \"a value of some length\"\n", key);
  return text;
}

RunRecord synthetic_record(std::size_t index) {
  RunRecord record;
  record.spec.position = index;
  record.spec.run_id = run_id_for(config_of(index), kBehaviourVersion);
  record.policy = "mixed";
  record.k = 0.25;
  record.seed = index;
  for (std::size_t s = 1; s <= 1200; ++s) {
    SecondSample sample;
    sample.time_s = static_cast<double>(s);
    sample.coverage = static_cast<double>(s) / 1337.0;
    sample.coverage_union = sample.coverage * 0.9;
    sample.hi_fraction = 0.1;
    sample.messages_sent = s * 10;
    sample.messages_confirmed = s * 8;
    sample.messages_expired = s / 10;
    sample.false_occupied = s % 7;
    record.series.push_back(sample);
  }
  return record;
}

// A fresh directory under `base` (removed first if a previous run left it behind).
std::filesystem::path fresh_dir(const std::filesystem::path& base, const char* name) {
  const auto path = base / fmt::format("mcswarm-bench-{}-{}", getpid(), name);
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
  return path;
}

const StudyIdentity kIdentity{"[bench]\nruns = 1\n", kBehaviourVersion, "bench"};

void write_runs(benchmark::State& state, const std::filesystem::path& base) {
  const auto dir = fresh_dir(base, "write");
  {
    ResultStore store = ResultStore::open_study(dir / "bench.sqlite", kIdentity);
    std::size_t index = 0;
    RunRecord record = synthetic_record(0);
    for (auto _ : state) {
      state.PauseTiming();
      const std::string config = config_of(index);
      record.spec.run_id = run_id_for(config, kBehaviourVersion);
      state.ResumeTiming();
      store.write_run(record, config);
      ++index;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(index) * 1200);
  }
  std::filesystem::remove_all(dir);
}

// On the temporary directory's file system: the cost a sweep pays, fsync included.
void BM_WriteRun(benchmark::State& state) { write_runs(state, std::filesystem::temp_directory_path()); }
BENCHMARK(BM_WriteRun)->Unit(benchmark::kMillisecond);

// On tmpfs, where fsync is free: SQLite's own work (statements, B-tree, WAL frames).
void BM_WriteRunTmpfs(benchmark::State& state) {
  if (!std::filesystem::is_directory("/dev/shm")) {
    state.SkipWithError("no /dev/shm");
    return;
  }
  write_runs(state, "/dev/shm");
}
BENCHMARK(BM_WriteRunTmpfs)->Unit(benchmark::kMillisecond);

// Rank 0's work per run, as StudySession does it for a sweep or an MPI job: claim the next run of
// the paper's study (one transaction), then store its record (its effective config computed from
// the config and the run's assignments, one transaction that also drops the claim).
void BM_ClaimAndStore(benchmark::State& state) {
  const auto dir = fresh_dir(std::filesystem::temp_directory_path(), "claim");
  {
    const ConfigSource source = builtin_config_source();  // 1600 runs: more than the iterations here
    StudyOptions options;
    options.database = dir / "bench.sqlite";
    const StudyPlan plan = plan_study(source, options);
    StudySession session(source, plan, options);
    RunRecord record = synthetic_record(0);
    std::size_t stored = 0;
    for (auto _ : state) {
      const SourceAnswer answer = session.next();
      if (!answer.spec) {
        state.SkipWithError("ran out of runs");
        break;
      }
      record.spec = *answer.spec;
      session.store(record);
      ++stored;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(stored));  // items/s = runs stored per second
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ClaimAndStore)->Unit(benchmark::kMillisecond);

void BM_ExportCsv(benchmark::State& state) {
  const auto dir = fresh_dir(std::filesystem::temp_directory_path(), "export");
  {
    ResultStore store = ResultStore::open_study(dir / "bench.sqlite", kIdentity);
    for (std::size_t index = 0; index < 100; ++index) {
      const RunRecord record = synthetic_record(index);
      store.write_run(record, config_of(index));
    }
    for (auto _ : state) store.export_csv(dir / "csv");
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 100 * 1200);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ExportCsv)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mcswarm
