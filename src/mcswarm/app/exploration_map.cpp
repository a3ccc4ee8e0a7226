#include "mcswarm/app/exploration_map.hpp"

#include <algorithm>
#include <bit>
#include <cfloat>
#include <climits>
#include <cmath>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

constexpr std::uint64_t row_bit(int y) { return std::uint64_t{1} << y; }

/// |y - row| for the set bit of `word` nearest to bit y; `word` must not be empty.
int nearest_row_distance(std::uint64_t word, int y) {
  int best = INT_MAX;
  if (const std::uint64_t at_or_above = word >> y; at_or_above != 0) best = std::countr_zero(at_or_above);
  if (const std::uint64_t at_or_below = word & ((row_bit(y) << 1) - 1); at_or_below != 0)
    best = std::min(best, y - (63 - std::countl_zero(at_or_below)));
  return best;
}

/// Words per grid column of the largest grid.
constexpr int kMaxColumnWords = (2 * MapGrid::kMaxOffset + 1 + ExplorationMap::kTileSide - 1) / ExplorationMap::kTileSide;

}  // namespace

MapGrid MapGrid::for_half_extent(double half_extent) {
  if (!(half_extent > 0.0 && std::isfinite(half_extent)))
    fail("map grid: the arena's half extent must be a positive number of metres (got {})", half_extent);
  const double offset = std::ceil(kCellsPerMetre * half_extent - 1e-9);
  if (offset > kMaxOffset)
    fail("map grid: arena.half_extent = {} m is beyond the {} m the explorer's map reaches", half_extent,
         kMaxOffset / kCellsPerMetre);
  return MapGrid(static_cast<int>(offset));
}

const ExplorationMap::Tile ExplorationMap::kUnknownTile{};

ExplorationMap::ExplorationMap(MapGrid grid)
    : grid_(grid),
      tiles_per_side_((grid.size() + kTileSide - 1) / kTileSide),
      tiles_(static_cast<std::size_t>(tiles_per_side_) * static_cast<std::size_t>(tiles_per_side_), &kUnknownTile),
      column_frontiers_(static_cast<std::size_t>(grid.size()), 0) {
  changes_.reserve(kChangeLogReserve);
  if (is_single_tile()) {  // see single_tile_cells and tile_of
    own_tile(0);
    single_tile_ = owned_[0].get();
  }
}

ExplorationMap::ExplorationMap(const ExplorationMap& other)
    : grid_(other.grid_),
      tiles_per_side_(other.tiles_per_side_),
      tiles_(other.tiles_.size(), &kUnknownTile),
      owned_index_(other.owned_index_),
      column_frontiers_(other.column_frontiers_),
      known_count_(other.known_count_),
      frontier_count_(other.frontier_count_),
      changes_(other.changes_) {
  owned_.reserve(other.owned_.size());
  for (const std::unique_ptr<Tile>& tile : other.owned_) owned_.push_back(std::make_unique<Tile>(*tile));
  for (std::size_t k = 0; k < owned_.size(); ++k) tiles_[owned_index_[k]] = owned_[k].get();
  if (other.single_tile_ != nullptr) single_tile_ = owned_[0].get();
  changes_.reserve(std::max(kChangeLogReserve, other.changes_.capacity()));
}

ExplorationMap& ExplorationMap::operator=(const ExplorationMap& other) {
  if (this != &other) *this = ExplorationMap(other);
  return *this;
}

void ExplorationMap::own_tile(std::size_t index) {
  owned_.push_back(std::make_unique<Tile>());
  owned_index_.push_back(static_cast<std::uint32_t>(index));
  tiles_[index] = owned_.back().get();
}

void ExplorationMap::copy_statuses(std::span<CellStatus> out) const {
  MCSWARM_ASSERT(out.size() == grid_.cell_count(), "one status per cell of the grid");
  for (int cx = 0; cx < grid_.size(); ++cx)
    for (int cy = 0; cy < grid_.size(); ++cy) out[grid_.linear({cx, cy})] = status({cx, cy});
}

std::span<const CellStatus> ExplorationMap::single_tile_cells() const {
  MCSWARM_ASSERT(is_single_tile(), "only a map of one tile has its cells in one place");
  return single_tile_->cells;
}

