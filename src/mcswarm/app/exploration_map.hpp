// The exploration map: one robot's local grid of what it knows about the arena.
//
// Each robot keeps its own map and shares it only through coverage messages (reference behaviour,
// section 4.2). Cells are 0.1 m squares whose centres sit on multiples of 0.1 m; a position maps to
// the cell `(lround(10 x) + offset, lround(10 y) + offset)`. The grid (`MapGrid`) comes from the
// arena: its outer ring of cells is centred on the first multiple of 0.1 m at or beyond the walls,
// so it straddles them. For the paper's arena (walls at +-3 m) that is the reference's 61 x 61 grid
// with offset 30, cells -3.0 .. +3.0 m (which is why the paper's 60 x 60 is 61 here); an arena with
// walls at +-30 m has a 601 x 601 grid.
//
// A cell is Unknown, Frontier, Free or Occupied. Everything starts Unknown. Setting a cell Free turns
// every Unknown neighbour (8-neighbourhood) into a Frontier; nothing else creates frontiers and
// nothing cleans them up, so a Frontier stays one until it is itself set Free or Occupied.
//
// Storage is sparse, in tiles of 64 x 64 cells that exist only once something in them is known or a
// frontier: a robot in a large arena learns about the part it explores and what it hears about, so
// the swarm's maps grow with the robots and the ticks, not with robots x arena area. A tile holds
// the cells' statuses and, per column of the tile, the frontier and Occupied cells as one 64-bit
// word (bit y of word x). Every tile not yet written is one shared, read-only, all-Unknown tile.
// The paper's grid is one tile.
//
// Besides the statuses the map keeps indexes up to date on every change, so that the per-tick
// users never scan the whole grid:
//  * the number of known (Free or Occupied) cells, for the coverage metric;
//  * a change log of every status change since the owner last cleared it (the simulation drains it
//    each tick to keep swarm-wide counts incrementally, and a replay can use it);
//  * the frontier and Occupied words, which answer "Chebyshev distance to the nearest frontier"
//    by looking at a few columns around the query (each column gives its nearest frontier row
//    with a bit scan or two), and "shortest path to a frontier" as a breadth-first search whose
//    wave is a set of column words; and the number of frontiers per column, to skip empty ones.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/geometry.hpp"

namespace mcswarm {

inline constexpr double kCellsPerMetre = 10.0;

/// The paper's grid (kPaperGrid below): its offset, cells per side and cell count, for readers that
/// only know maps of the paper's arena (a map's own grid is ExplorationMap::grid()).
inline constexpr int kGridOffset = 30;
inline constexpr int kGridSize = 2 * kGridOffset + 1;
inline constexpr std::size_t kCellCount = static_cast<std::size_t>(kGridSize) * kGridSize;  ///< 3721

/// A grid cell by its column and row index. Either index may lie outside the grid (a candidate
/// next to the border, a position outside the arena): such a cell is not on the grid
/// (MapGrid::contains), and every map query requires a cell on the grid. Plain ints rather than the
/// reference's unsigned wrap make "outside" explicit.
struct CellIndex {
  int cx = 0;
  int cy = 0;

  /// Storage index cx * 61 + cy on the paper's grid (kPaperGrid.linear): for readers that only know
  /// the paper's maps. Requires a cell on that grid.
  [[nodiscard]] constexpr std::size_t linear() const {
    MCSWARM_ASSERT(cx >= 0 && cx < kGridSize && cy >= 0 && cy < kGridSize, "a cell off the paper's grid");
    return static_cast<std::size_t>(cx * kGridSize + cy);
  }
  friend constexpr bool operator==(CellIndex, CellIndex) = default;
};

namespace detail {
/// Grid positions are bounded far below this; it only keeps the rounding below away from overflow.
inline constexpr double kGridIndexLimit = 1.0e6;

/// (index - offset) / 10: the centre coordinate of a cell column or row, m.
constexpr double centre_coordinate(int index, int offset) {
  return static_cast<double>(index - offset) / kCellsPerMetre;
}
}  // namespace detail

/// The square grid of 0.1 m cells that a map covers, from -offset / 10 to +offset / 10 m.
class MapGrid {
 public:
  /// The largest offset a grid may have: maps of arenas whose walls are up to 100 m from the centre.
  static constexpr int kMaxOffset = 1000;

  /// The grid `offset` cells from its centre to its edge, 2 offset + 1 per side (0 <= offset <=
  /// kMaxOffset).
  constexpr explicit MapGrid(int offset)
      : offset_(offset), size_(2 * offset + 1), centres_(kCentreCoordinates.data() + (kMaxOffset - offset)) {
    MCSWARM_ASSERT(offset >= 0 && offset <= kMaxOffset, "map grid offset out of range");
  }
  /// The grid of an arena whose walls stand at +-half_extent (m): its offset is 10 half_extent
  /// rounded up (1 nm of slack, so that 2.7 m gives 27 cells and not 28), so the outer ring
  /// straddles the walls. Fails (Error) unless 0 < half_extent <= kMaxOffset / 10.
  static MapGrid for_half_extent(double half_extent);

