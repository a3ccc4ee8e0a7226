// Tests of app/exploration_map: grid arithmetic, the Set/frontier rule, the running indexes (known
// count, frontier masks, change log), and the two frontier distances, against brute force.
#include "mcswarm/app/exploration_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <set>
#include <utility>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

using S = CellStatus;

// --- the grid

TEST(MapGrid, ThePapersArenaHasTheReferences61By61Grid) {
  const MapGrid grid = MapGrid::for_half_extent(3.0);
  EXPECT_EQ(grid, kPaperGrid);
  EXPECT_EQ(grid.size(), 61);
  EXPECT_EQ(grid.offset(), 30);
  EXPECT_EQ(grid.cell_count(), 3721U);
}

TEST(MapGrid, SizedFromTheArenaSoThatTheOuterRingStraddlesTheWalls) {
  EXPECT_EQ(MapGrid::for_half_extent(30.0).size(), 601);
  EXPECT_EQ(MapGrid::for_half_extent(2.7).offset(), 27);  // 10 * 2.7 = 27.000000000000004
  EXPECT_EQ(MapGrid::for_half_extent(3.05).offset(), 31);
  EXPECT_EQ(MapGrid::for_half_extent(15.01).offset(), 151);
  EXPECT_EQ(MapGrid::for_half_extent(100.0).offset(), MapGrid::kMaxOffset);
  for (const double bad : {0.0, -1.0, 100.1, std::nan("")}) EXPECT_THROW((void)MapGrid::for_half_extent(bad), Error) << bad;
}

TEST(MapGrid, ContainsAndLinearIndex) {
  const MapGrid grid(40);
  EXPECT_TRUE(grid.contains({0, 80}));
  EXPECT_FALSE(grid.contains({81, 0}));
  EXPECT_FALSE(grid.contains({-1, 5}));
  EXPECT_EQ(grid.linear({2, 5}), 2u * 81u + 5u);
}

TEST(CellOf, RoundsTenTimesThePositionAndOffsetsBy30) {
  const MapGrid grid = kPaperGrid;
  EXPECT_EQ(grid.cell_of({0.0, 0.0}), (CellIndex{30, 30}));
  // Seed 1's node0 starts at (-1.0405..., 0.9978...): lround(-10.405) + 30 = 20, lround(9.978) + 30 = 40.
  EXPECT_EQ(grid.cell_of({-1.04050363318781, 0.997845388932005}), (CellIndex{20, 40}));
  // lround rounds halves away from zero: 10 * 0.25 = 2.5 -> 3, -2.5 -> -3.
  EXPECT_EQ(grid.cell_of({0.25, -0.25}), (CellIndex{33, 27}));
  EXPECT_EQ(grid.cell_of({0.0449, 0.0551}), (CellIndex{30, 31}));
  EXPECT_EQ(grid.cell_of({2.96, -2.96}), (CellIndex{60, 0}));
  EXPECT_EQ(MapGrid(300).cell_of({2.96, -29.96}), (CellIndex{330, 0}));
}

TEST(CellOf, OffTheGridIsNotContained) {
  const MapGrid grid = kPaperGrid;
  EXPECT_FALSE(grid.contains(grid.cell_of({3.1, 0.0})));   // cx = 61
  EXPECT_FALSE(grid.contains(grid.cell_of({0.0, -3.1})));  // cy = -1
  EXPECT_FALSE(grid.contains(grid.cell_of({1.0e9, 0.0})));
  EXPECT_FALSE(grid.contains({-1, 5}));
  EXPECT_TRUE(grid.contains({60, 0}));
  EXPECT_TRUE(MapGrid(31).contains(MapGrid(31).cell_of({3.1, 0.0})));  // a larger grid reaches 3.15 m
}

