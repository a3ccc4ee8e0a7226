#include "mcswarm/experiment/map_snapshots.hpp"

#include <fmt/format.h>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/run.hpp"
#include "mcswarm/sim/map_picture.hpp"
#include "mcswarm/sim/simulation.hpp"
#include "mcswarm/world/svg.hpp"

namespace mcswarm {

Arena write_map_snapshots(const ExperimentConfig& config, const std::filesystem::path& dir,
                          const MapSnapshotSettings& settings) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) fail("cannot create directory '{}': {}", dir.string(), error.message());
  SimulationSettings run = config;
  run.link = LinkModel{PerfectLink{}};
  run.duration = settings.at;
  Arena arena;
  for (const CohesionPolicy& policy : settings.policies) {
    run.cohesion = policy;
    Simulation simulation(run);
    if (settings.robot >= simulation.spec().robot_count()) fail("map snapshot: there is no robot {}", settings.robot);
    simulation.run();
    const std::string name = cohesion_policy_name(policy);
    const ExplorationMap& map = *simulation.state().controller->map(NodeId(static_cast<NodeId::rep_type>(settings.robot)));
    write_map_csv(dir / fmt::format("map_{}.csv", name), map);
    const std::string title = fmt::format("{} cohesion, perfect network, node{} after {} s", name, settings.robot,
                                          simulation.now().seconds());
    write_svg_file(dir / fmt::format("map_{}.svg", name),
                   map_svg(simulation.spec().arena, map, simulation.state().bodies, settings.robot, title));
    arena = simulation.spec().arena;
  }
  return arena;
}

}  // namespace mcswarm
