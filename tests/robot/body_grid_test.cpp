// Tests of robot/body_grid.hpp: the grid finds exactly the pairs that testing every pair finds,
// sorted, however the bodies move between queries and wherever they are (negative coordinates,
// cell boundaries, bodies on top of each other).
#include "mcswarm/robot/body_grid.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

std::vector<BodyPair> all_pairs_within(const std::vector<BodyState>& bodies, double limit) {
  std::vector<BodyPair> pairs;
  for (std::uint32_t i = 0; i < bodies.size(); ++i)
    for (std::uint32_t j = i + 1; j < bodies.size(); ++j)
      if (squared_norm(bodies[j].pose.position - bodies[i].pose.position) <= limit * limit) pairs.push_back({i, j});
  return pairs;
}

std::vector<BodyPair> grid_pairs_within(BodyGrid& grid, const std::vector<BodyState>& bodies, double limit) {
  std::vector<BodyPair> pairs;
  grid.find_pairs(
      bodies, limit,
      [&](std::size_t i, std::size_t j) {
        return squared_norm(bodies[j].pose.position - bodies[i].pose.position) <= limit * limit;
      },
      pairs);
  return pairs;
}

BodyState at(double x, double y) { return BodyState{.pose = {{x, y}, 0.0}, .velocity = {}, .angular_velocity = 0.0}; }

/// `bodies` plus enough bodies far from them and from each other that the grid is used (up to 16
/// bodies, every pair is asked about instead).
std::vector<BodyState> with_far_bodies(std::vector<BodyState> bodies) {
  for (int i = 0; i < 20; ++i) bodies.push_back(at(100.0 + 10.0 * i, -50.0));
  return bodies;
}

TEST(BodyGrid, FindsThePairsOfAllPairsTestingAsBodiesMove) {
  RandomStream random(stream_key(5, StreamKind::kController, 0));
  std::vector<BodyState> bodies;
  for (int i = 0; i < 400; ++i) bodies.push_back(at(random.uniform(-3.0, 3.0), random.uniform(-3.0, 3.0)));
  BodyGrid grid;
  std::size_t pairs_seen = 0;
  for (int query = 0; query < 50; ++query) {
    const std::vector<BodyPair> expected = all_pairs_within(bodies, 0.2);
    ASSERT_EQ(grid_pairs_within(grid, bodies, 0.2), expected) << "query " << query;
    pairs_seen += expected.size();
    // Random walks of up to 5 cm per query: bodies cross cells and the order has to be repaired.
    for (BodyState& body : bodies) body.pose.position += Vec2{random.uniform(-0.05, 0.05), random.uniform(-0.05, 0.05)};
  }
  EXPECT_GT(pairs_seen, 1000u);  // the test really had pairs to find
}

TEST(BodyGrid, PairsExactlyAtTheLimitAcrossCellBoundariesAreFound) {
  // Pairs exactly `limit` apart along either axis and diagonally, straddling cell boundaries at
  // multiples of the limit, on both sides of zero.
  const double limit = 0.25;
  const std::vector<BodyState> bodies = with_far_bodies(
      {at(-0.25, 0.0), at(0.0, 0.0), at(0.25, 0.0), at(0.0, 0.25), at(0.0, -0.25), at(0.5, 0.5), at(0.5, 0.5),
       at(-1.0, -1.0), at(-0.75, -1.0), at(0.1767766952966369, 0.1767766952966369)});
  BodyGrid grid;
  EXPECT_EQ(grid_pairs_within(grid, bodies, limit), all_pairs_within(bodies, limit));
  // A different limit on the same grid object sorts again from scratch.
  EXPECT_EQ(grid_pairs_within(grid, bodies, 0.6), all_pairs_within(bodies, 0.6));
}

TEST(BodyGrid, ASwarmThatGrowsOrShrinksIsSortedAgain) {
  BodyGrid grid;
  std::vector<BodyState> bodies = with_far_bodies({at(0.0, 0.0), at(0.1, 0.0)});
  EXPECT_EQ(grid_pairs_within(grid, bodies, 0.2), (std::vector<BodyPair>{{0, 1}}));
  bodies.push_back(at(0.05, 0.1));  // body 22
  EXPECT_EQ(grid_pairs_within(grid, bodies, 0.2), (std::vector<BodyPair>{{0, 1}, {0, 22}, {1, 22}}));
  bodies.resize(1);  // a single body: the all-pairs path
  EXPECT_TRUE(grid_pairs_within(grid, bodies, 0.2).empty());
  bodies = with_far_bodies({at(0.0, 0.0), at(0.0, 0.15)});  // and back to the grid
  EXPECT_EQ(grid_pairs_within(grid, bodies, 0.2), (std::vector<BodyPair>{{0, 1}}));
}

TEST(BodyGrid, AFewBodiesGiveTheSamePairsAsAllPairsTesting) {
  RandomStream random(stream_key(6, StreamKind::kController, 0));
  std::vector<BodyState> bodies;
  for (int i = 0; i < 10; ++i) bodies.push_back(at(random.uniform(-0.5, 0.5), random.uniform(-0.5, 0.5)));
  BodyGrid grid;
  const std::vector<BodyPair> expected = all_pairs_within(bodies, 0.3);
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(grid_pairs_within(grid, bodies, 0.3), expected);
}

}  // namespace
}  // namespace mcswarm