TEST(CellOf, IsLroundOfTenTimesThePosition) {
  // cell_of rounds without calling lround; it must agree with it everywhere, in particular on
  // halves (2.5 -> 3, -2.5 -> -3), next to them, and on values just below a half whose sum with
  // 0.5 would round up (0.49999999999999994).
  std::vector<double> positions = {0.0, -0.0, 0.049999999999999996, -0.049999999999999996};
  for (int k = -31; k <= 31; ++k) {
    for (const double half : {0.5, -0.5}) {
      double up = (k + half) / 10.0;
      double down = up;
      positions.push_back(up);
      for (int step = 0; step < 3; ++step) {
        up = std::nextafter(up, 10.0);
        down = std::nextafter(down, -10.0);
        positions.push_back(up);
        positions.push_back(down);
      }
    }
  }
  RandomStream random(stream_key(3, StreamKind::kNodePlacement, 0));
  for (int i = 0; i < 100000; ++i) positions.push_back(random.uniform(-3.2, 3.2));
  for (const MapGrid grid : {kPaperGrid, MapGrid(301)}) {
    for (const double p : positions) {
      const int expected = static_cast<int>(std::lround(kCellsPerMetre * p)) + grid.offset();
      ASSERT_EQ(grid.cell_of({p, -p}),
                (CellIndex{expected, static_cast<int>(std::lround(kCellsPerMetre * -p)) + grid.offset()}))
          << p;
    }
  }
}

TEST(CellCentre, IsTheDivisionBitForBit) {
  // The centres of grid cells come from a table the compiler filled; they must be the run-time
  // quotients exactly, and cells off the grid still get theirs.
  for (const MapGrid grid : {kPaperGrid, MapGrid(0), MapGrid(301), MapGrid(MapGrid::kMaxOffset)}) {
    for (int cx = -3; cx < grid.size() + 3; ++cx) {
      for (const int cy : {-2, 0, 17, 60, 63, grid.size() - 1, grid.size()}) {
        volatile double divisor = kCellsPerMetre;  // volatile: divide at run time
        const Vec2 expected{static_cast<double>(cx - grid.offset()) / divisor,
                            static_cast<double>(cy - grid.offset()) / divisor};
        ASSERT_EQ(grid.cell_centre({cx, cy}), expected) << cx << ", " << cy << " offset " << grid.offset();
      }
    }
  }
}

TEST(CellCentre, MultiplesOfATenthFromMinusThreeToThree) {
  EXPECT_EQ(kPaperGrid.cell_centre({0, 0}), (Vec2{-3.0, -3.0}));
  EXPECT_EQ(kPaperGrid.cell_centre({60, 60}), (Vec2{3.0, 3.0}));
  EXPECT_EQ(kPaperGrid.cell_centre({31, 29}), (Vec2{0.1, -0.1}));
  EXPECT_EQ(kPaperGrid.linear({2, 5}), 2u * 61u + 5u);
}

TEST(SquaredDistanceLimit, ComparingSquaresIsComparingDistancesExactly) {
  // d2 < limit must hold exactly when sqrt(d2) < distance, also for squares a few ulps around
  // distance^2 where the rounding of sqrt decides.
  RandomStream random(stream_key(5, StreamKind::kNodePlacement, 0));
  for (const double distance : {0.01, 0.1, 0.3, 1.0 / 3.0, 2.5}) {
    const double limit = squared_distance_limit(distance);
    EXPECT_LT(std::sqrt(std::nextafter(limit, 0.0)), distance);
    EXPECT_GE(std::sqrt(limit), distance);
    std::vector<double> squares = {0.0, distance * distance, limit};
    double up = limit;
    double down = limit;
    for (int k = 0; k < 8; ++k) {
      up = std::nextafter(up, 1e9);
      down = std::nextafter(down, 0.0);
      squares.push_back(up);
      squares.push_back(down);
    }
    for (int i = 0; i < 10000; ++i) squares.push_back(random.uniform(0.0, 2.0) * distance * distance);
    for (const double d2 : squares) ASSERT_EQ(d2 < limit, std::sqrt(d2) < distance) << distance << " " << d2;
  }
}

TEST(ChebyshevDistance, LargerOfTheTwoOffsets) {
  EXPECT_EQ(chebyshev_distance({30, 30}, {30, 30}), 0);
  EXPECT_EQ(chebyshev_distance({30, 30}, {33, 29}), 3);
  EXPECT_EQ(chebyshev_distance({30, 30}, {28, 35}), 5);
}

