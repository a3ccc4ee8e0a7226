// Tests of app/target_selection: hand-computed score vectors, one per term, plus ties and the
// degenerate cases of the reference (NaN centroid, no frontier, off-grid and blacklisted cells).
//
// Most tests use one base situation: the robot stands exactly on the centre (0, 0) of its goal cell
// (30, 30), heading +x, coming from a far-away cell, and only (30, 30) is Free, so its eight
// neighbours are frontiers. Candidate k is (29 + k / 3, 29 + k % 3). Base scores:
//   term:          diagonal  status  alignment (x of centre)  frontier distance   total
//   k0 (29,29)       -1       +10      -0.1                      0                 8.9
//   k1 (29,30)        0       +10      -0.1                      0                 9.9
//   k2 (29,31)       -1       +10      -0.1                      0                 8.9
//   k3 (30,29)        0       +10       0                        0                10
//   k4 (30,30)        0 (dwell -0/10)   0   (Free)               1 (the ring)     -1
//   k5 (30,31)        0       +10       0                        0                10
//   k6 (31,29)       -1       +10      +0.1                      0                 9.1
//   k7 (31,30)        0       +10      +0.1                      0                10.1   <- best
//   k8 (31,31)       -1       +10      +0.1                      0                 9.1
#include "mcswarm/app/target_selection.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cstdint>
#include <cmath>
#include <map>
#include <numbers>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

using S = CellStatus;

class TargetSelection : public ::testing::Test {
 protected:
  TargetSelection() { map.set(goal, S::kFree); }

  TargetChoice choose() const {
    return choose_target({map, goal, prev, bad, others, pose, goal_stuck, cohesion, settings});
  }
  void add_robot(int id, CellIndex current, CellIndex target) { others.update({NodeId(static_cast<std::uint16_t>(id)), current, target}); }

  ExplorationMap map;
  CellIndex goal{30, 30};
  CellIndex prev{10, 10};
  CellSet bad;
  KnownRobots others;
  Pose pose{{0.0, 0.0}, 0.0};
  int goal_stuck = 0;
  std::optional<double> cohesion;
  ExplorerSettings settings;
};

