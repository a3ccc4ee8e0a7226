// Tests of world/arena_generator.hpp: the port against the reference generator's own output for
// seeds 1..100 (tests/testdata/reference-arenas.json, written by the Python original), spot values
// from the reference behaviour (section 6), the walls, determinism and settings validation.
#include "mcswarm/world/arena_generator.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <string>
#include <variant>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

const nlohmann::json& reference_arenas() {
  static const nlohmann::json arenas = [] {
    const std::string path = MCSWARM_TESTDATA_DIR "/reference-arenas.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    return nlohmann::json::parse(in).at("arenas");
  }();
  return arenas;
}

const nlohmann::json& reference_arena(std::uint64_t seed) {
  for (const auto& entry : reference_arenas())
    if (entry.at("seed").get<std::uint64_t>() == seed) return entry;
  throw std::runtime_error("no reference arena for seed " + std::to_string(seed));
}

std::string id_of(const Obstacle& obstacle) {
  return std::visit([](const auto& o) { return o.id; }, obstacle);
}

void expect_same_arena(const Arena& a, const Arena& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.half_extent, b.half_extent);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].id, b.robots[i].id);
    EXPECT_EQ(a.robots[i].position, b.robots[i].position);
    EXPECT_EQ(a.robots[i].yaw_deg, b.robots[i].yaw_deg);
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    ASSERT_EQ(a.obstacles[i].index(), b.obstacles[i].index());
    if (const auto* box = std::get_if<Box>(&a.obstacles[i])) {
      const auto& other = std::get<Box>(b.obstacles[i]);
      EXPECT_EQ(box->id, other.id);
      EXPECT_EQ(box->centre, other.centre);
      EXPECT_EQ(box->size, other.size);
      EXPECT_EQ(box->yaw_deg, other.yaw_deg);
    } else {
      const auto& cylinder = std::get<Cylinder>(a.obstacles[i]);
      const auto& other = std::get<Cylinder>(b.obstacles[i]);
      EXPECT_EQ(cylinder.id, other.id);
      EXPECT_EQ(cylinder.centre, other.centre);
      EXPECT_EQ(cylinder.radius, other.radius);
    }
  }
}

// ---- the reference, seed by seed ------------------------------------------------------------

class ReferenceArena : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(ReferenceArena, MatchesTheReferenceGenerator) {
  const std::uint64_t seed = GetParam();
  const auto& expected = reference_arena(seed);
  const Arena arena = generate_arena(seed);
  EXPECT_EQ(arena.seed, seed);

  // Robots: the reference printed positions with %.15g, so they match to about 5e-15 m.
  const auto& robots = expected.at("robots");
  ASSERT_EQ(arena.robots.size(), robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    SCOPED_TRACE(robots[i].at("id").get<std::string>());
    EXPECT_EQ(fmt::format("node{}", arena.robots[i].id.value()), robots[i].at("id").get<std::string>());
    EXPECT_NEAR(arena.robots[i].position.x, robots[i].at("x").get<double>(), 1e-12);
    EXPECT_NEAR(arena.robots[i].position.y, robots[i].at("y").get<double>(), 1e-12);
    EXPECT_EQ(arena.robots[i].yaw_deg, robots[i].at("yaw_deg").get<int>());
  }

  // Obstacles: the reference wrote full-precision doubles, and the port reproduces them bit for bit.
  const auto& obstacles = expected.at("obstacles");
  ASSERT_EQ(arena.obstacles.size(), obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto& want = obstacles[i];
    SCOPED_TRACE(want.at("id").get<std::string>());
    EXPECT_EQ(id_of(arena.obstacles[i]), want.at("id").get<std::string>());
    if (want.at("shape") == "box") {
      const auto* box = std::get_if<Box>(&arena.obstacles[i]);
      ASSERT_NE(box, nullptr);
      EXPECT_EQ(box->size.x, want.at("size_x").get<double>());
      EXPECT_EQ(box->size.y, want.at("size_y").get<double>());
      EXPECT_EQ(box->centre.x, want.at("x").get<double>());
      EXPECT_EQ(box->centre.y, want.at("y").get<double>());
      EXPECT_EQ(box->yaw_deg, want.at("yaw_deg").get<int>());
    } else {
      ASSERT_EQ(want.at("shape"), "cylinder");
      const auto* cylinder = std::get_if<Cylinder>(&arena.obstacles[i]);
      ASSERT_NE(cylinder, nullptr);
      EXPECT_EQ(cylinder->radius, want.at("radius").get<double>());
      EXPECT_EQ(cylinder->centre.x, want.at("x").get<double>());
      EXPECT_EQ(cylinder->centre.y, want.at("y").get<double>());
    }
  }
}