TEST(CandidateCell, XOffsetOuterYOffsetInner) {
  EXPECT_EQ(candidate_cell({30, 30}, 0), (CellIndex{29, 29}));
  EXPECT_EQ(candidate_cell({30, 30}, 1), (CellIndex{29, 30}));
  EXPECT_EQ(candidate_cell({30, 30}, 3), (CellIndex{30, 29}));
  EXPECT_EQ(candidate_cell({30, 30}, 4), (CellIndex{30, 30}));
  EXPECT_EQ(candidate_cell({30, 30}, 8), (CellIndex{31, 31}));
}

TEST(ExplorationMap, StartsUnknownWithoutFrontiers) {
  const ExplorationMap map;
  EXPECT_EQ(map.status({0, 0}), S::kUnknown);
  EXPECT_EQ(map.status({60, 60}), S::kUnknown);
  EXPECT_EQ(map.known_count(), 0);
  EXPECT_EQ(map.frontier_count(), 0);
  EXPECT_EQ(map.frontier_distance({30, 30}), DBL_MAX);
  EXPECT_EQ(map.frontier_path_distance({30, 30}), DBL_MAX);
  for (double d : map.frontier_distances_around({30, 30})) EXPECT_EQ(d, DBL_MAX);
  EXPECT_TRUE(map.changes().empty());
}

TEST(ExplorationMap, SetFreeTurnsUnknownNeighboursIntoFrontiers) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  EXPECT_EQ(map.status({30, 30}), S::kFree);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      if (dx != 0 || dy != 0) {
        EXPECT_EQ(map.status({30 + dx, 30 + dy}), S::kFrontier) << dx << "," << dy;
      }
    }
  EXPECT_EQ(map.status({32, 30}), S::kUnknown);
  EXPECT_EQ(map.frontier_count(), 8);
  EXPECT_EQ(map.known_count(), 1);
  // The log: the eight neighbours (x offset outer, y inner), then the cell itself.
  ASSERT_EQ(map.changes().size(), 9u);
  EXPECT_EQ(map.changes()[0], (CellChange{{29, 29}, S::kUnknown, S::kFrontier}));
  EXPECT_EQ(map.changes()[7], (CellChange{{31, 31}, S::kUnknown, S::kFrontier}));
  EXPECT_EQ(map.changes()[8], (CellChange{{30, 30}, S::kUnknown, S::kFree}));
}

TEST(ExplorationMap, SetFreeInACornerMakesOnlyTheThreeNeighboursOnTheGrid) {
  ExplorationMap map;
  map.set({0, 0}, S::kFree);
  EXPECT_EQ(map.frontier_count(), 3);
  EXPECT_EQ(map.status({1, 1}), S::kFrontier);
}

TEST(ExplorationMap, SetFreeLeavesKnownAndFrontierNeighboursAlone) {
  ExplorationMap map;
  map.set({31, 30}, S::kOccupied);
  map.set({29, 30}, S::kFree);  // makes (30, 30)'s west side Frontier, e.g. (30, 31)
  map.clear_changes();
  map.set({30, 30}, S::kFree);
  EXPECT_EQ(map.status({31, 30}), S::kOccupied);  // not turned into a frontier
  EXPECT_EQ(map.status({29, 30}), S::kFree);
  // (30, 30) itself was a Frontier and leaves the set; (31, 29), (31, 31) are new frontiers;
  // (30, 29), (30, 31) were frontiers already and are not logged again.
  std::vector<CellChange> expected{{{31, 29}, S::kUnknown, S::kFrontier},
                                   {{31, 31}, S::kUnknown, S::kFrontier},
                                   {{30, 30}, S::kFrontier, S::kFree}};
  EXPECT_EQ(std::vector<CellChange>(map.changes().begin(), map.changes().end()), expected);
}

