// The runs behind the paper's Figure 1: one robot's map after 95 s with constant cohesion and with
// none, "under perfect network conditions" (every frame arrives), on the config's arena.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

struct MapSnapshotSettings {
  Ticks at = seconds_to_ticks(95);  ///< when the maps are taken
  std::size_t robot = 0;            ///< whose map
  std::vector<CohesionPolicy> policies{ConstantCohesion{}, NoCohesion{}};
};

/// Runs `config` (its seed and settings, but a perfect link) once per policy up to `at`, and writes
/// `dir`/map_<policy>.csv (cx,cy,status) and `dir`/map_<policy>.svg. Returns the arena they ran on.
Arena write_map_snapshots(const ExperimentConfig& config, const std::filesystem::path& dir,
                          const MapSnapshotSettings& settings = {});

}  // namespace mcswarm
