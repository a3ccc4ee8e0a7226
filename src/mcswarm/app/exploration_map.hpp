// The exploration map: one robot's local 61 x 61 grid of what it knows about the arena.
//
// Each robot keeps its own map and shares it only through coverage messages (reference behaviour,
// section 4.2). Cells are 0.1 m squares whose centres sit on multiples of 0.1 m from -3.0 to +3.0 m;
// a position maps to the cell `(lround(10 x) + 30, lround(10 y) + 30)`. The outer ring straddles the
// walls, which is why the grid is 61 and not 60 cells wide (the paper says 60 x 60).
//
// A cell is Unknown, Frontier, Free or Occupied. Everything starts Unknown. Setting a cell Free turns
// every Unknown neighbour (8-neighbourhood) into a Frontier; nothing else creates frontiers and
// nothing cleans them up, so a Frontier stays one until it is itself set Free or Occupied.
//
// Besides the statuses the map keeps three indexes up to date on every change, so that the
// per-tick users never scan the whole grid:
//  * the number of known (Free or Occupied) cells, for the coverage metric;
//  * a change log of every status change since the owner last cleared it (the simulation drains it
//    each tick to keep swarm-wide counts incrementally, and a replay can use it);
//  * the frontier set and the Occupied set as one 64-bit mask per grid column (bit cy of column cx),
//    which answers "Chebyshev distance to the nearest frontier" by looking at a few columns around
//    the query (each column gives its nearest frontier row with one bit scan), and "shortest path
//    to a frontier" as a breadth-first search whose wave is a set of column masks.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/geometry.hpp"

namespace mcswarm {

inline constexpr int kGridSize = 61;        ///< cells per side
inline constexpr int kGridOffset = 30;      ///< cell index of the 0.0 m row and column
inline constexpr double kCellsPerMetre = 10.0;
inline constexpr std::size_t kCellCount = static_cast<std::size_t>(kGridSize) * kGridSize;  ///< 3721

/// A grid cell by its column and row index. Either index may lie outside 0..60 (a candidate next to
/// the border, a position outside the arena): such a cell is invalid, and every map query requires
/// a valid cell. Plain ints rather than the reference's unsigned wrap make "outside" explicit.
struct CellIndex {
  int cx = 0;
  int cy = 0;

  [[nodiscard]] constexpr bool valid() const { return cx >= 0 && cx < kGridSize && cy >= 0 && cy < kGridSize; }
  /// Storage index cx * 61 + cy, as the reference lays out its grid; requires a valid cell.
  [[nodiscard]] constexpr std::size_t linear() const { return static_cast<std::size_t>(cx * kGridSize + cy); }
  friend constexpr bool operator==(CellIndex, CellIndex) = default;
};

namespace detail {
/// Grid positions are bounded far below this; it only keeps the rounding below away from overflow.
inline constexpr double kGridIndexLimit = 1.0e6;

/// lround(10 * metres) + 30, or -1 for a position too far out to be anywhere near the grid (or NaN).
inline int grid_index(double metres) {
  if (!(std::fabs(metres) < kGridIndexLimit)) return -1;
  // std::lround (halves away from zero) without its library call, which cost more than the rest
  // of a control step's cell look-ups: truncate, then round by the fraction, which v - trunc(v)
  // gives exactly.
  const double v = kCellsPerMetre * metres;
  auto rounded = static_cast<int>(v);
  const double fraction = v - static_cast<double>(rounded);
  if (fraction >= 0.5) ++rounded;
  else if (fraction <= -0.5) --rounded;
  return rounded + kGridOffset;
}
}  // namespace detail

/// The cell containing a position (metres). The result is invalid when the position is off the grid.
inline CellIndex cell_of(Vec2 position) { return {detail::grid_index(position.x), detail::grid_index(position.y)}; }

namespace detail {
/// (index - 30) / 10: the centre coordinate of a cell column or row, m.
constexpr double centre_coordinate(int index) { return static_cast<double>(index - kGridOffset) / kCellsPerMetre; }

/// centre_coordinate of every column (or row) of the grid, worked out by the compiler with the same
/// correctly rounded division: a control step needs a few cell centres, and a division costs as
/// much as the rest of the steering arithmetic.
inline constexpr std::array<double, kGridSize> kCentreCoordinates = [] {
  std::array<double, kGridSize> coordinates{};
  for (int i = 0; i < kGridSize; ++i) coordinates[static_cast<std::size_t>(i)] = centre_coordinate(i);
  return coordinates;
}();
}  // namespace detail

/// The centre of a cell in metres: ((cx - 30) / 10, (cy - 30) / 10), also for a cell off the grid.
constexpr Vec2 cell_centre(CellIndex cell) {
  if (!cell.valid()) return {detail::centre_coordinate(cell.cx), detail::centre_coordinate(cell.cy)};
  return {detail::kCentreCoordinates[static_cast<std::size_t>(cell.cx)],
          detail::kCentreCoordinates[static_cast<std::size_t>(cell.cy)]};
}

/// Euclidean distance in metres computed as the reference does, sqrt(dx^2 + dy^2) rather than
/// std::hypot: the two can differ in the last bit, and scores are compared exactly.
inline double euclidean_distance(Vec2 a, Vec2 b) { return std::sqrt(squared_norm(a - b)); }

/// The least double x with sqrt(x) >= distance (distance > 0). The square root is correctly rounded
/// and never decreases as x grows, so `euclidean_distance(a, b) < distance` is exactly
/// `squared_norm(a - b) < squared_distance_limit(distance)`, which needs no square root.
inline double squared_distance_limit(double distance) {
  double x = distance * distance;
  while (x > 0.0 && std::sqrt(x) >= distance) x = std::nextafter(x, 0.0);
  while (std::sqrt(x) < distance) x = std::nextafter(x, std::numeric_limits<double>::infinity());
  return x;
}

/// Chebyshev distance in cells, max(|dcx|, |dcy|).
constexpr int chebyshev_distance(CellIndex a, CellIndex b) {
  const int dx = a.cx > b.cx ? a.cx - b.cx : b.cx - a.cx;
  const int dy = a.cy > b.cy ? a.cy - b.cy : b.cy - a.cy;
  return dx > dy ? dx : dy;
}

/// The 3 x 3 neighbourhood a robot chooses its next cell from: candidate k = 0..8 of `centre` is
/// (centre.cx + k / 3 - 1, centre.cy + k % 3 - 1), so the x offset changes slowest; 4 is the centre.
inline constexpr std::size_t kCandidateCount = 9;
inline constexpr std::size_t kGoalCandidate = 4;

/// Candidate k of the neighbourhood centred on `centre` (may be off the grid).
constexpr CellIndex candidate_cell(CellIndex centre, std::size_t k) {
  return {centre.cx + static_cast<int>(k / 3) - 1, centre.cy + static_cast<int>(k % 3) - 1};
}

/// The values are the reference's byte values (they appear in coverage messages).
enum class CellStatus : std::uint8_t { kUnknown = 0, kFrontier = 1, kFree = 2, kOccupied = 3 };

constexpr bool is_known(CellStatus s) { return s == CellStatus::kFree || s == CellStatus::kOccupied; }

/// One entry of the change log.
struct CellChange {
  CellIndex cell;
  CellStatus before = CellStatus::kUnknown;
  CellStatus after = CellStatus::kUnknown;
  friend constexpr bool operator==(const CellChange&, const CellChange&) = default;
};

class ExplorationMap {
 public:
  /// Entries the change log holds before it has to grow; a control step changes at most ~30 cells,
  /// so an owner that drains the log every tick never makes it allocate.
  static constexpr std::size_t kChangeLogReserve = 256;