TEST(ExplorationMap, OccupiedCreatesNoFrontiersAndRemovesAFrontier) {
  ExplorationMap map;
  map.set({10, 10}, S::kOccupied);
  EXPECT_EQ(map.frontier_count(), 0);
  EXPECT_EQ(map.status({11, 10}), S::kUnknown);
  map.set({20, 20}, S::kFree);
  map.set({21, 20}, S::kOccupied);
  EXPECT_EQ(map.status({21, 20}), S::kOccupied);
  EXPECT_EQ(map.frontier_count(), 7);
  EXPECT_EQ(map.known_count(), 3);
}

TEST(ExplorationMap, FrontiersAreNeverCleanedUp) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  map.set({30, 30}, S::kOccupied);  // the Free cell that created them is gone
  EXPECT_EQ(map.frontier_count(), 8);
  EXPECT_EQ(map.status({29, 29}), S::kFrontier);
}

TEST(ExplorationMap, LocalObservationsOverwriteAnything) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  map.set({30, 30}, S::kOccupied);
  EXPECT_EQ(map.status({30, 30}), S::kOccupied);
  map.set({30, 30}, S::kFree);
  EXPECT_EQ(map.status({30, 30}), S::kFree);
  EXPECT_EQ(map.known_count(), 1);
}

TEST(ExplorationMap, SettingTheSameValueAgainLogsNothing) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  map.clear_changes();
  map.set({30, 30}, S::kFree);
  EXPECT_TRUE(map.changes().empty());
}

TEST(ExplorationMap, MergeOnlyFillsUnknownOrFrontierCells) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  map.set({40, 40}, S::kOccupied);
  EXPECT_FALSE(map.merge({30, 30}, S::kOccupied));  // local Free stays
  EXPECT_FALSE(map.merge({40, 40}, S::kFree));      // local Occupied stays
  EXPECT_EQ(map.status({30, 30}), S::kFree);
  EXPECT_EQ(map.status({40, 40}), S::kOccupied);
  EXPECT_TRUE(map.merge({31, 30}, S::kOccupied));  // a Frontier
  EXPECT_EQ(map.status({31, 30}), S::kOccupied);
  EXPECT_TRUE(map.merge({10, 10}, S::kFree));  // Unknown; a remote Free also creates frontiers
  EXPECT_EQ(map.status({11, 11}), S::kFrontier);
}

TEST(ExplorationMap, ClearingTheChangeLogKeepsItsStorage) {
  ExplorationMap map;
  const auto* const storage = map.changes().data();
  map.set({30, 30}, S::kFree);
  map.clear_changes();
  EXPECT_TRUE(map.changes().empty());
  map.set({40, 40}, S::kFree);
  EXPECT_EQ(map.changes().data(), storage);
}

TEST(FrontierDistance, ChebyshevToTheNearestFrontierIgnoringObstacles) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);  // frontiers: the ring 29..31 x 29..31
  EXPECT_EQ(map.frontier_distance({30, 30}), 1.0);
  EXPECT_EQ(map.frontier_distance({31, 31}), 0.0);
  // From (35, 31): the ring's column 31 is 4 columns away and row 31 is on it: max(4, 0) = 4.
  EXPECT_EQ(map.frontier_distance({35, 31}), 4.0);
  // From (30, 50): row 31 is 19 rows away.
  EXPECT_EQ(map.frontier_distance({30, 50}), 19.0);
  // An Occupied wall in between changes nothing.
  for (int cy = 20; cy <= 40; ++cy) map.set({33, cy}, S::kOccupied);
  EXPECT_EQ(map.frontier_distance({35, 31}), 4.0);
}

TEST(FrontierDistancesAround, TheNineCandidatesInCandidateOrder) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);  // the ring 29..31 x 29..31
  // Around (34, 31): candidates (33..35, 30..32); the ring's column 31 is 2..4 columns away.
  const auto d = map.frontier_distances_around({34, 31});
  const std::array<double, 9> expected{2, 2, 2, 3, 3, 3, 4, 4, 4};
  EXPECT_EQ(d, expected);
  // On the border the off-grid candidates get DBL_MAX.
  const auto edge = map.frontier_distances_around({0, 30});
  EXPECT_EQ(edge[0], DBL_MAX);
  EXPECT_EQ(edge[2], DBL_MAX);
  EXPECT_EQ(edge[4], 29.0);
}

