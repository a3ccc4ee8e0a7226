// Tests of scaled_for_swarm (world/arena_generator.hpp): arenas that grow with the swarm at the
// paper's density.
#include <gtest/gtest.h>

#include <cmath>

#include "mcswarm/core/error.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

TEST(ArenaScaling, ThePaperSwarmKeepsThePaperSettings) {
  const ArenaGeneratorSettings paper;
  const ArenaGeneratorSettings same = scaled_for_swarm(paper, paper.robot_count);
  EXPECT_EQ(same.half_extent, paper.half_extent);
  EXPECT_EQ(same.cluster_centre_limit, paper.cluster_centre_limit);
  EXPECT_EQ(same.obstacle_centre_limit, paper.obstacle_centre_limit);
  for (std::size_t g = 0; g < paper.obstacle_groups.size(); ++g) {
    EXPECT_EQ(same.obstacle_groups[g].min_count, paper.obstacle_groups[g].min_count);
    EXPECT_EQ(same.obstacle_groups[g].max_count, paper.obstacle_groups[g].max_count);
  }
}

TEST(ArenaScaling, FourTimesTheRobotsDoubleTheLengthsAndQuadrupleTheCounts) {
  const ArenaGeneratorSettings paper;
  const ArenaGeneratorSettings scaled = scaled_for_swarm(paper, 40);
  EXPECT_EQ(scaled.robot_count, 40);
  EXPECT_DOUBLE_EQ(scaled.half_extent, 6.0);
  EXPECT_DOUBLE_EQ(scaled.cluster_centre_limit, 4.0);
  EXPECT_DOUBLE_EQ(scaled.robot_offset_limit, 1.6);
  EXPECT_DOUBLE_EQ(scaled.robot_retry_offset_limit, 1.8);
  EXPECT_DOUBLE_EQ(scaled.obstacle_centre_limit, 4.2);
  // Sizes of things are not scaled.
  EXPECT_EQ(scaled.min_robot_spacing, paper.min_robot_spacing);
  EXPECT_EQ(scaled.obstacle_gap, paper.obstacle_gap);
  EXPECT_EQ(scaled.wall_thickness, paper.wall_thickness);
  ASSERT_EQ(scaled.obstacle_groups.size(), paper.obstacle_groups.size());
  for (std::size_t g = 0; g < paper.obstacle_groups.size(); ++g) {
    EXPECT_EQ(scaled.obstacle_groups[g].min_count, 4 * paper.obstacle_groups[g].min_count);
    EXPECT_EQ(scaled.obstacle_groups[g].max_count, 4 * paper.obstacle_groups[g].max_count);
    EXPECT_EQ(scaled.obstacle_groups[g].size, paper.obstacle_groups[g].size);
    EXPECT_EQ(scaled.obstacle_groups[g].radius, paper.obstacle_groups[g].radius);
  }
}

TEST(ArenaScaling, CountsRoundToTheNearestInteger) {
  const ArenaGeneratorSettings scaled = scaled_for_swarm(ArenaGeneratorSettings{}, 25);  // 2.5 times the area
  EXPECT_EQ(scaled.obstacle_groups[0].min_count, 3);   // 1 x 2.5 = 2.5 rounds away from zero
  EXPECT_EQ(scaled.obstacle_groups[0].max_count, 10);  // 4 x 2.5
  EXPECT_EQ(scaled.obstacle_groups[1].max_count, 15);  // 6 x 2.5
}

TEST(ArenaScaling, ScaledArenasHaveThePaperDensity) {
  // Robots and obstacles per square metre of arena stay those of the paper's settings, on average
  // over seeds (the counts are random).
  const ArenaGeneratorSettings paper;
  const ArenaGeneratorSettings scaled = scaled_for_swarm(paper, 250);
  const auto obstacles_per_square_metre = [](const ArenaGeneratorSettings& settings, int seeds) {
    double obstacles = 0.0;
    for (int seed = 1; seed <= seeds; ++seed)
      obstacles += static_cast<double>(generate_arena(static_cast<std::uint64_t>(seed), settings).obstacles.size());
    const double side = 2.0 * settings.half_extent;
    return obstacles / seeds / (side * side);
  };
  const Arena arena = generate_arena(1, scaled);
  ASSERT_EQ(arena.robots.size(), 250u);
  for (const RobotStart& robot : arena.robots) {
    EXPECT_LT(std::fabs(robot.position.x), scaled.half_extent);
    EXPECT_LT(std::fabs(robot.position.y), scaled.half_extent);
  }
  const double paper_density = obstacles_per_square_metre(paper, 100);
  const double scaled_density = obstacles_per_square_metre(scaled, 10);
  EXPECT_NEAR(scaled_density / paper_density, 1.0, 0.15);
}

TEST(ArenaScaling, ANonPositiveRobotCountIsAnError) {
  EXPECT_THROW((void)scaled_for_swarm(ArenaGeneratorSettings{}, 0), Error);
}

}  // namespace
}  // namespace mcswarm
