// Pictures and dumps of one robot's exploration map, for snapshots and the paper's Figure 1.
//
// The map is drawn cell by cell in the paper's colours (Unknown green, Frontier red, Free light
// grey, Occupied black) under the true arena (walls, obstacles, the robots where they are now), so
// that false Occupied marks and unexplored pockets are visible at a glance. The CSV form
// (`cx,cy,status`) is what tools/plot_results.py reads to draw Figure 1.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

/// The name of a status as the CSV spells it: Unknown, Frontier, Free, Occupied.
std::string_view to_string(CellStatus status);

/// An SVG picture of `map` over `arena`, with the robots at `bodies` (robot `highlight` marked).
std::string map_svg(const Arena& arena, const ExplorationMap& map, std::span<const BodyState> bodies,
                    std::size_t highlight, const std::string& title);

/// Writes the map as CSV with the header `cx,cy,status`, one row per cell in storage order.
void write_map_csv(const std::filesystem::path& path, const ExplorationMap& map);

}  // namespace mcswarm