// Laws of every generated arena: robots at least 0.3 m apart, obstacle centres at least 0.8 m from
// robot starts and from each other, everything inside the walls.
TEST_P(ReferenceArena, KeepsItsClearances) {
  const Arena arena = generate_arena(GetParam());
  for (std::size_t i = 0; i < arena.robots.size(); ++i) {
    EXPECT_LT(std::abs(arena.robots[i].position.x), 2.9);
    EXPECT_LT(std::abs(arena.robots[i].position.y), 2.9);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE(squared_norm(arena.robots[i].position - arena.robots[j].position), 0.3 * 0.3);
  }
  std::vector<Vec2> occupied;
  for (const auto& robot : arena.robots) occupied.push_back(robot.position);
  for (const auto& obstacle : arena.obstacles) {
    const Vec2 centre = std::visit([](const auto& o) { return o.centre; }, obstacle);
    EXPECT_LE(std::abs(centre.x), 2.1);
    EXPECT_LE(std::abs(centre.y), 2.1);
    for (const Vec2 other : occupied) EXPECT_GE(squared_norm(centre - other), 0.8 * 0.8);
    occupied.push_back(centre);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds1To100, ReferenceArena, ::testing::Range<std::uint64_t>(1, 101),
                         [](const ::testing::TestParamInfo<std::uint64_t>& param_info) {
                           return "seed" + std::to_string(param_info.param);
                         });

TEST(ArenaGenerator, ReferenceFileCoversSeeds1To100) {
  ASSERT_EQ(reference_arenas().size(), 100U);
  for (std::uint64_t seed = 1; seed <= 100; ++seed) EXPECT_NO_THROW((void)reference_arena(seed));
}

// ---- spot values (reference behaviour, section 6) -------------------------------------------

TEST(ArenaGenerator, SeedOneSpotValues) {
  const Arena arena = generate_arena(1);
  ASSERT_EQ(arena.robots.size(), 10U);
  EXPECT_EQ(arena.robots[0].id, NodeId{0});
  EXPECT_NEAR(arena.robots[0].position.x, -1.04050363318781, 1e-14);
  EXPECT_NEAR(arena.robots[0].position.y, 0.997845388932005, 1e-14);
  EXPECT_EQ(arena.robots[0].yaw_deg, 253);
  EXPECT_EQ(arena.robots[9].id, NodeId{9});

  ASSERT_EQ(arena.obstacles.size(), 9U);
  std::vector<std::string> ids;
  for (const auto& obstacle : arena.obstacles) ids.push_back(id_of(obstacle));
  EXPECT_EQ(ids, (std::vector<std::string>{"box-l-0", "box-l-1", "box-l-2", "box-s-0", "box-s-1", "box-s-2",
                                            "box-s-3", "cyl-l-0", "cyl-s-0"}));
  const auto& first = std::get<Box>(arena.obstacles[0]);
  EXPECT_EQ(first.centre.x, -1.592262168815613);
  EXPECT_EQ(first.centre.y, -0.7026802214874579);
  EXPECT_EQ(first.yaw_deg, 256);
  EXPECT_EQ(first.size, (Vec2{0.4, 0.4}));
  EXPECT_EQ(std::get<Cylinder>(arena.obstacles[7]).radius, 0.2);
  EXPECT_EQ(std::get<Cylinder>(arena.obstacles[8]).radius, 0.1);
}

TEST(ArenaGenerator, SkippedObstaclesLeaveGapsInTheIds) {
  // Seed 47: box-s-3 conflicts on its first draw and all 21 redraws, so it is skipped and the
  // numbering goes on with box-s-4 (a clear 22nd position would be ignored as well).
  const Arena arena = generate_arena(47);
  std::vector<std::string> small_boxes;
  for (const auto& obstacle : arena.obstacles)
    if (id_of(obstacle).starts_with("box-s-")) small_boxes.push_back(id_of(obstacle));
  EXPECT_EQ(small_boxes, (std::vector<std::string>{"box-s-0", "box-s-1", "box-s-2", "box-s-4", "box-s-5"}));
}

// ---- walls ---------------------------------------------------------------------------------

TEST(BoundaryWalls, FourThinWallsOnTheSquare) {
  const auto walls = make_boundary_walls(3.0, 0.01);
  ASSERT_EQ(walls.size(), 4U);
  EXPECT_EQ(walls[0].id, "wall-north");
  EXPECT_EQ(walls[0].centre, (Vec2{0.0, 3.0}));
  EXPECT_EQ(walls[0].size, (Vec2{6.0, 0.01}));
  EXPECT_EQ(walls[1].id, "wall-south");
  EXPECT_EQ(walls[1].centre, (Vec2{0.0, -3.0}));
  EXPECT_EQ(walls[1].size, (Vec2{6.0, 0.01}));
  EXPECT_EQ(walls[2].id, "wall-east");
  EXPECT_EQ(walls[2].centre, (Vec2{3.0, 0.0}));
  EXPECT_EQ(walls[2].size, (Vec2{0.01, 6.0}));
  EXPECT_EQ(walls[3].id, "wall-west");
  EXPECT_EQ(walls[3].centre, (Vec2{-3.0, 0.0}));
  EXPECT_EQ(walls[3].size, (Vec2{0.01, 6.0}));
  for (const auto& wall : walls) EXPECT_EQ(wall.yaw_deg, 0);
}

TEST(ArenaGenerator, ArenaCarriesTheWallsAndHalfExtent) {
  const Arena arena = generate_arena(3);
  EXPECT_EQ(arena.half_extent, 3.0);
  ASSERT_EQ(arena.walls.size(), 4U);
  const auto walls = make_boundary_walls(3.0, 0.01);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    EXPECT_EQ(arena.walls[i].id, walls[i].id);
    EXPECT_EQ(arena.walls[i].centre, walls[i].centre);
    EXPECT_EQ(arena.walls[i].size, walls[i].size);
  }
}

