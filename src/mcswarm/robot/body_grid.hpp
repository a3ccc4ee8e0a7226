// Pairs of nearby robot bodies, found on a uniform grid kept sorted from tick to tick.
//
// Both robot-robot queries of a tick ask for the pairs of bodies whose centres are close: the
// physics broadphase (which bodies may touch during the tick) and the rangefinders (which bodies a
// ray could hit). Testing every pair costs n (n - 1) / 2 per query. A sweep along one axis costs,
// per body, the bodies in a strip across the whole swarm (for 1000 robots at the paper's density,
// dozens of them), so its cost per robot grows with the swarm's width. `BodyGrid` puts every body in
// a square cell of side `limit` (slightly more, so that rounding never separates two bodies within
// the limit by more than one cell) and keeps the body indices sorted by cell, row by row (y, then x).
// Two bodies within the limit lie in the same or in neighbouring cells, so each body looks only at
// the bodies after it in its own cell and the next cell of its row, and at the three cells above it
// in the next row: a few contiguous stretches of the sorted order, found with pointers that only
// move forward. The cost per body does not depend on the swarm's size. The order is repaired by
// insertion sort, which costs about one comparison per body when few bodies have changed cells
// since the last query, as between ticks. Up to 16 bodies (the paper's swarm), asking about every
// pair is cheaper, and the grid is not used.
//
// The grid proposes a superset of the pairs within the limit and the caller's own exact test
// decides. The pairs come out sorted by (first, second), first < second, whatever the grid's
// order, so everything computed from them is independent of it (and the same as testing all pairs).
#pragma once

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/robot/motion.hpp"

namespace mcswarm {

/// Two bodies by index, first < second.
struct BodyPair {
  std::uint32_t first = 0;
  std::uint32_t second = 0;
  friend constexpr auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

class BodyGrid {
 public:
  /// Up to this many bodies, every pair is asked about (the paper's swarm of 10: 45 pairs); the
  /// callers' own small-swarm paths (one word of bits per body) use the same bound.
  static constexpr std::size_t kAllPairsUpTo = 16;
  /// Fills `pairs` with the pairs (i < j) of `bodies` for which `accept(i, j)` holds, sorted, asking
  /// only about pairs in the same or neighbouring cells of side `limit` (> 0); `accept` must reject
  /// every pair whose centres are farther apart than `limit`. Positions must be finite. Allocates
  /// only when `pairs` or the grid's order reach a new size.
  template <class Accept>
  void find_pairs(std::span<const BodyState> bodies, double limit, Accept&& accept, std::vector<BodyPair>& pairs) {
    pairs.clear();
    if (bodies.size() <= kAllPairsUpTo) {
      // A few bodies: asking about every pair costs less than keeping them sorted by cell.
      for (std::uint32_t i = 0; i < bodies.size(); ++i)
        for (std::uint32_t j = i + 1; j < bodies.size(); ++j)
          if (accept(std::size_t{i}, std::size_t{j})) pairs.push_back({i, j});
      return;
    }
    sort_into_cells(bodies, limit);
    const auto consider = [&](std::size_t a, std::size_t b) {
      const std::uint32_t i = std::min(order_[a], order_[b]);
      const std::uint32_t j = std::max(order_[a], order_[b]);
      if (accept(std::size_t{i}, std::size_t{j})) pairs.push_back({i, j});
    };
    const std::size_t count = order_.size();
    std::size_t row_above = 0;  // the first entry at or after (y + 1, x - 1) of the current cell
    for (std::size_t a = 0; a < count; ++a) {
      const Cell cell = cells_[a];
      for (std::size_t b = a + 1; b < count && cells_[b].y == cell.y && cells_[b].x <= cell.x + 1; ++b) consider(a, b);
      const Cell first_above{cell.y + 1, cell.x - 1};
      while (row_above < count && cells_[row_above] < first_above) ++row_above;
      for (std::size_t b = row_above; b < count && cells_[b].y == cell.y + 1 && cells_[b].x <= cell.x + 1; ++b)
        consider(a, b);
    }
    std::sort(pairs.begin(), pairs.end());
  }

 private:
  /// Cells are a little wider than the limit: x / side then differs by less than 1 - 1e-9 for two
  /// bodies within the limit, far more than the rounding of the divisions (about 1e-13 here).
  static constexpr double kRelativeSlack = 1e-9;

  struct Cell {
    std::int64_t y = 0;  ///< row first: the order is row by row
    std::int64_t x = 0;
    friend constexpr auto operator<=>(const Cell&, const Cell&) = default;
  };

  /// floor(value) as an integer, without a library call (value is a cell coordinate: small).
  static std::int64_t floor_to_integer(double value) {
    const auto truncated = static_cast<std::int64_t>(value);
    return static_cast<double>(truncated) > value ? truncated - 1 : truncated;
  }

  /// Brings order_ (body indices) and cells_ (their cells, in that order) up to date for `bodies`.
  void sort_into_cells(std::span<const BodyState> bodies, double limit) {
    MCSWARM_ASSERT(limit > 0.0, "the grid's cells need a positive side");
    const double side = limit * (1.0 + kRelativeSlack);
    const double per_metre = 1.0 / side;  // a product is within 2 ulp of the quotient: far inside the slack
    const auto cell_of = [&](std::uint32_t index) {
      const Vec2 p = bodies[index].pose.position;
      MCSWARM_ASSERT(std::isfinite(p.x) && std::isfinite(p.y), "a body position is not finite");
      return Cell{floor_to_integer(p.y * per_metre), floor_to_integer(p.x * per_metre)};
    };
    if (order_.size() != bodies.size() || side != side_) {
      // A new swarm or a new cell size: sort from scratch.
      side_ = side;
      order_.resize(bodies.size());
      std::iota(order_.begin(), order_.end(), std::uint32_t{0});
      cells_.resize(bodies.size());
      for (std::size_t a = 0; a < order_.size(); ++a) cells_[a] = cell_of(order_[a]);
      std::vector<std::uint32_t> by_cell(order_.size());
      std::iota(by_cell.begin(), by_cell.end(), std::uint32_t{0});
      std::sort(by_cell.begin(), by_cell.end(), [&](std::uint32_t a, std::uint32_t b) { return cells_[a] < cells_[b]; });
      std::vector<Cell> sorted_cells(order_.size());
      for (std::size_t a = 0; a < by_cell.size(); ++a) sorted_cells[a] = cells_[by_cell[a]];
      order_ = std::move(by_cell);
      cells_ = std::move(sorted_cells);
      return;
    }
    for (std::size_t a = 0; a < order_.size(); ++a) {
      const std::uint32_t index = order_[a];
      const Cell cell = cell_of(index);
      std::size_t b = a;
      for (; b > 0 && cell < cells_[b - 1]; --b) {
        cells_[b] = cells_[b - 1];
        order_[b] = order_[b - 1];
      }
      cells_[b] = cell;
      order_[b] = index;
    }
  }

  double side_ = 0.0;                 ///< the cell side of the last query, m
  std::vector<std::uint32_t> order_;  ///< body indices by cell, row by row (as of the last query)
  std::vector<Cell> cells_;           ///< their cells, in that order
};

}  // namespace mcswarm
