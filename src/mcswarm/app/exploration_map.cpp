#include "mcswarm/app/exploration_map.hpp"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <climits>
#include <cmath>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {
namespace {

constexpr std::uint64_t kColumnBits = (std::uint64_t{1} << kGridSize) - 1;  // rows 0..60

constexpr std::uint64_t row_bit(int cy) { return std::uint64_t{1} << cy; }

/// |cy - row| for the set bit of `column` nearest to row cy; `column` must not be empty.
int nearest_row_distance(std::uint64_t column, int cy) {
  int best = INT_MAX;
  if (const std::uint64_t at_or_above = column >> cy; at_or_above != 0) best = std::countr_zero(at_or_above);
  if (const std::uint64_t at_or_below = column & ((row_bit(cy) << 1) - 1); at_or_below != 0)
    best = std::min(best, cy - (63 - std::countl_zero(at_or_below)));
  return best;
}

}  // namespace

ExplorationMap::ExplorationMap() {
  cells_.fill(CellStatus::kUnknown);
  changes_.reserve(kChangeLogReserve);
}

void ExplorationMap::set(CellIndex cell, CellStatus value) {
  MCSWARM_ASSERT(cell.valid(), "map update outside the 61 x 61 grid");
  MCSWARM_ASSERT(is_known(value), "the map is only ever set Free or Occupied");
  if (value == CellStatus::kFree) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const CellIndex neighbour{cell.cx + dx, cell.cy + dy};
        if ((dx != 0 || dy != 0) && neighbour.valid() && cells_[neighbour.linear()] == CellStatus::kUnknown)
          store(neighbour, CellStatus::kFrontier);
      }
    }
  }
  store(cell, value);
}

bool ExplorationMap::merge(CellIndex cell, CellStatus value) {
  if (is_known(status(cell))) return false;
  set(cell, value);
  return true;
}

void ExplorationMap::store(CellIndex cell, CellStatus value) {
  CellStatus& slot = cells_[cell.linear()];
  const CellStatus before = slot;
  if (before == value) return;
  known_count_ += static_cast<int>(is_known(value)) - static_cast<int>(is_known(before));
  const std::uint64_t bit = row_bit(cell.cy);
  if (before == CellStatus::kFrontier) {
    frontier_columns_[static_cast<std::size_t>(cell.cx)] &= ~bit;
    --frontier_count_;
  }
  if (value == CellStatus::kFrontier) {
    frontier_columns_[static_cast<std::size_t>(cell.cx)] |= bit;
    ++frontier_count_;
  }
  if (before == CellStatus::kOccupied) occupied_columns_[static_cast<std::size_t>(cell.cx)] &= ~bit;
  if (value == CellStatus::kOccupied) occupied_columns_[static_cast<std::size_t>(cell.cx)] |= bit;
  slot = value;
  changes_.push_back({cell, before, value});
}

double ExplorationMap::frontier_distance(CellIndex cell) const {
  MCSWARM_ASSERT(cell.valid(), "frontier distance from outside the grid");
  if (frontier_count_ == 0) return DBL_MAX;
  // Columns in order of their distance k from the query column. A column k away cannot hold a
  // frontier nearer than k, so the scan stops as soon as k reaches the best distance found.
  int best = INT_MAX;
  for (int k = 0; k < best && k < kGridSize; ++k) {
    for (const int x : {cell.cx - k, cell.cx + k}) {
      if (x < 0 || x >= kGridSize) continue;
      const std::uint64_t column = frontier_columns_[static_cast<std::size_t>(x)];
      if (column != 0) best = std::min(best, std::max(k, nearest_row_distance(column, cell.cy)));
      if (k == 0) break;  // cx - 0 and cx + 0 are the same column
    }
  }
  return static_cast<double>(best);
}

std::array<double, kCandidateCount> ExplorationMap::frontier_distances_around(CellIndex centre) const {
  MCSWARM_ASSERT(centre.valid(), "frontier distances around a cell outside the grid");
  std::array<double, kCandidateCount> result;
  result.fill(DBL_MAX);
  if (frontier_count_ == 0) return result;
  // As frontier_distance, for the three candidate columns and rows at once: each column scanned
  // gives the nearest frontier row for each candidate row (three bit scans), and the scan stops
  // once a column k away from the centre (k - 1 from the nearest candidate column) cannot improve
  // the worst of the nine.
  std::array<int, kCandidateCount> best;
  best.fill(INT_MAX);
  int worst = INT_MAX;
  for (int k = 0; k - 1 < worst && k < kGridSize; ++k) {
    for (const int x : {centre.cx - k, centre.cx + k}) {
      if (x >= 0 && x < kGridSize) {
        if (const std::uint64_t column = frontier_columns_[static_cast<std::size_t>(x)]; column != 0) {
          std::array<int, 3> row_distance{};
          for (int j = 0; j < 3; ++j) {
            const int row = centre.cy + j - 1;
            row_distance[static_cast<std::size_t>(j)] =
                row >= 0 && row < kGridSize ? nearest_row_distance(column, row) : INT_MAX;
          }
          worst = 0;
          for (std::size_t c = 0; c < kCandidateCount; ++c) {
            const CellIndex candidate = candidate_cell(centre, c);
            if (!candidate.valid()) continue;
            const int dx = x > candidate.cx ? x - candidate.cx : candidate.cx - x;
            best[c] = std::min(best[c], std::max(dx, row_distance[c % 3]));
            worst = std::max(worst, best[c]);
          }
        }
      }
      if (k == 0) break;  // cx - 0 and cx + 0 are the same column
    }
  }
  for (std::size_t c = 0; c < kCandidateCount; ++c)
    if (candidate_cell(centre, c).valid()) result[c] = static_cast<double>(best[c]);
  return result;
}

double ExplorationMap::frontier_path_distance(CellIndex cell) const {
  MCSWARM_ASSERT(cell.valid(), "frontier path distance from outside the grid");
  if (frontier_count_ == 0) return DBL_MAX;
  // Breadth-first search, one level at a time: the wave (cells first reached at this distance) is
  // a set of column masks, grown by one 8-neighbour step with shifts and ORs and then cut down to
  // cells that are neither Occupied nor reached before. Only the columns the wave spans are touched.
  ColumnMasks wave{};
  ColumnMasks reached{};
  wave[static_cast<std::size_t>(cell.cx)] = row_bit(cell.cy);
  reached = wave;
  int lo = cell.cx;
  int hi = cell.cx;
  for (int distance = 0;; ++distance) {
    for (int x = lo; x <= hi; ++x) {
      const auto col = static_cast<std::size_t>(x);
      if ((wave[col] & frontier_columns_[col]) != 0) return static_cast<double>(distance);
    }
    ColumnMasks next{};
    int next_lo = kGridSize;
    int next_hi = -1;
    for (int x = std::max(lo - 1, 0); x <= std::min(hi + 1, kGridSize - 1); ++x) {
      const auto col = static_cast<std::size_t>(x);
      std::uint64_t rows = wave[col];
      if (x > 0) rows |= wave[col - 1];
      if (x < kGridSize - 1) rows |= wave[col + 1];
      rows = (rows | (rows << 1) | (rows >> 1)) & kColumnBits & ~occupied_columns_[col] & ~reached[col];
      if (rows == 0) continue;
      next[col] = rows;
      reached[col] |= rows;
      next_lo = std::min(next_lo, x);
      next_hi = std::max(next_hi, x);
    }
    if (next_hi < 0) return DBL_MAX;
    wave = next;
    lo = next_lo;
    hi = next_hi;
  }
}

}  // namespace mcswarm
