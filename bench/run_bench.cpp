// Benchmarks of a whole exploration run and of the phases of one tick.
//
// BM_WholeRun is the figure the project is judged by: one 1200 s run (120000 ticks, 10 robots) of
// the paper's configuration at k = 1/4, seed 1, from building the simulation (arena generation
// included) to the last tick, for the mixed-criticality policy and for no cohesion. It reports
// the median of 5 repetitions of 3 runs each; the budget is 100 ms (issue target: 250 ms).
//
// The phase benchmarks start from the state after 300 simulated seconds of the mixed run (robots
// spread over a partly explored arena, some near walls, MACs busy) and time one phase of step()
// (sim/simulation.cpp) for all ten robots, through the same library calls the simulation makes:
//   BM_MacActAll            MAC act of every node (the tick advances every iteration, so the slot
//                           owner rotates as in a run);
//   BM_AdvanceBodies        the physics tick, from the same bodies and wheel commands every time;
//   BM_MediumDeliver        the medium for the frames offered in the captured tick;
//   BM_ReadAllRangefinders  the eight rangefinders of every robot;
//   BM_ControllerStepAll    one control step of every robot on its captured perception (the tick
//                           advances, so the stuck and expiry logic runs as in a run);
//   BM_Step                 a whole tick, the simulation running on from 300 s to 600 s.
// Items are robot ticks, so items_per_second compares directly with a whole run's 1.2 million.
#include <benchmark/benchmark.h>

#include <vector>

#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

constexpr std::uint64_t kSeed = 1;
constexpr double kK = 0.25;
constexpr std::int64_t kMidRunSeconds = 300;

SimulationSettings paper_settings(const CohesionPolicy& cohesion) {
  SimulationSettings settings;  // the defaults are the paper's configuration (simulation_settings.hpp)
  settings.seed = kSeed;
  settings.link = PaperLinkModel::with_k(kK);
  settings.cohesion = cohesion;
  return settings;
}

void BM_WholeRun(benchmark::State& state, const CohesionPolicy& cohesion) {
  const SimulationSettings settings = paper_settings(cohesion);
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

/// The mixed run after kMidRunSeconds, plus one more tick with its intermediate values kept: the
/// frames offered, the bodies before motion, the perceptions of the control steps.
struct MidRun {
  SimulationSpec spec{paper_settings(MixedCriticalityCohesion{})};
  SimulationState state{spec};
  std::vector<BodyState> bodies_before_motion;  ///< at the start of the captured tick
  std::vector<Perception> perceptions;          ///< of the captured tick (without received payloads)

  MidRun() {
    while (state.now < Tick(kMidRunSeconds * kTicksPerSecond)) step(spec, state);
    bodies_before_motion = state.bodies;
    step(spec, state);
    for (std::size_t i = 0; i < state.bodies.size(); ++i)
      perceptions.push_back({.now = state.now, .pose = state.bodies[i].pose, .ranges = state.ranges[i],
                             .received = nullptr, .criticality = state.macs[i].criticality()});
  }
  [[nodiscard]] std::int64_t robots() const { return static_cast<std::int64_t>(state.bodies.size()); }
};

void BM_MacActAll(benchmark::State& bench) {
  MidRun run;
  Tick t = run.state.now;
  for (auto _ : bench) {
    ++t;
    for (std::size_t i = 0; i < run.state.macs.size(); ++i) run.state.outgoing[i] = run.state.macs[i].act(t);
    benchmark::DoNotOptimize(run.state.outgoing.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_MacActAll);

void BM_AdvanceBodies(benchmark::State& bench) {
  MidRun run;
  const PiPuckSpec& robot = run.spec.settings.robot;
  std::vector<BodyState> bodies = run.bodies_before_motion;
  for (auto _ : bench) {
    bodies = run.bodies_before_motion;  // copying ten bodies is a few ns of the ~1 us
    advance_bodies(robot, run.spec.scene, bodies, run.state.wheels);
    benchmark::DoNotOptimize(bodies.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_AdvanceBodies);

void BM_MediumDeliver(benchmark::State& bench) {
  MidRun run;
  SimulationState& s = run.state;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) s.positions[i] = s.bodies[i].pose.position;
  for (auto _ : bench) {
    s.medium.deliver(s.now, s.outgoing, s.positions, s.received);
    benchmark::DoNotOptimize(s.received.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_MediumDeliver);

void BM_ReadAllRangefinders(benchmark::State& bench) {
  MidRun run;
  for (auto _ : bench) {
    read_all_rangefinders(run.spec.settings.robot, run.spec.scene, run.state.bodies, run.state.ranges);
    benchmark::DoNotOptimize(run.state.ranges.data());
  }
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
BENCHMARK(BM_ReadAllRangefinders);

void BM_ControllerStepAll(benchmark::State& bench) {
  MidRun run;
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
BENCHMARK(BM_ControllerStepAll);

void BM_Step(benchmark::State& bench) {
  MidRun run;
  for (auto _ : bench) step(run.spec, run.state);
  benchmark::DoNotOptimize(run.state.now);
  bench.SetItemsProcessed(bench.iterations() * run.robots());
}
// 300 simulated seconds, from 300 s to 600 s: a fixed stretch of the run rather than however far
// the library's timer would let the swarm go (the robots' work changes as the map fills).
BENCHMARK(BM_Step)->Iterations(30000);

}  // namespace
}  // namespace mcswarm