// ---- determinism ---------------------------------------------------------------------------

TEST(ArenaGenerator, SameSeedSameArena) { expect_same_arena(generate_arena(12), generate_arena(12)); }

TEST(ArenaGenerator, DependsOnlyOnTheSeed) {
  // No hidden state: generating other arenas in between changes nothing.
  const Arena before = generate_arena(5);
  for (std::uint64_t seed = 6; seed < 20; ++seed) (void)generate_arena(seed);
  expect_same_arena(before, generate_arena(5));
  // ... and different seeds do give different arenas.
  EXPECT_NE(generate_arena(5).robots[0].position, generate_arena(6).robots[0].position);
}

TEST(ArenaGenerator, RobotCountFollowsTheSettings) {
  ArenaGeneratorSettings settings;
  settings.robot_count = 3;
  const Arena arena = generate_arena(1, settings);
  ASSERT_EQ(arena.robots.size(), 3U);
  // The first three robots are drawn before anything else, so they are the default arena's.
  const Arena reference = generate_arena(1);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(arena.robots[i].position, reference.robots[i].position);
}

TEST(ArenaGenerator, EmptyObstacleGroupsGiveNoObstacles) {
  ArenaGeneratorSettings settings;
  settings.obstacle_groups.clear();
  EXPECT_TRUE(generate_arena(1, settings).obstacles.empty());
  settings.obstacle_groups = {{.id_prefix = "pillar", .shape = ObstacleShape::kCylinder, .size = {}, .radius = 0.05,
                               .min_count = 0, .max_count = 0}};
  EXPECT_TRUE(generate_arena(1, settings).obstacles.empty());
}

TEST(ArenaGenerator, UnplaceableRobotFailsNamingSeedAndRobot) {
  // Points 1 m apart in the 1.8 m square of retries: at most 5 fit (four corners and the centre),
  // so with 10 robots some robot fails.
  ArenaGeneratorSettings settings;
  settings.min_robot_spacing = 1.0;
  try {
    (void)generate_arena(8, settings);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("seed 8"));
    EXPECT_THAT(e.what(), HasSubstr("robot node"));
  }
  // Any two points of the 1.8 m square are at most 1.8 * sqrt(2) = 2.55 m apart, so with 2.6 m
  // spacing node1 can never be placed.
  settings.min_robot_spacing = 2.6;
  try {
    (void)generate_arena(1, settings);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("arena seed 1: cannot place robot node1"));
    EXPECT_THAT(e.what(), HasSubstr("21 retries"));
  }
}

