// Benchmarks of a whole exploration run and of the phases of one tick.
//
// BM_WholeRun is the figure the project is judged by: one 1200 s run (120000 ticks, 10 robots) of
// the paper's configuration at k = 1/4, seed 1, from building the simulation (arena generation
// included) to the last tick, for the mixed-criticality policy and for no cohesion. It reports
// the median of 5 repetitions of 3 runs each; issue 12's target is 100 ms (issue 4's was 250 ms).
//
// The phase benchmarks measure each phase of step() (sim/simulation.cpp) for the whole swarm,
// through the same library calls the simulation makes, at 10, 100 and 1000 robots (the benchmark's
// argument; issue 12). Each size is the mixed run (mixed-criticality policy, k = 1/4, seed 1) of
// paper_swarm_settings (bench_settings.hpp): at 10 robots the paper's configuration and arena, at
// 100 and 1000 the paper's arena scaled to the swarm at the paper's density, as bench/swarm_bench.
// They start from the state after 300 simulated seconds at every size (robots spread over a partly
// explored arena, some near walls, MACs busy), so that the sizes differ only in the swarm: the
// moment matters (after 30 s, 100 robots' control steps cost 1.5 times as much per robot-tick as
// after 300 s). That state is captured once per size and process (the 1000-robot warm-up takes
// 10-15 s) and each run of a benchmark works on its own copy of it:
//   BM_MacActAll            MAC act of every node (the tick advances every iteration, so the slot
//                           owner rotates as in a run);
//   BM_AdvanceBodies        the physics tick, from the same bodies and wheel commands every time;
//   BM_MediumDeliver        the medium for the frames offered in the captured tick (counter
//                           "frames": how many);
//   BM_ReadAllRangefinders  the eight rangefinders of every robot;
//   BM_ControllerStepAll    one control step of every robot on its captured perception (the tick
//                           advances, so the stuck and expiry logic runs as in a run);
//   BM_Step                 whole ticks, the simulation running on from 300 s: to 600 s (30000
//                           ticks) for 10 and 100 robots, to 320 s (2000 ticks) for 1000 robots,
//                           whose 300 s would take over 10 s per repetition.
// Each runs 5 repetitions and reports their mean, median, standard deviation and coefficient of
// variation; the median is the figure (the machine is shared). Items are robot-ticks, so
// items_per_second compares across swarm sizes (at 10 robots over at 1000: how much a phase's cost
// per robot-tick grows) and with a whole 10-robot run's 1.2 million.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "bench_settings.hpp"
#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

constexpr int kPaperRobots = 10;
constexpr std::int64_t kWarmUpSeconds = 300;  // the phase benchmarks' capture: mid-run, at every size
constexpr int kRepetitions = 5;               // of every phase benchmark; the median is the figure

