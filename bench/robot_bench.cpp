// Micro-benchmarks of the robot module's per-tick work: advance_bodies for 10 robots, rangefinder
// reads, and StaticScene ray casts, in a hand-built arena like the generated ones (walls at +-3,
// three boxes and three cylinders). The figure that matters for the whole-run budget is
// BM_TickOpenSpace: one physics tick plus one rangefinder read per robot, per robot.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"

namespace mcswarm {
namespace {

constexpr std::size_t kRobots = 10;

Arena bench_arena() {
  Arena arena;
  arena.walls = {Box{"wall-n", {0, 3}, {6, 0.01}, 0}, Box{"wall-s", {0, -3}, {6, 0.01}, 0},
                 Box{"wall-e", {3, 0}, {0.01, 6}, 0}, Box{"wall-w", {-3, 0}, {0.01, 6}, 0}};
  arena.obstacles = {Box{"box-l-0", {-1.6, -0.7}, {0.4, 0.4}, 256}, Box{"box-s-0", {1.3, 1.5}, {0.2, 0.2}, 40},
                     Box{"box-s-1", {0.2, -1.8}, {0.2, 0.2}, 0},     Cylinder{"cyl-l-0", {1.7, -1.1}, 0.2},
                     Cylinder{"cyl-s-0", {-2.0, 1.9}, 0.1},         Cylinder{"cyl-s-1", {-0.3, 1.2}, 0.1}};
  return arena;
}

/// Ten robots in open space, each circling (wheels 0.08 / 0.1 m/s: radius 0.25 m) on its own patch
/// of floor, clear of the obstacles and of each other, however long the benchmark runs.
struct OpenSpace {
  std::vector<BodyState> bodies;
  std::vector<WheelCommand> commands;
  OpenSpace() {
    for (std::size_t i = 0; i < kRobots; ++i) {
      const double x = -1.2 + 0.6 * static_cast<double>(i % 5);
      const double y = i < 5 ? -0.3 : 0.5;
      bodies.push_back(BodyState{Pose{{x, y}, 0.0}, {}, 0.0});
      commands.push_back({0.08, 0.1});
    }
  }
};

/// Ten robots pressed against the north and south walls, driving into them.
struct AgainstWalls {
  std::vector<BodyState> bodies;
  std::vector<WheelCommand> commands;
  AgainstWalls() {
    for (std::size_t i = 0; i < kRobots; ++i) {
      const bool north = i < 5;
      const double x = -1.0 + 0.4 * static_cast<double>(i % 5);
      const double y = north ? 2.995 - 0.0362 : -2.995 + 0.0362;
      bodies.push_back(BodyState{Pose{{x, y}, north ? std::numbers::pi / 2 : -std::numbers::pi / 2}, {}, 0.0});
      commands.push_back({0.1, 0.1});
    }
  }
};

void BM_AdvanceBodiesOpenSpace(benchmark::State& state) {
  const PiPuckSpec spec;
  const StaticScene scene(bench_arena());
  OpenSpace swarm;
  for (auto _ : state) {
    advance_bodies(spec, scene, swarm.bodies, swarm.commands);
    benchmark::DoNotOptimize(swarm.bodies.data());
  }
  state.SetItemsProcessed(state.iterations() * kRobots);  // items = robot ticks
}
BENCHMARK(BM_AdvanceBodiesOpenSpace);

void BM_AdvanceBodiesAgainstWalls(benchmark::State& state) {
  const PiPuckSpec spec;
  const StaticScene scene(bench_arena());
  AgainstWalls swarm;
  for (auto _ : state) {
    advance_bodies(spec, scene, swarm.bodies, swarm.commands);
    benchmark::DoNotOptimize(swarm.bodies.data());
  }
  state.SetItemsProcessed(state.iterations() * kRobots);
}
BENCHMARK(BM_AdvanceBodiesAgainstWalls);

template <class Swarm>
void read_all(benchmark::State& state) {
  const PiPuckSpec spec;
  const StaticScene scene(bench_arena());
  const Swarm swarm;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kRobots; ++i) benchmark::DoNotOptimize(read_rangefinders(spec, scene, swarm.bodies, i));
  }
  state.SetItemsProcessed(state.iterations() * kRobots);  // items = reads
}
void BM_ReadRangefindersOpenSpace(benchmark::State& state) { read_all<OpenSpace>(state); }
void BM_ReadRangefindersNearWall(benchmark::State& state) { read_all<AgainstWalls>(state); }
BENCHMARK(BM_ReadRangefindersOpenSpace);
BENCHMARK(BM_ReadRangefindersNearWall);

/// The per-tick robot work of a run in open space: one physics tick, then every robot's read.
void BM_TickOpenSpace(benchmark::State& state) {
  const PiPuckSpec spec;
  const StaticScene scene(bench_arena());
  OpenSpace swarm;
  for (auto _ : state) {
    advance_bodies(spec, scene, swarm.bodies, swarm.commands);
    for (std::size_t i = 0; i < kRobots; ++i) benchmark::DoNotOptimize(read_rangefinders(spec, scene, swarm.bodies, i));
  }
  state.SetItemsProcessed(state.iterations() * kRobots);  // items = robot ticks
}
BENCHMARK(BM_TickOpenSpace);

void cast_rays(benchmark::State& state, double range) {
  const StaticScene scene(bench_arena());
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 0));
  constexpr std::size_t kRays = 1024;
  std::vector<std::pair<Vec2, Vec2>> rays;
  for (std::size_t i = 0; i < kRays; ++i)
    rays.emplace_back(Vec2{random.uniform(-2.9, 2.9), random.uniform(-2.9, 2.9)},
                      unit_vector(random.uniform(-std::numbers::pi, std::numbers::pi)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& [origin, direction] = rays[i++ % kRays];
    benchmark::DoNotOptimize(scene.cast_ray(origin, direction, range));
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_CastRayRangefinderLength(benchmark::State& state) { cast_rays(state, 0.1); }
void BM_CastRayAcrossTheArena(benchmark::State& state) { cast_rays(state, 8.0); }
BENCHMARK(BM_CastRayRangefinderLength);
BENCHMARK(BM_CastRayAcrossTheArena);

}  // namespace
}  // namespace mcswarm
