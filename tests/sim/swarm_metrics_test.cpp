// Tests of sim/swarm_metrics.cpp: union coverage and false Occupied marks from map change logs.
#include "mcswarm/sim/swarm_metrics.hpp"

#include <gtest/gtest.h>

#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

class SwarmMetricsTest : public ::testing::Test {
 protected:
  SwarmMetricsTest() : truth_(arena()), metrics_(truth_) {}
  static Arena arena() {
    Arena a;
    a.walls = make_boundary_walls(3.0, 0.01);
    a.obstacles.emplace_back(Box{"b", {0.0, 0.0}, {0.2, 0.2}, 0});  // blocks cells 29..31 x 29..31
    return a;
  }
  GroundTruth truth_;
  SwarmMetrics metrics_;
};

TEST_F(SwarmMetricsTest, UnionCountsEachTrulyFreeCellOnce) {
  const CellChange robot_a{{10, 10}, CellStatus::kFrontier, CellStatus::kFree};
  const CellChange robot_b{{10, 10}, CellStatus::kUnknown, CellStatus::kFree};
  metrics_.absorb(std::span(&robot_a, 1));
  metrics_.absorb(std::span(&robot_b, 1));
  EXPECT_EQ(metrics_.union_free_cells(), 1u);
  // A Free mark on a blocked cell (the obstacle) is not part of the union of truly free cells.
  const CellChange on_box{{30, 30}, CellStatus::kUnknown, CellStatus::kFree};
  metrics_.absorb(std::span(&on_box, 1));
  EXPECT_EQ(metrics_.union_free_cells(), 1u);
  // One robot overwrites its Free with Occupied: the other still has it Free.
  const CellChange a_occupied{{10, 10}, CellStatus::kFree, CellStatus::kOccupied};
  metrics_.absorb(std::span(&a_occupied, 1));
  EXPECT_EQ(metrics_.union_free_cells(), 1u);
  const CellChange b_occupied{{10, 10}, CellStatus::kFree, CellStatus::kOccupied};
  metrics_.absorb(std::span(&b_occupied, 1));
  EXPECT_EQ(metrics_.union_free_cells(), 0u);
}

TEST_F(SwarmMetricsTest, FalseOccupiedOnlyOnCellsWithoutObstacles) {
  const CellChange changes[] = {
      {{10, 10}, CellStatus::kUnknown, CellStatus::kOccupied},  // false: nothing there
      {{30, 30}, CellStatus::kUnknown, CellStatus::kOccupied},  // true: the box
      {{0, 30}, CellStatus::kFrontier, CellStatus::kOccupied},  // true: the wall
      {{12, 10}, CellStatus::kFrontier, CellStatus::kFree},
      {{12, 10}, CellStatus::kFree, CellStatus::kOccupied},     // false
  };
  metrics_.absorb(changes);
  EXPECT_EQ(metrics_.false_occupied(), 2u);
  const CellChange cleared{{10, 10}, CellStatus::kOccupied, CellStatus::kFree};  // an arrival overrides it
  metrics_.absorb(std::span(&cleared, 1));
  EXPECT_EQ(metrics_.false_occupied(), 1u);
}

}  // namespace
}  // namespace mcswarm
