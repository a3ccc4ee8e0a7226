// The simulation settings the benchmarks share (run_bench.cpp, swarm_bench.cpp): the paper's
// configuration, for the paper's swarm or for a larger one at the paper's density.
#pragma once

#include "mcswarm/sim/simulation_settings.hpp"

namespace mcswarm {

/// The paper's configuration (the defaults of simulation_settings.hpp: 1200 s, the Pi-Puck, the
/// mixed-criticality MAC with its default buffers and one slot per robot, the paper's explorer) at
/// seed 1, with `cohesion` and `link`, and `robots` robots in the paper's arena scaled to them at
/// the paper's density (scaled_for_swarm, as configs/swarm-1000.toml). At the paper's 10 robots
/// the arena is exactly the paper's, so paper_swarm_settings(10, cohesion) is the paper's run.
[[nodiscard]] inline SimulationSettings paper_swarm_settings(
    int robots, const CohesionPolicy& cohesion, const LinkModel& link = PaperLinkModel::with_k(0.25)) {
  SimulationSettings settings;
  settings.seed = 1;
  settings.arena = scaled_for_swarm(ArenaGeneratorSettings{}, robots);
  settings.link = link;
  settings.cohesion = cohesion;
  return settings;
}

}  // namespace mcswarm
