// What recording a trace costs (issue 10: at most 20 % of a run's time).
//
// All on the paper's run of run_bench.cpp (1200 s, 10 robots, mixed policy, k = 1/4, seed 1):
//   BM_Run/plain        the run alone, as run_experiment does it;
//   BM_Run/traced       the same with a trace recorded and written to a file (what
//                       `mcswarm run --trace` adds); the ratio of the two medians is the overhead;
//   BM_RecordToMemory   the run with the recorder writing the trace's bytes to memory, not a file;
//   BM_EncodeTrace      turning a whole trace into file bytes (what `mcswarm view` does to embed one);
//   BM_DecodeTrace      reading those bytes back (what `mcswarm view` does to check a trace).
// The trace's size is reported as the counter trace_bytes.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>

#include "mcswarm/experiment/run.hpp"
#include "mcswarm/trace/trace_format.hpp"
#include "mcswarm/trace/trace_recorder.hpp"

namespace mcswarm {
namespace {

ExperimentConfig paper_run() {
  ExperimentConfig config;  // the defaults are the paper's configuration, k = 1/4
  config.seed = 1;
  config.cohesion = MixedCriticalityCohesion{};
  return config;
}

std::filesystem::path scratch_trace() {
  return std::filesystem::temp_directory_path() / ("mcswarm-trace-bench-" + std::to_string(getpid()) + ".trace");
}

void BM_Run(benchmark::State& state, bool traced) {
  const ExperimentConfig config = paper_run();
  RunOptions options;
  const auto path = scratch_trace();
  if (traced) options.trace = TraceRequest{.path = path, .config_text = "", .settings = {}};
  for (auto _ : state) {
    const Simulation simulation = run_experiment(config, options);
    benchmark::DoNotOptimize(simulation.series().back());
  }
  if (traced) {
    state.counters["trace_bytes"] = static_cast<double>(std::filesystem::file_size(path));
    std::filesystem::remove(path);
  }
}
BENCHMARK_CAPTURE(BM_Run, plain, false)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(7)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_Run, traced, true)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(7)->ReportAggregatesOnly(true);

/// The trace file's bytes of the paper's run, recorded into memory.
std::string recorded_bytes() {
  const ExperimentConfig config = paper_run();
  Simulation simulation(config);
  std::string bytes;
  TraceRecorder recorder(simulation.spec(), {}, [&bytes](std::string_view b) { bytes.append(b); });
  recorder.observe(simulation.spec(), simulation.state());
  while (simulation.now() < Tick(config.duration.count())) {
    simulation.step();
    recorder.observe(simulation.spec(), simulation.state());
  }
  return bytes;
}

Trace recorded_trace() { return decode_trace(recorded_bytes(), "bench"); }

void BM_RecordToMemory(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(recorded_bytes().size());
}
BENCHMARK(BM_RecordToMemory)->Unit(benchmark::kMillisecond)->Iterations(3)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_EncodeTrace(benchmark::State& state) {
  const Trace trace = recorded_trace();
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string encoded = encode_trace(trace);
    bytes = encoded.size();
    benchmark::DoNotOptimize(encoded.data());
  }
  state.counters["trace_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodeTrace)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_DecodeTrace(benchmark::State& state) {
  const std::string encoded = recorded_bytes();
  for (auto _ : state) benchmark::DoNotOptimize(decode_trace(encoded, "bench").poses.back());
}
BENCHMARK(BM_DecodeTrace)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace mcswarm