TEST(FrontierPathDistance, GoesRoundOccupiedCells) {
  ExplorationMap map;
  map.set({40, 30}, S::kFree);  // frontiers: 39..41 x 29..31
  EXPECT_EQ(map.frontier_path_distance({30, 30}), 9.0);  // to column 39, no obstacles: Chebyshev
  for (int cy = 20; cy <= 40; ++cy) map.set({35, cy}, S::kOccupied);
  // Crossing column 35 at row 19 (or 41): (30,30) -> (35,19) is max(5, 11) = 11 steps, then
  // (35,19) -> (39,29) is max(4, 10) = 10 steps: 21 in all. The Chebyshev distance stays 9.
  EXPECT_EQ(map.frontier_path_distance({30, 30}), 21.0);
  EXPECT_EQ(map.frontier_distance({30, 30}), 9.0);
}

TEST(FrontierPathDistance, EnclosedStartReachesNothing) {
  ExplorationMap map;
  map.set({50, 50}, S::kFree);
  for (int d = -2; d <= 2; ++d) {
    map.set({10 + d, 8}, S::kOccupied);
    map.set({10 + d, 12}, S::kOccupied);
    map.set({8, 10 + d}, S::kOccupied);
    map.set({12, 10 + d}, S::kOccupied);
  }
  EXPECT_EQ(map.frontier_path_distance({10, 10}), DBL_MAX);
  EXPECT_EQ(map.frontier_distance({10, 10}), 39.0);
}

TEST(FrontierPathDistance, MayStartFromAnOccupiedCell) {
  ExplorationMap map;
  map.set({30, 30}, S::kFree);
  map.set({33, 30}, S::kOccupied);
  EXPECT_EQ(map.frontier_path_distance({33, 30}), 2.0);  // (32, 30), then the ring at (31, 30)
}

// --- laws, after random sequences of local and remote updates

/// Brute force: the smallest Chebyshev distance to any Frontier cell.
double brute_frontier_distance(const ExplorationMap& map, CellIndex from) {
  double best = DBL_MAX;
  for (int cx = 0; cx < map.grid().size(); ++cx)
    for (int cy = 0; cy < map.grid().size(); ++cy)
      if (map.status({cx, cy}) == S::kFrontier) best = std::min(best, static_cast<double>(chebyshev_distance(from, {cx, cy})));
  return best;
}

/// Brute force: breadth-first search with a queue over cells that are not Occupied.
double brute_path_distance(const ExplorationMap& map, CellIndex from) {
  const MapGrid grid = map.grid();
  std::vector<int> dist(grid.cell_count(), -1);
  std::deque<CellIndex> queue{from};
  dist[grid.linear(from)] = 0;
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    if (map.status(c) == S::kFrontier) return dist[grid.linear(c)];
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const CellIndex n{c.cx + dx, c.cy + dy};
        if (!grid.contains(n) || dist[grid.linear(n)] >= 0 || map.status(n) == S::kOccupied) continue;
        dist[grid.linear(n)] = dist[grid.linear(c)] + 1;
        queue.push_back(n);
      }
    }
  }
  return DBL_MAX;
}

void expect_indexes_consistent(const ExplorationMap& map) {
  int frontiers = 0;
  int known = 0;
  for (int cx = 0; cx < map.grid().size(); ++cx) {
    for (int cy = 0; cy < map.grid().size(); ++cy) {
      frontiers += map.is_frontier({cx, cy}) ? 1 : 0;
      known += is_known(map.status({cx, cy})) ? 1 : 0;
    }
  }
  EXPECT_EQ(map.frontier_count(), frontiers);
  EXPECT_EQ(map.known_count(), known);
}

CellIndex random_cell(RandomStream& rng, MapGrid grid = kPaperGrid) {
  const auto size = static_cast<std::uint64_t>(grid.size());
  return {static_cast<int>(rng.below(size)), static_cast<int>(rng.below(size))};
}

