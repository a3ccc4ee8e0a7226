// What each map cell really is, for metrics that check the robots' maps against the arena.
//
// The reference's coverage metric never looks at the truth (it counts known cells, false marks
// included). mcswarm adds two honest metrics that do: the union coverage of the truly free cells,
// and the number of false Occupied marks. Both need, per cell of the 61 x 61 grid, whether its
// 0.1 m square overlaps a wall or an obstacle. That is computed once per run, exactly (separating
// axes for boxes, the closest point for cylinders), never per tick.
#pragma once

#include <bitset>
#include <cstddef>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

class GroundTruth {
 public:
  explicit GroundTruth(const Arena& arena);

  /// The cell's square overlaps a wall or an obstacle (touching counts).
  [[nodiscard]] bool blocked(CellIndex cell) const { return blocked_[cell.linear()]; }
  /// Cells whose square overlaps nothing: what a perfect explorer could mark Free.
  [[nodiscard]] std::size_t free_cell_count() const { return kCellCount - blocked_.count(); }

 private:
  std::bitset<kCellCount> blocked_;
};

}  // namespace mcswarm
