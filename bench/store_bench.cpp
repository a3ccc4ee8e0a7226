// How long the result store takes per run, next to the < 0.1 s a run's simulation should take.
//
// BM_WriteRun: one finished run of 1200 per-second samples, written in one transaction (the
// paper's study writes 1600 of these). BM_WriteRunTmpfs: the same on tmpfs, which separates
// SQLite's own work from the fsync at each commit. BM_ExportCsv: the export of 100 runs (120000
// series rows).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm {
namespace {

RunRecord synthetic_record(std::size_t run_id) {
  RunRecord record;
  record.spec.run_id = run_id;
  record.spec.assignments = {{"explorer.cohesion", std::string("mixed")},
                             {"radio.link.k", 0.25},
                             {"arena.seed", static_cast<std::int64_t>(run_id)}};
  record.policy = "mixed";
  record.k = 0.25;
  record.seed = run_id;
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

const ExperimentIdentity kIdentity{"[bench]\nruns = 1\n", "bench", ""};

void write_runs(benchmark::State& state, const std::filesystem::path& base) {
  const auto dir = fresh_dir(base, "write");
  {
    ResultStore store = ResultStore::open(dir / "bench.sqlite", kIdentity);
    std::size_t id = 0;
    RunRecord record = synthetic_record(0);
    for (auto _ : state) {
      record.spec.run_id = id;
      record.spec.assignments[2].value = static_cast<std::int64_t>(id);
      store.write_run(record);
      ++id;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(id) * 1200);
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

void BM_ExportCsv(benchmark::State& state) {
  const auto dir = fresh_dir(std::filesystem::temp_directory_path(), "export");
  {
    ResultStore store = ResultStore::open(dir / "bench.sqlite", kIdentity);
    for (std::size_t id = 0; id < 100; ++id) {
      RunRecord record = synthetic_record(id);
      store.write_run(record);
    }
    for (auto _ : state) store.export_csv(dir / "csv");
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 100 * 1200);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ExportCsv)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mcswarm
