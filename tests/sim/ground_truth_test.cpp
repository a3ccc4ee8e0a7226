// Tests of sim/ground_truth.cpp: which grid cells overlap walls and obstacles.
#include "mcswarm/sim/ground_truth.hpp"

#include <gtest/gtest.h>

#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

Arena empty_arena() {
  Arena arena;
  arena.walls = make_boundary_walls(3.0, 0.01);
  return arena;
}

TEST(GroundTruth, WallsBlockTheOuterRingOnly) {
  const GroundTruth truth(empty_arena());
  // Cell 0 spans x in [-3.05, -2.95] and holds the wall at x = -3 (thickness 0.01); cell 1 spans
  // [-2.95, -2.85], clear of the wall's inner face at -2.995.
  EXPECT_TRUE(truth.blocked({0, 30}));
  EXPECT_TRUE(truth.blocked({60, 30}));
  EXPECT_TRUE(truth.blocked({30, 0}));
  EXPECT_FALSE(truth.blocked({1, 30}));
  EXPECT_FALSE(truth.blocked({30, 30}));
  // 61 x 61 cells minus the ring of 4 * 60 cells.
  EXPECT_EQ(truth.free_cell_count(), 3721u - 240u);
}

TEST(GroundTruth, AxisAlignedBoxCoversTheCellsItTouches) {
  Arena arena = empty_arena();
  // A 0.2 m box centred at (0, 0): x in [-0.1, 0.1]. Cells 29..31 (centres -0.1..0.1) overlap it;
  // cell 28 spans [-0.25, -0.15] and does not. Cell 29 spans [-0.15, -0.05]: overlaps.
  arena.obstacles.emplace_back(Box{"b", {0.0, 0.0}, {0.2, 0.2}, 0});
  const GroundTruth truth(arena);
  EXPECT_TRUE(truth.blocked({30, 30}));
  EXPECT_TRUE(truth.blocked({29, 31}));
  EXPECT_TRUE(truth.blocked({31, 29}));
  EXPECT_FALSE(truth.blocked({28, 30}));
  EXPECT_FALSE(truth.blocked({30, 32}));
  EXPECT_EQ(truth.free_cell_count(), 3721u - 240u - 9u);
}

TEST(GroundTruth, YawedBoxUsesItsOwnAxes) {
  Arena arena = empty_arena();
  // A 0.2 m box at (0, 0) turned 45 degrees reaches 0.1 * sqrt(2) = 0.1414 m along the axes: it
  // enters cell (32, 30) (x from 0.15) ... no: 0.1414 < 0.15, so (32, 30) stays free, while the
  // diagonal cell (31, 31) (corner at 0.05, 0.05) overlaps, as its near corner lies inside the box.
  arena.obstacles.emplace_back(Box{"b", {0.0, 0.0}, {0.2, 0.2}, 45});
  const GroundTruth truth(arena);
  EXPECT_TRUE(truth.blocked({31, 31}));
  EXPECT_FALSE(truth.blocked({32, 30}));
  // The corner cell (32, 32) has its near corner at (0.15, 0.15), 0.212 m out along the diagonal,
  // while the box's edge lies 0.1 m from the centre along it: free.
  EXPECT_FALSE(truth.blocked({32, 32}));
}

TEST(GroundTruth, CylinderUsesTheClosestPointOfTheSquare) {
  Arena arena = empty_arena();
  // Radius 0.1 at (0, 0): cell (31, 30) spans x in [0.05, 0.15], closest point 0.05 away: blocked.
  // Cell (31, 31): closest corner (0.05, 0.05), 0.0707 away: blocked. Cell (32, 30): 0.15 away: free.
  arena.obstacles.emplace_back(Cylinder{"c", {0.0, 0.0}, 0.1});
  const GroundTruth truth(arena);
  EXPECT_TRUE(truth.blocked({31, 30}));
  EXPECT_TRUE(truth.blocked({31, 31}));
  EXPECT_FALSE(truth.blocked({32, 30}));
}

}  // namespace
}  // namespace mcswarm
