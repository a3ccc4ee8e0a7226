// Robot-ticks per second for swarms of 10, 100 and 1000 robots: how the cost of a tick grows with
// the swarm (issue 12: the cost per robot-tick at 1000 robots should be within 2x of that at 10).
//
// Each swarm explores an arena scaled to it at the paper's density (scaled_for_swarm, as
// configs/swarm-1000.toml), seed 1, the constant cohesion policy (so that robots keep meeting, as
// the cohesion policies of the study make them do). A benchmark builds the simulation (arena
// generation is not timed), runs a warm-up of kWarmUpSeconds simulated seconds so that the robots
// have left their start cluster, and then times kTimedTicks whole ticks (step(): controllers,
// MAC, medium, physics, rangefinders, metrics), kRepetitions times. Items are robot-ticks, so
// items_per_second at 10, 100 and 1000 robots compare directly; their ratio is the growth of the
// cost per robot-tick. Times are CPU times (the machine is shared), medians of the repetitions.
//
// Radios: the paper's link model (k = 1/4) and the perfect link (every frame arrives, however far).
// MACs: naive broadcast at every size, because this branch's mixed-criticality MAC (the paper's
// protocol) keeps its acknowledgements in 64-bit sets, so it takes at most 64 nodes; the paper's
// protocol is measured at 10 robots and at its limit of 64 robots.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

constexpr std::int64_t kWarmUpSeconds = 5;
constexpr std::int64_t kTimedTicks = 2000;  // 20 simulated seconds
constexpr int kRepetitions = 3;             // each from a fresh simulation; the median is reported

enum class Radio { kPaperLink, kPerfectLink };
enum class Mac { kNaiveBroadcast, kMixedCriticality };

SimulationSettings swarm_settings(int robots, Radio radio, Mac mac) {
  SimulationSettings settings;
  settings.arena = scaled_for_swarm(ArenaGeneratorSettings{}, robots);
  settings.seed = 1;
  settings.cohesion = ConstantCohesion{};
  if (radio == Radio::kPerfectLink) settings.link = PerfectLink{};
  else settings.link = PaperLinkModel::with_k(0.25);
  if (mac == Mac::kNaiveBroadcast) settings.mac = NaiveBroadcastSettings{};
  else settings.mac = MixedCriticalitySettings{};
  return settings;
}

void BM_SwarmTicks(benchmark::State& bench, Radio radio, Mac mac) {
  const int robots = static_cast<int>(bench.range(0));
  Simulation simulation(swarm_settings(robots, radio, mac));
  simulation.run_until(Tick(kWarmUpSeconds * kTicksPerSecond));
  for (auto _ : bench) simulation.step();
  benchmark::DoNotOptimize(simulation.state().now);
  bench.SetItemsProcessed(bench.iterations() * robots);
}

/// The common options, and the swarm sizes: 10, 100 and 1000 robots, or up to `largest`.
void swarm_sizes(benchmark::internal::Benchmark* bench, int largest) {
  for (const int robots : {10, 100, 1000})
    if (robots <= largest) bench->Arg(robots);
  if (largest < 100) bench->Arg(largest);
  bench->Iterations(kTimedTicks)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
  bench->Unit(benchmark::kMicrosecond);
}
void every_size(benchmark::internal::Benchmark* bench) { swarm_sizes(bench, 1000); }
void up_to_the_mixed_criticality_limit(benchmark::internal::Benchmark* bench) { swarm_sizes(bench, 64); }

BENCHMARK_CAPTURE(BM_SwarmTicks, naive_paper_link, Radio::kPaperLink, Mac::kNaiveBroadcast)->Apply(every_size);
BENCHMARK_CAPTURE(BM_SwarmTicks, naive_perfect_link, Radio::kPerfectLink, Mac::kNaiveBroadcast)->Apply(every_size);
BENCHMARK_CAPTURE(BM_SwarmTicks, mixed_criticality_paper_link, Radio::kPaperLink, Mac::kMixedCriticality)
    ->Apply(up_to_the_mixed_criticality_limit);
BENCHMARK_CAPTURE(BM_SwarmTicks, mixed_criticality_perfect_link, Radio::kPerfectLink, Mac::kMixedCriticality)
    ->Apply(up_to_the_mixed_criticality_limit);

}  // namespace
}  // namespace mcswarm