/// A cell within `spread` cells of `centre`, clamped to the grid: updates that cluster as a robot's
/// do, also across the edges of the map's 64 x 64 tiles.
CellIndex nearby_cell(RandomStream& rng, MapGrid grid, CellIndex centre, int spread) {
  const auto offset = [&] { return static_cast<int>(rng.below(static_cast<std::uint64_t>(2 * spread + 1))) - spread; };
  return {std::clamp(centre.cx + offset(), 0, grid.size() - 1), std::clamp(centre.cy + offset(), 0, grid.size() - 1)};
}

TEST(ExplorationMapLaws, IndexesAndDistancesAgreeWithBruteForceAfterRandomUpdates) {
  for (std::uint64_t trial = 0; trial < 6; ++trial) {
    RandomStream rng(trial, StreamKind::kController, 99);
    ExplorationMap map;
    // Maps from sparse to dense, with a few obstacles (trial-dependent share of Occupied).
    const double occupied_share = 0.1 + 0.1 * static_cast<double>(trial);
    for (int op = 0; op < 1500; ++op) {
      const CellIndex cell = random_cell(rng);
      const S value = rng.bernoulli(occupied_share) ? S::kOccupied : S::kFree;
      if (rng.bernoulli(0.5))
        map.set(cell, value);
      else
        map.merge(cell, value);
      if (op % 250 == 249) {
        expect_indexes_consistent(map);
        for (int q = 0; q < 40; ++q) {
          const CellIndex from = random_cell(rng);
          ASSERT_EQ(map.frontier_distance(from), brute_frontier_distance(map, from)) << from.cx << "," << from.cy;
          ASSERT_EQ(map.frontier_path_distance(from), brute_path_distance(map, from)) << from.cx << "," << from.cy;
          const auto around = map.frontier_distances_around(from);
          for (std::size_t k = 0; k < kCandidateCount; ++k) {
            const CellIndex candidate = candidate_cell(from, k);
            ASSERT_EQ(around[k], map.grid().contains(candidate) ? map.frontier_distance(candidate) : DBL_MAX) << k;
          }
        }
      }
    }
  }
}

TEST(ExplorationMapLaws, TheChangeLogReplaysTheMap) {
  RandomStream rng(7, StreamKind::kController, 98);
  ExplorationMap map;
  const MapGrid grid = map.grid();
  std::vector<S> replay(grid.cell_count(), S::kUnknown);
  for (int op = 0; op < 3000; ++op) {
    const CellIndex cell = random_cell(rng);
    const S value = rng.bernoulli(0.3) ? S::kOccupied : S::kFree;
    if (rng.bernoulli(0.5))
      map.set(cell, value);
    else
      map.merge(cell, value);
    for (const CellChange& change : map.changes()) {
      ASSERT_NE(change.before, change.after);
      ASSERT_EQ(replay[grid.linear(change.cell)], change.before);
      replay[grid.linear(change.cell)] = change.after;
    }
    map.clear_changes();
  }
  for (int cx = 0; cx < grid.size(); ++cx)
    for (int cy = 0; cy < grid.size(); ++cy) {
      const CellIndex cell{cx, cy};
      ASSERT_EQ(replay[grid.linear(cell)], map.status(cell));
    }
  std::vector<S> statuses(grid.cell_count());
  map.copy_statuses(statuses);
  EXPECT_EQ(statuses, replay);
}