void ExplorationMap::set(CellIndex cell, CellStatus value) {
  MCSWARM_ASSERT(grid_.contains(cell), "map update outside the grid");
  MCSWARM_ASSERT(is_known(value), "the map is only ever set Free or Occupied");
  if (value == CellStatus::kFree) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const CellIndex neighbour{cell.cx + dx, cell.cy + dy};
        if ((dx != 0 || dy != 0) && grid_.contains(neighbour) && status(neighbour) == CellStatus::kUnknown)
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
  const std::size_t local = local_index(cell);
  const CellStatus before = tile_of(cell).cells[local];
  if (before == value) return;
  Tile& tile = writable_tile_of(cell);
  known_count_ += static_cast<int>(is_known(value)) - static_cast<int>(is_known(before));
  const std::uint64_t bit = row_bit(static_cast<int>(static_cast<unsigned>(cell.cy) & kTileMask));
  const std::size_t column = static_cast<unsigned>(cell.cx) & kTileMask;
  if (before == CellStatus::kFrontier) {
    tile.frontier[column] &= ~bit;
    --frontier_count_;
    --column_frontiers_[static_cast<std::size_t>(cell.cx)];
  }
  if (value == CellStatus::kFrontier) {
    tile.frontier[column] |= bit;
    ++frontier_count_;
    ++column_frontiers_[static_cast<std::size_t>(cell.cx)];
  }
  if (before == CellStatus::kOccupied) tile.occupied[column] &= ~bit;
  if (value == CellStatus::kOccupied) tile.occupied[column] |= bit;
  tile.cells[local] = value;
  changes_.push_back({cell, before, value});
}

int ExplorationMap::nearest_frontier_row(int x, int y, int limit) const {
  const int tile_row = y / kTileSide;
  int best = INT_MAX;
  if (const std::uint64_t word = frontier_word(x, tile_row); word != 0)
    best = nearest_row_distance(word, y % kTileSide);
  // The tiles above and below, nearest first, while their nearest row could still beat both `best`
  // and `limit`; the first one with a frontier has the nearest on its side.
  for (int t = tile_row + 1; t < tiles_per_side_ && t * kTileSide - y < std::min(best, limit); ++t) {
    if (const std::uint64_t word = frontier_word(x, t); word != 0) {
      best = std::min(best, t * kTileSide + std::countr_zero(word) - y);
      break;
    }
  }
  for (int t = tile_row - 1; t >= 0 && y - (t * kTileSide + kTileSide - 1) < std::min(best, limit); --t) {
    if (const std::uint64_t word = frontier_word(x, t); word != 0) {
      best = std::min(best, y - (t * kTileSide + 63 - std::countl_zero(word)));
      break;
    }
  }
  return best;
}

double ExplorationMap::frontier_distance(CellIndex cell) const {
  MCSWARM_ASSERT(grid_.contains(cell), "frontier distance from outside the grid");
  if (frontier_count_ == 0) return DBL_MAX;
  // Columns in order of their distance k from the query column. A column k away cannot hold a
  // frontier nearer than k, so the scan stops as soon as k reaches the best distance found.
  const int size = grid_.size();
  int best = INT_MAX;
  for (int k = 0; k < best && k < size; ++k) {
    for (const int x : {cell.cx - k, cell.cx + k}) {
      if (x < 0 || x >= size) continue;
      if (column_frontiers_[static_cast<std::size_t>(x)] != 0)
        best = std::min(best, std::max(k, nearest_frontier_row(x, cell.cy, best)));
      if (k == 0) break;  // cx - 0 and cx + 0 are the same column
    }
  }
  return static_cast<double>(best);
}

std::array<double, kCandidateCount> ExplorationMap::frontier_distances_around(CellIndex centre) const {
  MCSWARM_ASSERT(grid_.contains(centre), "frontier distances around a cell outside the grid");
  std::array<double, kCandidateCount> result;
  result.fill(DBL_MAX);
  if (frontier_count_ == 0) return result;
  // As frontier_distance, for the three candidate columns and rows at once: each column scanned
  // gives the nearest frontier row for each candidate row, and the scan stops once a column k away
  // from the centre (k - 1 from the nearest candidate column) cannot improve the worst of the nine.
  // A row whose nearest frontier is no nearer than the worst cannot improve any of them either, so
  // it need not be found exactly.
  const int size = grid_.size();
  std::array<int, kCandidateCount> best;
  best.fill(INT_MAX);
  int worst = INT_MAX;
  for (int k = 0; k - 1 < worst && k < size; ++k) {
    for (const int x : {centre.cx - k, centre.cx + k}) {
      if (x >= 0 && x < size && column_frontiers_[static_cast<std::size_t>(x)] != 0) {
        std::array<int, 3> row_distance{};
        for (int j = 0; j < 3; ++j) {
          const int row = centre.cy + j - 1;
          row_distance[static_cast<std::size_t>(j)] = row >= 0 && row < size ? nearest_frontier_row(x, row, worst) : INT_MAX;
        }
        worst = 0;
        for (std::size_t c = 0; c < kCandidateCount; ++c) {
          const CellIndex candidate = candidate_cell(centre, c);
          if (!grid_.contains(candidate)) continue;
          const int dx = x > candidate.cx ? x - candidate.cx : candidate.cx - x;
          best[c] = std::min(best[c], std::max(dx, row_distance[c % 3]));
          worst = std::max(worst, best[c]);
        }
      }
      if (k == 0) break;  // cx - 0 and cx + 0 are the same column
    }
  }
  for (std::size_t c = 0; c < kCandidateCount; ++c)
    if (grid_.contains(candidate_cell(centre, c))) result[c] = static_cast<double>(best[c]);
  return result;
}

