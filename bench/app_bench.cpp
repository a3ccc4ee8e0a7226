// Benchmarks of the explorer (app module): one target decision, one control step while driving and
// while dwelling (a decision every tick), and the nearest-frontier distance.
//
// The setting is a typical mid-run state: a robot that has explored about half of its map, with
// the nine other robots of the paper's swarm known. A whole run is 120000 ticks x 10 robots = 1.2
// million control steps, so a step must stay well under 100 ns for the 0.1 s budget of a run.
//
// BM_FrontierDistanceListScan is the alternative the map does not use (a scan of a compact list of
// frontier cells), kept here to show why the map uses per-column bit masks instead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cfloat>
#include <vector>

#include "mcswarm/app/explorer_controller.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr std::uint64_t kSeed = 2023;

/// A map whose western half (cx <= 30) has been seen: Free, with one cell in ten Occupied.
ExplorationMap half_explored_map() {
  RandomStream rng(kSeed, StreamKind::kController, 0);
  ExplorationMap map;
  for (int cx = 0; cx <= 30; ++cx)
    for (int cy = 0; cy < kPaperGrid.size(); ++cy) map.set({cx, cy}, rng.bernoulli(0.1) ? CellStatus::kOccupied : CellStatus::kFree);
  return map;
}

KnownRobots nine_others() {
  RandomStream rng(kSeed, StreamKind::kController, 1);
  KnownRobots robots;
  for (std::uint16_t id = 1; id <= 9; ++id) {
    const CellIndex target{static_cast<int>(15 + rng.below(30)), static_cast<int>(15 + rng.below(30))};
    robots.update({NodeId(id), target, target});
  }
  return robots;
}

/// Query cells spread over the grid.
std::vector<CellIndex> query_cells(std::size_t count) {
  RandomStream rng(kSeed, StreamKind::kController, 2);
  std::vector<CellIndex> cells(count);
  for (auto& c : cells) c = {static_cast<int>(1 + rng.below(static_cast<std::uint64_t>(kPaperGrid.size()) - 2)), static_cast<int>(1 + rng.below(static_cast<std::uint64_t>(kPaperGrid.size()) - 2))};
  return cells;
}

void BM_ChooseTarget(benchmark::State& state) {
  const ExplorationMap map = half_explored_map();
  const KnownRobots others = nine_others();
  const CellSet bad;
  ExplorerSettings settings;
  if (state.range(0) == 1) settings.frontier_distance = FrontierDistance::kPath;
  const std::optional<double> cohesion = 8.0;
  const auto goals = query_cells(256);
  std::size_t i = 0;
  for (auto _ : state) {
    const CellIndex goal = goals[i++ % goals.size()];
    const TargetChoice choice = choose_target(
        {map, goal, {goal.cx - 1, goal.cy}, bad, others, {kPaperGrid.cell_centre(goal), 0.3}, 0, cohesion, settings});
    benchmark::DoNotOptimize(choice);
  }
  state.SetLabel(state.range(0) == 1 ? "path frontier distance (paper option)" : "Chebyshev frontier distance (reference)");
}
BENCHMARK(BM_ChooseTarget)->Arg(0)->Arg(1);

void BM_FrontierDistance(benchmark::State& state) {
  const ExplorationMap map = half_explored_map();
  const auto cells = query_cells(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(map.frontier_distance(cells[i++ % cells.size()]));
}
BENCHMARK(BM_FrontierDistance);

void BM_FrontierDistanceListScan(benchmark::State& state) {
  const ExplorationMap map = half_explored_map();
  std::vector<CellIndex> frontiers;
  for (int cx = 0; cx < kPaperGrid.size(); ++cx)
    for (int cy = 0; cy < kPaperGrid.size(); ++cy)
      if (map.is_frontier({cx, cy})) frontiers.push_back({cx, cy});
  const auto cells = query_cells(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    const CellIndex from = cells[i++ % cells.size()];
    int best = INT32_MAX;
    for (const CellIndex f : frontiers) best = std::min(best, chebyshev_distance(from, f));
    benchmark::DoNotOptimize(best);
  }
  state.SetLabel(std::to_string(frontiers.size()) + " frontiers");
}
BENCHMARK(BM_FrontierDistanceListScan);

void BM_FrontierPathDistance(benchmark::State& state) {
  const ExplorationMap map = half_explored_map();
  const auto cells = query_cells(1024);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(map.frontier_path_distance(cells[i++ % cells.size()]));
}
BENCHMARK(BM_FrontierPathDistance);

/// A controller after 2000 ticks of exploring on its own (teleported onto its goal every tick, so
/// it decides every tick) that has heard from nine others.
ExplorerController explored_controller() {
  ExplorerController robot(NodeId(0), {{0.0, 0.0}, 0.0}, ExplorerSettings{}, MixedCriticalityCohesion{}, PiPuckSpec{});
  const KnownRobots others = nine_others();
  std::vector<ReceivedMessage> news;
  for (const auto& other : others.entries())
    news.push_back({.sender = other.id, .buffer = BufferId(0), .queue_tick = Tick(0),
                    .payload = encode(PositionMessage{other.id, Tick(1000000), other.current, other.target})});
  for (std::int64_t t = 1; t <= 2000; ++t) {
    Perception p;
    p.now = Tick(t);
    p.pose = {kPaperGrid.cell_centre(robot.goal()), 0.0};
    if (static_cast<std::size_t>(t) <= news.size()) p.received = &news[static_cast<std::size_t>(t) - 1];
    robot.step(p);
  }
  return robot;
}

/// Runs `steps` control steps per iteration from a copy of the explored controller; `dwelling`
/// puts the robot on its goal's centre every tick (an arrival and a decision each time), otherwise
/// it is 5 cm short of the goal, turned slightly away from it (steering only).
void run_steps(benchmark::State& state, bool dwelling) {
  constexpr int kSteps = 240;  // below the 250-tick stuck limit, so driving never re-plans
  const ExplorerController explored = explored_controller();
  std::int64_t decisions = 0;
  for (auto _ : state) {
    state.PauseTiming();
    ExplorerController robot = explored;
    const std::uint64_t decisions_before = robot.counters().decisions;
    state.ResumeTiming();
    Perception p;
    const Vec2 driving_position = kPaperGrid.cell_centre(robot.goal()) - Vec2{0.05, 0.0};
    for (int i = 0; i < kSteps; ++i) {
      p.now = Tick(3000 + i);
      p.pose = dwelling ? Pose{kPaperGrid.cell_centre(robot.goal()), 0.2} : Pose{driving_position, 0.2};
      p.criticality = i % 50 == 0 ? Criticality::kHi : Criticality::kLo;
      benchmark::DoNotOptimize(robot.step(p));
    }
    decisions += static_cast<std::int64_t>(robot.counters().decisions - decisions_before);
  }
  state.SetItemsProcessed(state.iterations() * kSteps);
  state.counters["decisions_per_step"] =
      static_cast<double>(decisions) / static_cast<double>(state.iterations() * kSteps);
}

void BM_ControllerStepDriving(benchmark::State& state) { run_steps(state, false); }
BENCHMARK(BM_ControllerStepDriving);

void BM_ControllerStepDwelling(benchmark::State& state) { run_steps(state, true); }
BENCHMARK(BM_ControllerStepDwelling);

}  // namespace
}  // namespace mcswarm