TEST_F(TargetSelection, BaseScoresDiagonalUnexploredAlignmentAndFrontier) {
  const TargetChoice choice = choose();
  const std::array<double, 9> expected{8.9, 9.9, 8.9, 10.0, -1.0, 10.0, 9.1, 10.1, 9.1};
  for (std::size_t k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(choice.scores[k], expected[k]) << "candidate " << k;
  EXPECT_EQ(choice.index, 7u);
  EXPECT_EQ(choice.cell, (CellIndex{31, 30}));
}

TEST_F(TargetSelection, OccupiedCandidateLosesAThousandAndTiesGoToTheLowestIndex) {
  map.set({31, 30}, S::kOccupied);
  const TargetChoice choice = choose();
  // k7: 0 - 1000 (Occupied) + 0.1 (ahead) - 1 (no longer a frontier; (31,29) is 1 away) = -1000.9.
  EXPECT_DOUBLE_EQ(choice.scores[7], -1000.9);
  // Best is now 10, shared exactly by k3 (30,29) and k5 (30,31): the first one wins.
  EXPECT_EQ(choice.scores[3], choice.scores[5]);
  EXPECT_EQ(choice.index, 3u);
}

TEST_F(TargetSelection, PreviousCellCostsOne) {
  prev = {31, 30};
  const TargetChoice choice = choose();
  EXPECT_DOUBLE_EQ(choice.scores[7], 9.1);  // 10.1 - 1
  EXPECT_EQ(choice.index, 3u);              // 10, tied with k5
}

TEST_F(TargetSelection, DwellCostsGoalStuckOverTen) {
  goal_stuck = 7;
  EXPECT_DOUBLE_EQ(choose().scores[4], -1.7);  // -7/10 - 1 (frontier distance)
  prev = goal;                                 // from the second stay on, the goal is also prev
  EXPECT_DOUBLE_EQ(choose().scores[4], -2.7);  // -0.7 - 1 - 1
  goal_stuck = 0;
  EXPECT_DOUBLE_EQ(choose().scores[4], -2.0);  // the first stay: only prev and the frontier term
}

TEST_F(TargetSelection, SeparationAddsUpOverRobotsByChebyshevDistance) {
  add_robot(1, {40, 40}, {31, 30});  // A
  add_robot(2, {40, 40}, {33, 30});  // B
  add_robot(3, {40, 40}, {36, 30});  // C
  const TargetChoice choice = choose();
  // k7 (31,30): A at D=0 (-40000), B at D=2 (-10000), C at D=5 (-0.25): 10.1 - 50000.25.
  EXPECT_DOUBLE_EQ(choice.scores[7], 10.1 - 50000.25);
  // k4 (30,30): A D=1 (-20000), B D=3 (-4), C D=6 (-0.1): -1 - 20004.1.
  EXPECT_DOUBLE_EQ(choice.scores[4], -1.0 - 20004.1);
  // k1 (29,30): A D=2 (-10000), B D=4 (-1), C D=7 (nothing): 9.9 - 10001.
  EXPECT_DOUBLE_EQ(choice.scores[1], 9.9 - 10001.0);
  // k0 (29,29): A D=2, B D=4, C D=7: 8.9 - 10001.
  EXPECT_DOUBLE_EQ(choice.scores[0], 8.9 - 10001.0);
  EXPECT_EQ(choice.index, 1u);
}

TEST_F(TargetSelection, PaperSeparationWeightsAreTenTimesLarger) {
  settings.separation = kPaperSeparation;
  add_robot(1, {40, 40}, {31, 30});
  add_robot(2, {40, 40}, {33, 30});
  // k7: A D=0 (-400000), B D=2 (-100000).
  EXPECT_DOUBLE_EQ(choose().scores[7], 10.1 - 500000.0);
}

TEST_F(TargetSelection, ConstantCohesionCostsEightDCubed) {
  add_robot(1, {20, 30}, {40, 30});  // target centre (1, 0), 9+ cells away: no separation
  cohesion = 8.0;
  const TargetChoice choice = choose();
  // Centroid (1, 0). k7 centre (0.1, 0): d = 0.9, 8 * 0.729 = 5.832 -> 10.1 - 5.832 = 4.268.
  EXPECT_NEAR(choice.scores[7], 4.268, 1e-12);
  // k1 centre (-0.1, 0): d = 1.1, 8 * 1.331 = 10.648 -> 9.9 - 10.648 = -0.748.
  EXPECT_NEAR(choice.scores[1], -0.748, 1e-12);
  // k4 centre (0, 0): d = 1 -> -1 - 8 = -9.
  EXPECT_NEAR(choice.scores[4], -9.0, 1e-12);
  EXPECT_EQ(choice.index, 7u);
}

TEST_F(TargetSelection, HalfCohesionCostsDCubed) {
  add_robot(1, {20, 30}, {40, 30});
  cohesion = 1.0;
  EXPECT_NEAR(choose().scores[7], 10.1 - 0.729, 1e-12);  // 8 (0.9 / 2)^3 = 0.9^3
}

TEST_F(TargetSelection, CentroidIsTheMeanOfTheOtherRobotsTargets) {
  add_robot(1, {20, 30}, {40, 30});  // target centre (1, 0)
  add_robot(2, {20, 30}, {30, 40});  // target centre (0, 1)
  cohesion = 8.0;
  // Centroid (0.5, 0.5); k4 at (0, 0): d = sqrt(0.5), 8 d^3 = 8 * 0.5 * sqrt(0.5) = 2.8284271...
  EXPECT_NEAR(choose().scores[4], -1.0 - 4.0 * std::sqrt(0.5), 1e-12);
}

TEST_F(TargetSelection, CentroidFromPositionsIsThePaperOption) {
  add_robot(1, {20, 30}, {40, 30});  // current cell centre (-1, 0), target centre (1, 0)
  cohesion = 8.0;
  settings.centroid = CentroidSource::kPositions;
  const TargetChoice choice = choose();
  // Centroid (-1, 0). k1 (-0.1, 0): d = 0.9 -> 9.9 - 5.832 = 4.068; k7 (0.1, 0): d = 1.1 -> 10.1 - 10.648.
  EXPECT_NEAR(choice.scores[1], 4.068, 1e-12);
  EXPECT_NEAR(choice.scores[7], -0.548, 1e-12);
  EXPECT_EQ(choice.index, 1u);
}

TEST_F(TargetSelection, AlignmentIsTheDotProductWithTheHeading) {
  pose.yaw = std::numbers::pi / 2;  // heading +y
  const TargetChoice choice = choose();
  EXPECT_NEAR(choice.scores[5], 10.1, 1e-12);  // (30,31) ahead: centre (0, 0.1)
  EXPECT_NEAR(choice.scores[3], 9.9, 1e-12);   // behind
  EXPECT_NEAR(choice.scores[7], 10.0, 1e-12);  // to the side: cos(pi/2) ~ 6e-17
  EXPECT_EQ(choice.index, 5u);
  // Off-centre position: the vector runs from the robot, not from the goal centre.
  pose = {{0.004, -0.003}, 0.0};
  EXPECT_NEAR(choose().scores[7], 10.0 + (0.1 - 0.004), 1e-12);
}

TEST_F(TargetSelection, FrontierDistanceAttracts) {
  // Free block 28..32 x 28..32: the frontiers are the ring at Chebyshev distance 3 from (30, 30).
  for (int cx = 28; cx <= 32; ++cx)
    for (int cy = 28; cy <= 32; ++cy) map.set({cx, cy}, S::kFree);
  const TargetChoice choice = choose();
  // Every candidate is Free now. Distances to the ring: 2 for the eight neighbours, 3 for (30, 30).
  const std::array<double, 9> expected{-1 - 0.1 - 2, -0.1 - 2, -1 - 0.1 - 2, -2, -3, -2, -1 + 0.1 - 2, 0.1 - 2,
                                       -1 + 0.1 - 2};
  for (std::size_t k = 0; k < 9; ++k) EXPECT_DOUBLE_EQ(choice.scores[k], expected[k]) << "candidate " << k;
  EXPECT_EQ(choice.index, 7u);
}

TEST_F(TargetSelection, PathFrontierDistanceIsThePaperOption) {
  for (int cx = 28; cx <= 32; ++cx)
    for (int cy = 28; cy <= 32; ++cy) map.set({cx, cy}, S::kFree);
  for (int cy = 28; cy <= 32; ++cy) map.set({32, cy}, S::kOccupied);  // wall between k7 and column 33
  EXPECT_DOUBLE_EQ(choose().scores[7], 0.1 - 2);  // Chebyshev ignores the wall
  settings.frontier_distance = FrontierDistance::kPath;
  const TargetChoice choice = choose();
  // From (31, 30) the path goes (31,29), (31,28), (31,27): 3 steps.
  EXPECT_DOUBLE_EQ(choice.scores[7], 0.1 - 3);
  EXPECT_EQ(choice.index, 3u);  // (30, 29): 2 steps to row 27, score -2, tied with k5
}

TEST_F(TargetSelection, OffGridAndBlacklistedCandidatesScoreMinusDblMax) {
  goal = {0, 30};
  prev = goal;
  map.set(goal, S::kFree);
  bad.insert({1, 31});
  const TargetChoice choice = choose();
  for (std::size_t k : {0u, 1u, 2u, 8u}) EXPECT_EQ(choice.scores[k], -DBL_MAX) << "candidate " << k;
  EXPECT_GT(choice.scores[7], -DBL_MAX);
  EXPECT_EQ(choice.index, 7u);  // (1, 30), ahead
}

TEST_F(TargetSelection, NanCentroidMakesCandidateZeroWin) {
  cohesion = 8.0;  // nobody known: the centroid is 0/0
  TargetChoice choice = choose();
  for (std::size_t k = 0; k < 9; ++k) EXPECT_TRUE(std::isnan(choice.scores[k])) << "candidate " << k;
  EXPECT_EQ(choice.index, 0u);
  // Even when candidate 0 is blacklisted (-DBL_MAX is not less than NaN either) or off the grid.
  bad.insert({29, 29});
  choice = choose();
  EXPECT_EQ(choice.scores[0], -DBL_MAX);
  EXPECT_EQ(choice.index, 0u);
  goal = {0, 0};
  map.set(goal, S::kFree);
  choice = choose();
  EXPECT_EQ(choice.index, 0u);
  EXPECT_EQ(choice.cell, (CellIndex{-1, -1}));
}

TEST_F(TargetSelection, SkippingCohesionWithoutOthersIsThePaperLikeOption) {
  cohesion = 8.0;
  settings.empty_centroid = EmptyCentroid::kSkipCohesion;
  const TargetChoice choice = choose();
  EXPECT_DOUBLE_EQ(choice.scores[7], 10.1);  // as without cohesion
  EXPECT_EQ(choice.index, 7u);
  add_robot(1, {20, 30}, {40, 30});  // with someone known the term is back
  EXPECT_NEAR(choose().scores[7], 4.268, 1e-12);
}

TEST_F(TargetSelection, NoCohesionIgnoresTheUndefinedCentroid) {
  const TargetChoice choice = choose();  // cohesion off, nobody known
  for (double score : choice.scores) EXPECT_FALSE(std::isnan(score));
}

TEST_F(TargetSelection, NoFrontierMakesEveryValidCandidateMinusDblMaxAndCandidateZeroWins) {
  ExplorationMap empty;
  empty.set({29, 29}, S::kOccupied);  // candidate 0 is even Occupied
  const TargetChoice choice = choose_target({empty, goal, prev, bad, others, pose, goal_stuck, cohesion, settings});
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(choice.scores[k], -DBL_MAX) << "candidate " << k;
  EXPECT_EQ(choice.index, 0u);
}

TEST_F(TargetSelection, UnreachableFrontiersActLikeNoFrontierWithThePathOption) {
  settings.frontier_distance = FrontierDistance::kPath;
  // All nine candidates Free, fenced in by Occupied cells at Chebyshev distance 2 (which removes
  // the frontiers the Free cells created there); the only frontiers left are far outside the fence.
  for (std::size_t k = 0; k < 9; ++k) map.set(candidate_cell(goal, k), S::kFree);
  for (int d = -2; d <= 2; ++d) {
    map.set({30 + d, 28}, S::kOccupied);
    map.set({30 + d, 32}, S::kOccupied);
    map.set({28, 30 + d}, S::kOccupied);
    map.set({32, 30 + d}, S::kOccupied);
  }
  map.set({50, 50}, S::kFree);
  const TargetChoice choice = choose();
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(choice.scores[k], -DBL_MAX) << "candidate " << k;
  EXPECT_EQ(choice.index, 0u);
}

// A robot's decisions reusing its last pass over the known robots (TargetInputs::last_pass) choose
// exactly what fresh passes choose, through changes of every kind the pass depends on: robots heard
// of for the first time, robots that moved, repeats of what a robot already said (the pass is
// reused), a new goal, and cohesion switching on and off (as the mixed policy's does).
TEST_F(TargetSelection, ReusingTheLastPassChoosesWhatAFreshPassChooses) {
  KnownRobotsPass last_pass;
  const auto choose_reusing = [&] {
    return choose_target({map, goal, prev, bad, others, pose, goal_stuck, cohesion, settings, &last_pass});
  };
  int reused = 0;
  for (int step = 0; step < 400; ++step) {
    switch (step % 7) {
      case 0: add_robot(step % 13, {30, 30}, {29 + step % 5, 28 + step % 6}); break;  // new or moved
      case 1: cohesion = cohesion ? std::nullopt : std::optional<double>(8.0); break;
      case 2: goal = CellIndex{29 + step % 3, 30}; break;
      case 3: add_robot(step % 13, {30, 30}, {60 - step % 40, 5}); break;  // far away
      default: {  // a repeat of what robot 0 last said, if it is known: changes nothing
        if (const KnownRobot* robot = others.find(NodeId(0))) others.update(*robot);
        break;
      }
    }
    const std::uint64_t version_before = last_pass.version;
    const bool could_reuse = last_pass.valid && version_before == others.version() && last_pass.goal == goal &&
                             (!cohesion || last_pass.with_sum);
    const TargetChoice reusing = choose_reusing();
    const TargetChoice fresh = choose();
    reused += could_reuse ? 1 : 0;
    ASSERT_EQ(reusing.index, fresh.index) << "step " << step;
    for (std::size_t k = 0; k < 9; ++k) {
      // Bit for bit: NaN scores (cohesion with nobody known) compare unequal, so compare the bits.
      ASSERT_EQ(std::bit_cast<std::uint64_t>(reusing.scores[k]), std::bit_cast<std::uint64_t>(fresh.scores[k]))
          << "step " << step << " candidate " << k;
    }
    EXPECT_EQ(last_pass.version, others.version());
    EXPECT_EQ(last_pass.goal, goal);
  }
  EXPECT_GT(reused, 100);  // the repeats of the default case left the table as it was
}

// The pass is remade when the table changed, and a stale one would choose differently: a robot
// heading for the base winner (31, 30) pushes the choice elsewhere.
TEST_F(TargetSelection, ALastPassIsNotReusedAfterTheKnownRobotsChanged) {
  KnownRobotsPass last_pass;
  const auto choose_reusing = [&] {
    return choose_target({map, goal, prev, bad, others, pose, goal_stuck, cohesion, settings, &last_pass});
  };
  add_robot(4, {50, 50}, {50, 50});
  EXPECT_EQ(choose_reusing().index, 7u);
  add_robot(4, {31, 30}, {31, 30});
  EXPECT_NE(choose_reusing().index, 7u);
  EXPECT_EQ(choose_reusing().index, choose().index);
}

TEST(KnownRobots, TheVersionChangesWithTheEntriesOnly) {
  KnownRobots robots;
  const std::uint64_t empty = robots.version();
  robots.update({NodeId(5), {1, 1}, {2, 2}});
  const std::uint64_t one = robots.version();
  EXPECT_NE(one, empty);
  robots.update({NodeId(5), {1, 1}, {2, 2}});  // says the same again
  EXPECT_EQ(robots.version(), one);
  robots.update({NodeId(5), {1, 1}, {2, 3}});  // a new target
  EXPECT_NE(robots.version(), one);
}

TEST(KnownRobots, KeepsOneEntryPerIdSortedAndOverwrites) {
  KnownRobots robots;
  robots.update({NodeId(5), {1, 1}, {2, 2}});
  robots.update({NodeId(2), {3, 3}, {4, 4}});
  robots.update({NodeId(9), {5, 5}, {6, 6}});
  robots.update({NodeId(5), {7, 7}, {8, 8}});
  ASSERT_EQ(robots.size(), 3u);
  EXPECT_EQ(robots.entries()[0].id, NodeId(2));
  EXPECT_EQ(robots.entries()[1], (KnownRobot{NodeId(5), {7, 7}, {8, 8}}));
  EXPECT_EQ(robots.entries()[2].id, NodeId(9));
  ASSERT_NE(robots.find(NodeId(9)), nullptr);
  EXPECT_EQ(robots.find(NodeId(9))->target, (CellIndex{6, 6}));
  EXPECT_EQ(robots.find(NodeId(1)), nullptr);
}

TEST(KnownRobots, HoldsAsManyRobotsAsASwarmHas) {
  KnownRobots robots;
  for (std::uint16_t i = 1024; i-- > 0;) robots.update({NodeId(i), {0, 0}, {0, 0}});  // heard in reverse order
  ASSERT_EQ(robots.size(), 1024U);
  for (std::uint16_t i = 0; i < 1024; ++i) ASSERT_EQ(robots.entries()[i].id, NodeId(i));
  robots.update({NodeId(3), {1, 1}, {2, 2}});  // an update of a known one
  EXPECT_EQ(robots.size(), 1024U);
  EXPECT_EQ(robots.find(NodeId(3))->target, (CellIndex{2, 2}));
}

TEST(KnownRobots, AgreesWithAMapOverRandomUpdates) {
  // Robots heard of in a random order, often again with the same or a new message: the entries
  // are always those of a std::map by id, find() finds exactly them, and the version changes
  // exactly when an update changes the entries.
  RandomStream random(7, StreamKind::kController);
  KnownRobots robots;
  std::map<std::uint16_t, KnownRobot> expected;
  for (int step = 0; step < 20000; ++step) {
    const auto id = static_cast<std::uint16_t>(random.below(step < 10000 ? 300 : 1024));
    const KnownRobot robot{NodeId(id), {static_cast<int>(random.below(3)), 0}, {static_cast<int>(random.below(3)), 1}};
    const auto before = robots.version();
    const auto known = expected.find(id);
    const bool changes = known == expected.end() || known->second != robot;
    robots.update(robot);
    expected[id] = robot;
    ASSERT_EQ(robots.version() != before, changes) << "step " << step;
    if (step % 97 != 0) continue;
    ASSERT_EQ(robots.size(), expected.size());
    std::size_t k = 0;
    for (const auto& [expected_id, entry] : expected) ASSERT_EQ(robots.entries()[k++], entry);
    for (std::uint16_t probe = 0; probe < 1100; ++probe) {
      const KnownRobot* found = robots.find(NodeId(probe));
      const auto it = expected.find(probe);
      ASSERT_EQ(found != nullptr, it != expected.end()) << "id " << probe;
      if (found != nullptr) {
        ASSERT_EQ(*found, it->second);
      }
    }
  }
}

TEST(CellSet, InsertAndContains) {
  CellSet set;
  EXPECT_TRUE(set.empty());
  EXPECT_FALSE(set.contains({3, 4}));
  set.insert({300, 4});
  set.insert({3, 4});
  set.insert({3, 4});
  EXPECT_EQ(set.size(), 2U);
  EXPECT_TRUE(set.contains({3, 4}));
  EXPECT_TRUE(set.contains({300, 4}));
  EXPECT_FALSE(set.contains({4, 3}));
}

}  // namespace
}  // namespace mcswarm
