// Robot-ticks per second for swarms of 10, 100 and 1000 robots: how the cost of a tick grows with
// the swarm (issue 12: the cost per robot-tick at 1000 robots should be within 2x of that at 10).
//
// Each swarm explores an arena scaled to it at the paper's density (scaled_for_swarm, as
// configs/swarm-1000.toml; paper_swarm_settings in bench_settings.hpp), seed 1, the constant
// cohesion policy (so that robots keep meeting, as the cohesion policies of the study make them
// do). A benchmark builds the simulation (arena generation is not timed), runs a warm-up of
// kWarmUpSeconds simulated seconds so that the robots have left their start cluster, and then
// times kTimedTicks whole ticks (step(): controllers, MAC, medium, physics, rangefinders,
// metrics), kRepetitions times. Items are robot-ticks, so items_per_second at 10, 100 and 1000
// robots compare directly; their ratio is the growth of the cost per robot-tick. Times are CPU
// times (the machine is shared), medians of the repetitions. bench/run_bench times the phases of
// a tick at the same sizes (for the mixed-criticality policy, from 300 s into the run).
//
// The MAC is the paper's protocol (mixed-criticality, its default buffers, one slot per robot) at
// every size; the links are the paper's link model (k = 1/4) and the perfect link (every frame
// arrives, however far: every robot hears every sender, the most work for the receivers).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "bench_settings.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

constexpr std::int64_t kWarmUpSeconds = 5;
constexpr std::int64_t kTimedTicks = 2000;  // 20 simulated seconds
constexpr int kRepetitions = 3;             // each from a fresh simulation; the median is reported

enum class Radio { kPaperLink, kPerfectLink };

SimulationSettings settings_for(int robots, Radio radio) {
  if (radio == Radio::kPerfectLink) return paper_swarm_settings(robots, ConstantCohesion{}, PerfectLink{});
  return paper_swarm_settings(robots, ConstantCohesion{});  // the paper's link, k = 1/4
}

void BM_SwarmTicks(benchmark::State& bench, Radio radio) {
  const int robots = static_cast<int>(bench.range(0));
  Simulation simulation(settings_for(robots, radio));
  simulation.run_until(Tick(kWarmUpSeconds * kTicksPerSecond));
  for (auto _ : bench) simulation.step();
  benchmark::DoNotOptimize(simulation.state().now);
  bench.SetItemsProcessed(bench.iterations() * robots);
}

/// The common options and the swarm sizes: 10, 100 and 1000 robots.
void every_size(benchmark::internal::Benchmark* bench) {
  for (const int robots : {10, 100, 1000}) bench->Arg(robots);
  bench->Iterations(kTimedTicks)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
  bench->Unit(benchmark::kMicrosecond);
}

BENCHMARK_CAPTURE(BM_SwarmTicks, paper_link, Radio::kPaperLink)->Apply(every_size);
BENCHMARK_CAPTURE(BM_SwarmTicks, perfect_link, Radio::kPerfectLink)->Apply(every_size);

}  // namespace
}  // namespace mcswarm