  /// Cells per side.
  [[nodiscard]] constexpr int size() const { return size_; }
  /// The index of the cell column (and row) centred on 0.0 m.
  [[nodiscard]] constexpr int offset() const { return offset_; }
  [[nodiscard]] constexpr std::size_t cell_count() const {
    return static_cast<std::size_t>(size()) * static_cast<std::size_t>(size());
  }
  [[nodiscard]] constexpr bool contains(CellIndex cell) const {
    // Negative indices wrap to huge unsigned ones: one comparison per index.
    return static_cast<unsigned>(cell.cx) < static_cast<unsigned>(size_) &&
           static_cast<unsigned>(cell.cy) < static_cast<unsigned>(size_);
  }
  /// Dense storage index cx * size + cy, as the reference lays out its grid; requires a cell on the grid.
  [[nodiscard]] constexpr std::size_t linear(CellIndex cell) const {
    return static_cast<std::size_t>(cell.cx) * static_cast<std::size_t>(size()) + static_cast<std::size_t>(cell.cy);
  }

  /// The cell containing a position (metres); not on the grid when the position is off it.
  [[nodiscard]] CellIndex cell_of(Vec2 position) const { return {grid_index(position.x), grid_index(position.y)}; }
  /// The centre of a cell in metres, ((cx - offset) / 10, (cy - offset) / 10), also for a cell off the grid.
  [[nodiscard]] constexpr Vec2 cell_centre(CellIndex cell) const {
    if (!contains(cell))
      return {detail::centre_coordinate(cell.cx, offset_), detail::centre_coordinate(cell.cy, offset_)};
    return {centres_[cell.cx], centres_[cell.cy]};
  }

  friend constexpr bool operator==(MapGrid, MapGrid) = default;

 private:
  /// lround(10 * metres) + offset, or -1 for a position too far out to be anywhere near the grid (or NaN).
  [[nodiscard]] int grid_index(double metres) const {
    if (!(std::fabs(metres) < detail::kGridIndexLimit)) return -1;
    // std::lround (halves away from zero) without its library call, which cost more than the rest
    // of a control step's cell look-ups: truncate, then round by the fraction, which v - trunc(v)
    // gives exactly.
    const double v = kCellsPerMetre * metres;
    auto rounded = static_cast<int>(v);
    const double fraction = v - static_cast<double>(rounded);
    if (fraction >= 0.5) ++rounded;
    else if (fraction <= -0.5) --rounded;
    return rounded + offset_;
  }

  /// k / 10 for k = -kMaxOffset .. kMaxOffset, worked out by the compiler with the same correctly
  /// rounded division: a control step needs a few cell centres, and a division costs as much as
  /// the rest of the steering arithmetic.
  static constexpr std::array<double, 2 * kMaxOffset + 1> kCentreCoordinates = [] {
    std::array<double, 2 * kMaxOffset + 1> coordinates{};
    for (int i = 0; i <= 2 * kMaxOffset; ++i) coordinates[static_cast<std::size_t>(i)] = detail::centre_coordinate(i, kMaxOffset);
    return coordinates;
  }();

  int offset_;
  int size_;               ///< 2 offset + 1
  const double* centres_;  ///< centres_[i] = (i - offset) / 10 for the grid's indices i, in kCentreCoordinates
};

/// The paper's grid: 61 x 61 cells for the 6 x 6 m arena (MapGrid::for_half_extent(3.0)).
inline constexpr MapGrid kPaperGrid{kGridOffset};
static_assert(kPaperGrid.size() == kGridSize && kPaperGrid.cell_count() == kCellCount);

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
  /// Cells per side of a storage tile (one 64-bit word per tile column).
  static constexpr int kTileSide = 64;

  /// Every cell Unknown, over `grid` (the paper's 61 x 61 unless given).
  explicit ExplorationMap(MapGrid grid = kPaperGrid);
  ExplorationMap(const ExplorationMap& other);
  ExplorationMap& operator=(const ExplorationMap& other);
  ExplorationMap(ExplorationMap&&) noexcept = default;
  ExplorationMap& operator=(ExplorationMap&&) noexcept = default;
  ~ExplorationMap() = default;

  [[nodiscard]] MapGrid grid() const { return grid_; }