TEST(ExplorationMapLaws, LargeMapsAgreeWithBruteForceAcrossTiles) {
  // Maps of 2 x 2 and 5 x 5 tiles (81 and 301 cells a side), filled the way a robot fills them:
  // clusters of updates around a few places, some of them on tile edges, the rest Unknown. Every
  // index and every distance must be the brute-force one, also between tiles and far from any
  // frontier, and the map stores only the tiles it touched.
  for (const int offset : {40, 150}) {
    const MapGrid grid(offset);
    for (std::uint64_t trial = 0; trial < 3; ++trial) {
      RandomStream rng(trial, StreamKind::kController, 90 + static_cast<std::uint64_t>(offset));
      ExplorationMap map(grid);
      EXPECT_EQ(map.tiles_in_use(), 0U);
      const std::vector<CellIndex> places = {{63, 63}, {64, 10}, random_cell(rng, grid), random_cell(rng, grid)};
      for (int op = 0; op < 1200; ++op) {
        const CellIndex cell = nearby_cell(rng, grid, places[static_cast<std::size_t>(op) % places.size()], 6);
        const S value = rng.bernoulli(0.25) ? S::kOccupied : S::kFree;
        if (rng.bernoulli(0.5))
          map.set(cell, value);
        else
          map.merge(cell, value);
      }
      expect_indexes_consistent(map);
      // A tile is stored once a cell in it is no longer Unknown (cells never become Unknown again).
      std::set<std::pair<int, int>> touched;
      for (int cx = 0; cx < grid.size(); ++cx)
        for (int cy = 0; cy < grid.size(); ++cy)
          if (map.status({cx, cy}) != S::kUnknown)
            touched.insert({cx / ExplorationMap::kTileSide, cy / ExplorationMap::kTileSide});
      EXPECT_EQ(map.tiles_in_use(), touched.size());
      if (offset == 150) {
        EXPECT_LT(map.tiles_in_use(), 25U / 2);
      }
      for (int q = 0; q < 30; ++q) {
        const CellIndex from = q % 2 == 0 ? random_cell(rng, grid) : nearby_cell(rng, grid, places[0], 12);
        ASSERT_EQ(map.frontier_distance(from), brute_frontier_distance(map, from)) << from.cx << "," << from.cy;
        ASSERT_EQ(map.frontier_path_distance(from), brute_path_distance(map, from)) << from.cx << "," << from.cy;
        const auto around = map.frontier_distances_around(from);
        for (std::size_t k = 0; k < kCandidateCount; ++k) {
          const CellIndex candidate = candidate_cell(from, k);
          ASSERT_EQ(around[k], grid.contains(candidate) ? map.frontier_distance(candidate) : DBL_MAX) << k;
        }
      }
    }
  }
}

TEST(ExplorationMap, ACopyOwnsItsTiles) {
  ExplorationMap map(MapGrid(100));
  map.set({70, 70}, S::kFree);
  ExplorationMap copy = map;
  copy.set({10, 10}, S::kOccupied);
  map.set({70, 71}, S::kOccupied);
  EXPECT_EQ(copy.status({70, 70}), S::kFree);
  EXPECT_EQ(copy.status({70, 71}), S::kFrontier);
  EXPECT_EQ(map.status({10, 10}), S::kUnknown);
  EXPECT_EQ(copy.known_count(), 2);
  EXPECT_EQ(map.known_count(), 2);
  copy = map;
  EXPECT_EQ(copy.status({10, 10}), S::kUnknown);
  EXPECT_EQ(copy.status({70, 71}), S::kOccupied);
}

TEST(ExplorationMapLaws, RemoteUpdatesNeverOverwriteLocalKnowledge) {
  RandomStream rng(3, StreamKind::kController, 97);
  ExplorationMap map;
  for (int op = 0; op < 3000; ++op) {
    const CellIndex cell = random_cell(rng);
    const S value = rng.bernoulli(0.5) ? S::kOccupied : S::kFree;
    if (rng.bernoulli(0.3)) {
      map.set(cell, value);
    } else {
      const S before = map.status(cell);
      const bool applied = map.merge(cell, value);
      ASSERT_EQ(applied, !is_known(before));
      ASSERT_EQ(map.status(cell), is_known(before) ? before : value);
    }
  }
}

TEST(ExplorationMapLaws, WithoutObstaclesPathDistanceIsChebyshevDistance) {
  RandomStream rng(5, StreamKind::kController, 96);
  ExplorationMap map;
  for (int op = 0; op < 40; ++op) map.set(random_cell(rng), S::kFree);
  for (int q = 0; q < 200; ++q) {
    const CellIndex from = random_cell(rng);
    ASSERT_EQ(map.frontier_path_distance(from), map.frontier_distance(from));
  }
}

}  // namespace
}  // namespace mcswarm