// ---- settings validation -------------------------------------------------------------------

void expect_rejected(const ArenaGeneratorSettings& settings, const std::string& field) {
  try {
    settings.validate();
    FAIL() << "expected " << field << " to be rejected";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(field));
  }
}

TEST(ArenaGeneratorSettings, DefaultsAreValid) { EXPECT_NO_THROW(ArenaGeneratorSettings{}.validate()); }

TEST(ArenaGeneratorSettings, RejectsNonsenseNamingTheField) {
  const auto with = [](auto change) {
    ArenaGeneratorSettings settings;
    change(settings);
    return settings;
  };
  expect_rejected(with([](auto& s) { s.robot_count = 0; }), "arena.robot_count");
  expect_rejected(with([](auto& s) { s.robot_count = 70000; }), "arena.robot_count");
  expect_rejected(with([](auto& s) { s.cluster_centre_limit = -1.0; }), "arena.cluster_centre_limit");
  expect_rejected(with([](auto& s) { s.robot_offset_limit = -0.1; }), "arena.robot_offset_limit");
  expect_rejected(with([](auto& s) { s.robot_retry_offset_limit = std::nan(""); }), "arena.robot_retry_offset_limit");
  expect_rejected(with([](auto& s) { s.min_robot_spacing = -0.3; }), "arena.min_robot_spacing");
  expect_rejected(with([](auto& s) { s.max_robot_retries = -1; }), "arena.max_robot_retries");
  expect_rejected(with([](auto& s) { s.obstacle_centre_limit = -2.1; }), "arena.obstacle_centre_limit");
  expect_rejected(with([](auto& s) { s.obstacle_gap = -0.8; }), "arena.obstacle_gap");
  expect_rejected(with([](auto& s) { s.obstacle_max_redraws = -1; }), "arena.obstacle_max_redraws");
  expect_rejected(with([](auto& s) { s.half_extent = 0.0; }), "arena.half_extent");
  expect_rejected(with([](auto& s) { s.wall_thickness = -0.01; }), "arena.wall_thickness");
  expect_rejected(with([](auto& s) { s.wall_thickness = std::numeric_limits<double>::infinity(); }),
                  "arena.wall_thickness");
}

TEST(ArenaGeneratorSettings, RejectsStartsOutsideTheWalls) {
  ArenaGeneratorSettings settings;
  settings.cluster_centre_limit = 2.1;  // 2.1 + 0.9 = 3.0: a robot could stand on the wall
  expect_rejected(settings, "arena.half_extent");
  settings = {};
  settings.obstacle_centre_limit = 3.0;
  expect_rejected(settings, "arena.obstacle_centre_limit");
  settings = {};
  settings.half_extent = 2.0;
  expect_rejected(settings, "arena.cluster_centre_limit");
}

TEST(ArenaGeneratorSettings, RejectsBadObstacleGroups) {
  ArenaGeneratorSettings settings;
  settings.obstacle_groups[1].min_count = 7;  // max_count is 6
  expect_rejected(settings, "arena.obstacle_groups[1].max_count");
  settings = {};
  settings.obstacle_groups[0].min_count = -1;
  expect_rejected(settings, "arena.obstacle_groups[0].min_count");
  settings = {};
  settings.obstacle_groups[0].size.y = 0.0;
  expect_rejected(settings, "arena.obstacle_groups[0].size_y");
  settings = {};
  settings.obstacle_groups[3].radius = -0.1;
  expect_rejected(settings, "arena.obstacle_groups[3].radius");
  settings = {};
  settings.obstacle_groups[2].id_prefix = "";
  expect_rejected(settings, "arena.obstacle_groups[2].id_prefix");
  settings = {};
  settings.obstacle_groups[2].id_prefix = "box-l";
  expect_rejected(settings, "arena.obstacle_groups[2].id_prefix");
}

TEST(ArenaGeneratorSettings, GenerateValidatesFirst) {
  ArenaGeneratorSettings settings;
  settings.robot_count = -2;
  EXPECT_THROW((void)generate_arena(1, settings), Error);
}

}  // namespace
}  // namespace mcswarm
