// Pictures of an arena: walls, obstacles, robot starts and the exploration grid, as SVG.
//
// `draw_arena` paints an Arena onto any SvgCanvas, so that later pictures (coverage maps,
// trajectories) can draw the arena underneath their own layers; `arena_svg` makes the stand-alone
// picture that `mcswarm arena --svg` writes. The grid shows the explorer's map cells (reference
// behaviour section 4.2): cells are 0.1 m wide and centred on multiples of 0.1 m, so the grid
// lines sit on odd multiples of 0.05 m and the outermost cells straddle the walls.
#pragma once

#include <string>

#include "mcswarm/world/arena.hpp"
#include "mcswarm/world/svg.hpp"

namespace mcswarm {

struct ArenaDrawOptions {
  bool grid = true;             ///< draw the map cell boundaries
  double cell_size = 0.1;       ///< map cell side, m (cells centred on multiples of it)
  double robot_radius = 0.0362; ///< m; the Pi-Puck body (PiPuckSpec::body_radius, a module above world)
  bool robot_ids = true;        ///< label robot starts with their id ("node0")
  bool obstacle_ids = false;    ///< label obstacles with their id (always in the tooltip)
};

/// Draws the arena in layers, each an SVG group: grid, walls, obstacles (boxes turned by their
/// yaw, cylinders), robot starts (a body circle, a heading line from the centre, the id).
void draw_arena(SvgCanvas& canvas, const Arena& arena, const ArenaDrawOptions& options = {});

/// A complete picture of the arena with the title "arena seed N" and a legend.
[[nodiscard]] std::string arena_svg(const Arena& arena, const ArenaDrawOptions& options = {});

}  // namespace mcswarm