void BM_WholeRun(benchmark::State& state, const CohesionPolicy& cohesion) {
  const SimulationSettings settings = paper_swarm_settings(kPaperRobots, cohesion);
  for (auto _ : state) {
    Simulation simulation(settings);
    simulation.run();
    benchmark::DoNotOptimize(simulation.series().back());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(settings.duration.count()) *
                          settings.arena.robot_count);
}
BENCHMARK_CAPTURE(BM_WholeRun, mixed, CohesionPolicy{MixedCriticalityCohesion{}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_WholeRun, none, CohesionPolicy{NoCohesion{}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

/// The mixed run of `robots` robots (paper_swarm_settings) after its warm-up, plus one more tick
/// with its intermediate values kept: the frames offered, the bodies before motion, the
/// perceptions of the control steps.
struct Capture {
  SimulationSpec spec;
  SimulationState state{spec};
  std::vector<BodyState> bodies_before_motion;  ///< at the start of the captured tick
  std::vector<Perception> perceptions;          ///< of the captured tick (without received payloads)

  explicit Capture(int robots) : spec(paper_swarm_settings(robots, MixedCriticalityCohesion{})) {
    while (state.now < Tick(kWarmUpSeconds * kTicksPerSecond)) step(spec, state);
    bodies_before_motion = state.bodies;
    step(spec, state);
    for (std::size_t i = 0; i < state.bodies.size(); ++i)
      perceptions.push_back({.now = state.now, .pose = state.bodies[i].pose, .ranges = state.ranges[i],
                             .received = nullptr, .criticality = state.macs[i].criticality()});
  }
};

/// The capture for `robots` robots, made the first time it is asked for and kept for the rest of
/// the process: the library calls a benchmark function several times (to choose its iteration
/// count, once per repetition), and the larger swarms' warm-ups take seconds.
const Capture& capture(int robots) {
  static std::map<int, std::unique_ptr<const Capture>> captures;
  std::unique_ptr<const Capture>& entry = captures[robots];
  if (!entry) entry = std::make_unique<const Capture>(robots);
  return *entry;
}

/// What one call of a phase benchmark works on: the capture's spec and its own deep copy of the
/// captured state (the phases change the MACs, the medium, the controllers), so every call and
/// repetition starts from the same state whatever ran before it.
struct MidRun {
  const Capture& captured;
  const SimulationSpec& spec = captured.spec;
  SimulationState state{captured.state};
  std::vector<Perception> perceptions{captured.perceptions};

  explicit MidRun(const benchmark::State& bench) : captured(capture(static_cast<int>(bench.range(0)))) {}
  [[nodiscard]] std::int64_t robots() const { return static_cast<std::int64_t>(state.bodies.size()); }
};

/// The swarm sizes (10, 100 and 1000 robots) and the repetitions every phase benchmark runs with.
void every_size(benchmark::internal::Benchmark* bench) {
  for (const int robots : {10, 100, 1000}) bench->Arg(robots);
  bench->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
}

void BM_MacActAll(benchmark::State& bench) {
  MidRun run(bench);
  Tick t = run.state.now;
  for (auto _ : bench) {
    ++t;
    for (std::size_t i = 0; i < run.state.macs.size(); ++i) run.state.outgoing[i] = run.state.macs[i].act(t);
    benchmark::DoNotOptimize(run.state.outgoing.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_MacActAll)->Apply(every_size);

void BM_AdvanceBodies(benchmark::State& bench) {
  MidRun run(bench);
  const std::vector<BodyState>& before = run.captured.bodies_before_motion;
  std::vector<BodyState> bodies = before;
  for (auto _ : bench) {
    bodies = before;  // copying the bodies is 1-2 % of the physics (6 ns of 250 ns for ten robots)
    advance_bodies(run.spec.settings.robot, run.spec.scene, bodies, run.state.wheels);
    benchmark::DoNotOptimize(bodies.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_AdvanceBodies)->Apply(every_size);

void BM_MediumDeliver(benchmark::State& bench) {
  MidRun run(bench);
  SimulationState& s = run.state;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) s.positions[i] = s.bodies[i].pose.position;
  for (auto _ : bench) {
    s.medium.deliver(s.now, s.outgoing, s.positions, s.received);
    benchmark::DoNotOptimize(s.received.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
  const auto offered = [](const std::optional<Frame>& frame) { return frame.has_value(); };
  bench.counters["frames"] = static_cast<double>(std::count_if(s.outgoing.begin(), s.outgoing.end(), offered));
}
BENCHMARK(BM_MediumDeliver)->Apply(every_size);

void BM_ReadAllRangefinders(benchmark::State& bench) {
  MidRun run(bench);
  for (auto _ : bench) {
    read_all_rangefinders(run.spec.settings.robot, run.spec.scene, run.state.bodies, run.state.ranges);
    benchmark::DoNotOptimize(run.state.ranges.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_ReadAllRangefinders)->Apply(every_size);

void BM_ControllerStepAll(benchmark::State& bench) {
  MidRun run(bench);
  SimulationState& s = run.state;
  Tick t = s.now;
  for (auto _ : bench) {
    ++t;
    for (Perception& perception : run.perceptions) perception.now = t;
    s.controller->step(run.perceptions, s.outputs);
    benchmark::DoNotOptimize(s.outputs.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_ControllerStepAll)->Apply(every_size);

void BM_Step(benchmark::State& bench) {
  MidRun run(bench);
  for (auto _ : bench) step(run.spec, run.state);
  benchmark::DoNotOptimize(run.state.now);
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
// A fixed stretch of the run rather than however far the library's timer would let the swarm go
// (the robots' work changes as the map fills): from 300 s to 600 s, to 320 s for 1000 robots.
BENCHMARK(BM_Step)->Arg(10)->Arg(100)->Iterations(30000)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);
BENCHMARK(BM_Step)->Arg(1000)->Iterations(2000)->Repetitions(kRepetitions)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace mcswarm