  [[nodiscard]] CellStatus status(CellIndex cell) const {
    MCSWARM_ASSERT(grid_.contains(cell), "map query outside the grid");
    return tile_of(cell).cells[local_index(cell)];
  }
  [[nodiscard]] bool is_frontier(CellIndex cell) const { return status(cell) == CellStatus::kFrontier; }
  /// Every cell's status at index grid().linear(cell) of `out` (grid().cell_count() entries): for
  /// readers that want the whole grid at once (pictures, exports).
  void copy_statuses(std::span<CellStatus> out) const;
  /// Whether the grid fits one storage tile (at most kTileSide cells per side, as the paper's does).
  [[nodiscard]] bool is_single_tile() const { return tiles_per_side_ == 1; }
  /// The cells of a single-tile map in place, cell (cx, cy) at index cx * kTileSide + cy: for readers
  /// that look at the whole grid without a copy (the Python module's view). Such a map owns its tile
  /// from the start, so the address stays the same for the map's lifetime. Requires is_single_tile().
  [[nodiscard]] std::span<const CellStatus> single_tile_cells() const;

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
  /// Storage tiles in use (each kTileSide^2 cells), for memory accounting.
  [[nodiscard]] std::size_t tiles_in_use() const { return owned_.size(); }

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
  struct Tile {
    std::array<CellStatus, static_cast<std::size_t>(kTileSide) * kTileSide> cells{};  ///< at local_index
    std::array<std::uint64_t, kTileSide> frontier{};  ///< bit y of word x: local cell (x, y) is a Frontier
    std::array<std::uint64_t, kTileSide> occupied{};  ///< bit y of word x: local cell (x, y) is Occupied
  };
  /// The tile every unwritten tile of every map points to: all Unknown, never written.
  static const Tile kUnknownTile;

  // Cells on the grid have non-negative indices, so tile and local indices are shifts and masks.
  static constexpr unsigned kTileShift = 6;
  static constexpr unsigned kTileMask = kTileSide - 1;
  static_assert(kTileSide == 1 << kTileShift);

  [[nodiscard]] static std::size_t local_index(CellIndex cell) {
    return ((static_cast<unsigned>(cell.cx) & kTileMask) << kTileShift) | (static_cast<unsigned>(cell.cy) & kTileMask);
  }
  [[nodiscard]] std::size_t tile_index(int tile_column, int tile_row) const {
    return static_cast<std::size_t>(tile_column * tiles_per_side_ + tile_row);
  }
  // Each look-up goes straight to the tile of a single-tile map (the paper's): a predictable branch
  // instead of the index arithmetic and the load from tiles_.
  [[nodiscard]] const Tile& tile_of(CellIndex cell) const {
    if (single_tile_ != nullptr) return *single_tile_;
    return *tiles_[tile_index(static_cast<int>(static_cast<unsigned>(cell.cx) >> kTileShift),
                              static_cast<int>(static_cast<unsigned>(cell.cy) >> kTileShift))];
  }
  /// The tile of `cell`, made writable (allocated) if it was still the shared Unknown tile.
  Tile& writable_tile_of(CellIndex cell) {
    if (single_tile_ != nullptr) return *single_tile_;
    const std::size_t index = tile_index(static_cast<int>(static_cast<unsigned>(cell.cx) >> kTileShift),
                                         static_cast<int>(static_cast<unsigned>(cell.cy) >> kTileShift));
    if (tiles_[index] == &kUnknownTile) [[unlikely]] own_tile(index);
    // Every tile but kUnknownTile is one of owned_, which this map may write.
    return const_cast<Tile&>(*tiles_[index]);
  }
  /// Gives tile `index` (still the shared Unknown tile) storage of its own.
  void own_tile(std::size_t index);
  /// The frontier word of grid column x (0..size-1) in tile row `tile_row`.
  [[nodiscard]] std::uint64_t frontier_word(int x, int tile_row) const {
    if (single_tile_ != nullptr) return single_tile_->frontier[static_cast<unsigned>(x) & kTileMask];
    return tiles_[tile_index(static_cast<int>(static_cast<unsigned>(x) >> kTileShift), tile_row)]
        ->frontier[static_cast<unsigned>(x) & kTileMask];
  }
  /// |y - row| for the frontier of grid column x nearest to row y, if that is less than `limit`;
  /// otherwise some value >= limit (INT_MAX when the column has no frontier).
  [[nodiscard]] int nearest_frontier_row(int x, int y, int limit) const;

  void store(CellIndex cell, CellStatus value);

  MapGrid grid_;
  int tiles_per_side_;
  std::vector<const Tile*> tiles_;           ///< column-major by tile: tile (tx, ty) at tx * tiles_per_side + ty
  std::vector<std::unique_ptr<Tile>> owned_; ///< the tiles written so far, in the order they were
  Tile* single_tile_ = nullptr;              ///< a single-tile map's tile (owned_[0], from the start); else null
  std::vector<std::uint32_t> owned_index_;   ///< per owned tile: its position in tiles_
  std::vector<std::uint16_t> column_frontiers_;  ///< frontiers per grid column
  int known_count_ = 0;
  int frontier_count_ = 0;
  std::vector<CellChange> changes_;
};

}  // namespace mcswarm