  ExplorationMap();

  [[nodiscard]] CellStatus status(CellIndex cell) const {
    MCSWARM_ASSERT(cell.valid(), "map query outside the 61 x 61 grid");
    return cells_[cell.linear()];
  }
  [[nodiscard]] bool is_frontier(CellIndex cell) const { return status(cell) == CellStatus::kFrontier; }
  /// Every cell's status, at index CellIndex::linear() (cx * 61 + cy): for readers that look at the
  /// whole grid without a copy (the Python module's 61 x 61 view).
  [[nodiscard]] const std::array<CellStatus, kCellCount>& cells() const { return cells_; }

  /// A local observation: store `value` (Free or Occupied), overwriting whatever the cell held.
  /// Free also turns the cell's Unknown neighbours into frontiers.
  void set(CellIndex cell, CellStatus value);
  /// A remote observation (a received coverage message): applied with `set` only if the cell is
  /// still Unknown or Frontier here, so another robot never overrides what this one saw itself.
  /// Returns whether it was applied.
  bool merge(CellIndex cell, CellStatus value);

  /// Free plus Occupied cells (a running count).
  [[nodiscard]] int known_count() const { return known_count_; }
  [[nodiscard]] int frontier_count() const { return frontier_count_; }

  /// Chebyshev distance in cells from `cell` to the nearest frontier, obstacles ignored; DBL_MAX when
  /// there is no frontier (the reference's FrontierDistance).
  [[nodiscard]] double frontier_distance(CellIndex cell) const;
  /// `frontier_distance` of each of the nine candidates around `centre`, in candidate order, from
  /// one pass over the columns (about three times cheaper than nine separate queries). Off-grid
  /// candidates get DBL_MAX.
  [[nodiscard]] std::array<double, kCandidateCount> frontier_distances_around(CellIndex centre) const;
  /// The fewest 8-neighbour steps from `cell` to a frontier through cells that are not Occupied
  /// (the start cell itself may be Occupied); DBL_MAX when no frontier can be reached. Without
  /// Occupied cells this equals `frontier_distance`. This is the paper's "closest reachable
  /// unexplored cell", an option (ExplorerSettings::frontier_distance); a diagonal step between two
  /// Occupied cells that touch at a corner counts as a step.
  [[nodiscard]] double frontier_path_distance(CellIndex cell) const;

  /// Every status change since the last `clear_changes`, in the order they happened.
  [[nodiscard]] std::span<const CellChange> changes() const { return changes_; }
  /// Empties the change log, keeping its storage.
  void clear_changes() { changes_.clear(); }

 private:
  using ColumnMasks = std::array<std::uint64_t, kGridSize>;

  void store(CellIndex cell, CellStatus value);

  std::array<CellStatus, kCellCount> cells_{};
  ColumnMasks frontier_columns_{};  ///< bit cy of word cx: cell (cx, cy) is a Frontier
  ColumnMasks occupied_columns_{};  ///< bit cy of word cx: cell (cx, cy) is Occupied
  int known_count_ = 0;
  int frontier_count_ = 0;
  std::vector<CellChange> changes_;
};

}  // namespace mcswarm