double ExplorationMap::frontier_path_distance(CellIndex cell) const {
  MCSWARM_ASSERT(grid_.contains(cell), "frontier path distance from outside the grid");
  if (frontier_count_ == 0) return DBL_MAX;
  // Breadth-first search, one level at a time: the wave (cells first reached at this distance) is
  // a set of column words (word w of a column is tile row w), grown by one 8-neighbour step with
  // shifts and ORs (carrying between the words of a column) and then cut down to cells that are
  // neither Occupied nor reached before. Only the columns the wave spans are touched; the scratch
  // words are the thread's own, kept between calls, and left all zero outside the wave.
  const int size = grid_.size();
  const int words = tiles_per_side_;
  static_assert(kMaxColumnWords >= 1);
  const std::size_t total = static_cast<std::size_t>(size) * static_cast<std::size_t>(words);
  thread_local std::vector<std::uint64_t> wave;
  thread_local std::vector<std::uint64_t> next;
  thread_local std::vector<std::uint64_t> reached;
  wave.assign(total, 0);
  next.assign(total, 0);
  reached.assign(total, 0);
  const auto at = [words](int x, int w) { return static_cast<std::size_t>(x * words + w); };
  const auto occupied_word = [this](int x, int w) {
    return tiles_[tile_index(x / kTileSide, w)]->occupied[static_cast<std::size_t>(x % kTileSide)];
  };
  const int last_word_rows = size - kTileSide * (words - 1);
  const std::uint64_t last_word_bits = last_word_rows == 64 ? ~std::uint64_t{0} : row_bit(last_word_rows) - 1;

  wave[at(cell.cx, cell.cy / kTileSide)] = row_bit(cell.cy % kTileSide);
  reached = wave;
  int lo = cell.cx;
  int hi = cell.cx;
  for (int distance = 0;; ++distance) {
    for (int x = lo; x <= hi; ++x)
      for (int w = 0; w < words; ++w)
        if ((wave[at(x, w)] & frontier_word(x, w)) != 0) return static_cast<double>(distance);
    int next_lo = size;
    int next_hi = -1;
    for (int x = std::max(lo - 1, 0); x <= std::min(hi + 1, size - 1); ++x) {
      std::array<std::uint64_t, kMaxColumnWords> rows{};
      for (int w = 0; w < words; ++w) {
        rows[static_cast<std::size_t>(w)] = wave[at(x, w)];
        if (x > 0) rows[static_cast<std::size_t>(w)] |= wave[at(x - 1, w)];
        if (x < size - 1) rows[static_cast<std::size_t>(w)] |= wave[at(x + 1, w)];
      }
      bool any = false;
      for (int w = 0; w < words; ++w) {
        const std::uint64_t here = rows[static_cast<std::size_t>(w)];
        std::uint64_t spread = here | (here << 1) | (here >> 1);
        if (w > 0) spread |= rows[static_cast<std::size_t>(w - 1)] >> 63;
        if (w < words - 1) spread |= rows[static_cast<std::size_t>(w + 1)] << 63;
        if (w == words - 1) spread &= last_word_bits;
        spread &= ~occupied_word(x, w) & ~reached[at(x, w)];
        next[at(x, w)] = spread;
        reached[at(x, w)] |= spread;
        any = any || spread != 0;
      }
      if (!any) continue;
      next_lo = std::min(next_lo, x);
      next_hi = std::max(next_hi, x);
    }
    if (next_hi < 0) return DBL_MAX;
    for (int x = lo; x <= hi; ++x)
      for (int w = 0; w < words; ++w) wave[at(x, w)] = 0;
    std::swap(wave, next);
    // Columns written but left empty hold zeros already; those in [next_lo, next_hi] are the wave.
    lo = next_lo;
    hi = next_hi;
  }
}

}  // namespace mcswarm
