// configs/swarm-1000.toml is the paper's experiment scaled to 1000 robots by scaled_for_swarm
// (world/arena_generator.hpp), and its arenas can be generated.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

ExperimentConfig swarm_config() { return parse_config(read_config_file(MCSWARM_SOURCE_DIR "/configs/swarm-1000.toml")); }

TEST(SwarmConfig, IsThePaperArenaScaledTo1000Robots) {
  const ExperimentConfig config = swarm_config();
  const ArenaGeneratorSettings expected = scaled_for_swarm(ArenaGeneratorSettings{}, 1000);
  const ArenaGeneratorSettings& arena = config.arena;
  EXPECT_EQ(arena.robot_count, expected.robot_count);
  EXPECT_EQ(arena.half_extent, expected.half_extent);
  EXPECT_EQ(arena.cluster_centre_limit, expected.cluster_centre_limit);
  EXPECT_EQ(arena.robot_offset_limit, expected.robot_offset_limit);
  EXPECT_EQ(arena.robot_retry_offset_limit, expected.robot_retry_offset_limit);
  EXPECT_EQ(arena.min_robot_spacing, expected.min_robot_spacing);
  EXPECT_EQ(arena.max_robot_retries, expected.max_robot_retries);
  EXPECT_EQ(arena.obstacle_centre_limit, expected.obstacle_centre_limit);
  EXPECT_EQ(arena.obstacle_gap, expected.obstacle_gap);
  EXPECT_EQ(arena.obstacle_max_redraws, expected.obstacle_max_redraws);
  EXPECT_EQ(arena.wall_thickness, expected.wall_thickness);
  ASSERT_EQ(arena.obstacle_groups.size(), expected.obstacle_groups.size());
  for (std::size_t g = 0; g < expected.obstacle_groups.size(); ++g) {
    const ObstacleGroupSettings& group = arena.obstacle_groups[g];
    const ObstacleGroupSettings& want = expected.obstacle_groups[g];
    EXPECT_EQ(group.id_prefix, want.id_prefix);
    EXPECT_EQ(group.shape, want.shape);
    EXPECT_EQ(group.size, want.size);
    EXPECT_EQ(group.radius, want.radius);
    EXPECT_EQ(group.min_count, want.min_count);
    EXPECT_EQ(group.max_count, want.max_count);
  }
  // The rest is the paper's: the duration, the link, the mixed-criticality MAC and the policy.
  const ExperimentConfig paper = parse_config(builtin_config_source());
  EXPECT_EQ(config.duration, paper.duration);
  EXPECT_EQ(link_k(config.link), link_k(paper.link));
  EXPECT_TRUE(std::holds_alternative<MixedCriticalitySettings>(config.mac));
  EXPECT_TRUE(std::holds_alternative<MixedCriticalityCohesion>(config.cohesion));
}

TEST(SwarmConfig, ArenasHaveAThousandRobotsInsideTheWalls) {
  const ExperimentConfig config = swarm_config();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Arena arena = generate_arena(seed, config.arena);
    ASSERT_EQ(arena.robots.size(), 1000u) << "seed " << seed;
    for (const RobotStart& robot : arena.robots) {
      ASSERT_LT(std::fabs(robot.position.x), arena.half_extent);
      ASSERT_LT(std::fabs(robot.position.y), arena.half_extent);
    }
    // Some obstacles are skipped where the field is crowded, but most groups' draws fit.
    EXPECT_GT(arena.obstacles.size(), 500u) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mcswarm
