// What each map cell really is, for metrics that check the robots' maps against the arena.
//
// The reference's coverage metric never looks at the truth (it counts known cells, false marks
// included). mcswarm adds two honest metrics that do: the union coverage of the truly free cells,
// and the number of false Occupied marks. Both need, per cell of the arena's map grid (61 x 61 for
// the paper's arena), whether its 0.1 m square overlaps a wall or an obstacle. That is computed
// once per run, exactly (separating axes for boxes, the closest point for cylinders), shape by
// shape over the cells near its bounding rectangle, never per tick.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

class GroundTruth {
 public:
  /// Over the arena's grid, MapGrid::for_half_extent(arena.half_extent) (fails as that does).
  explicit GroundTruth(const Arena& arena);

  [[nodiscard]] MapGrid grid() const { return grid_; }
  /// The cell's square overlaps a wall or an obstacle (touching counts); the cell must be on the grid.
  [[nodiscard]] bool blocked(CellIndex cell) const { return blocked_[grid_.linear(cell)]; }
  /// Cells whose square overlaps nothing: what a perfect explorer could mark Free.
  [[nodiscard]] std::size_t free_cell_count() const { return free_cells_; }

 private:
  MapGrid grid_;
  std::vector<std::uint8_t> blocked_;  ///< at grid_.linear(cell): 1 blocked, 0 free (bytes: read per map change)
  std::size_t free_cells_ = 0;
};

}  // namespace mcswarm
