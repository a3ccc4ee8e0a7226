// The reference arena generator, draw for draw. Any change to the order or number of draws below
// changes every arena; tests/world/arena_generator_test.cpp compares against the reference's own
// output for seeds 1..100.
#include "mcswarm/world/arena_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "mcswarm/core/error.hpp"
#include "mcswarm/world/python_random.hpp"

namespace mcswarm {
namespace {

constexpr int kYawDrawMaxDeg = 360;  // the reference draws randint(0, 360): 0 and 360 both possible

void require_finite_at_least(double value, double minimum, const std::string& field, const char* unit) {
  if (!std::isfinite(value) || value < minimum)
    fail("{} must be a finite number >= {} {} (got {})", field, minimum, unit, value);
}

void require_finite_positive(double value, const std::string& field) {
  if (!std::isfinite(value) || value <= 0.0) fail("{} must be a finite number > 0 m (got {})", field, value);
}

void require_at_least(int value, int minimum, const std::string& field) {
  if (value < minimum) fail("{} must be >= {} (got {})", field, minimum, value);
}

/// True when no point of `others` is strictly closer than the threshold whose square is given. The
/// reference compares squared distances, so this does too (sqrt would round differently).
bool is_clear(Vec2 point, const std::vector<Vec2>& others, double threshold_squared) {
  return std::none_of(others.begin(), others.end(),
                      [&](Vec2 other) { return squared_norm(point - other) < threshold_squared; });
}

/// Draws (x, y) = centre + U(-limit, +limit) per axis, x first.
Vec2 draw_around(PythonRandom& random, Vec2 centre, double limit) {
  const double x = centre.x + random.uniform(-limit, limit);
  const double y = centre.y + random.uniform(-limit, limit);
  return {x, y};
}

int draw_yaw_deg(PythonRandom& random) { return static_cast<int>(random.randint(0, kYawDrawMaxDeg)); }

void place_robots(std::uint64_t seed, const ArenaGeneratorSettings& settings, PythonRandom& random, Arena& arena) {
  const Vec2 cluster_centre = draw_around(random, {0.0, 0.0}, settings.cluster_centre_limit);
  const double spacing_squared = settings.min_robot_spacing * settings.min_robot_spacing;
  std::vector<Vec2> placed;
  placed.reserve(static_cast<std::size_t>(settings.robot_count));
  for (int i = 0; i < settings.robot_count; ++i) {
    Vec2 position = draw_around(random, cluster_centre, settings.robot_offset_limit);
    int yaw_deg = draw_yaw_deg(random);
    // Unlike obstacles, a robot whose last allowed retry is clear is kept; one that is still too
    // close after it fails the seed (no seed in 1..100 gets there).
    for (int retries = 0; !is_clear(position, placed, spacing_squared); ++retries) {
      if (retries == settings.max_robot_retries)
        fail("arena seed {}: cannot place robot node{} at least {} m from the robots before it after {} retries",
             seed, i, settings.min_robot_spacing, settings.max_robot_retries);
      position = draw_around(random, cluster_centre, settings.robot_retry_offset_limit);
      yaw_deg = draw_yaw_deg(random);
    }
    placed.push_back(position);
    arena.robots.push_back({NodeId{static_cast<NodeId::rep_type>(i)}, position, yaw_deg});
  }
}

void place_obstacles(const ArenaGeneratorSettings& settings, PythonRandom& random, Arena& arena) {
  const double gap_squared = settings.obstacle_gap * settings.obstacle_gap;
  // Robot starts and obstacles kept so far; a skipped obstacle never joins.
  std::vector<Vec2> occupied;
  for (const auto& robot : arena.robots) occupied.push_back(robot.position);

  for (const auto& group : settings.obstacle_groups) {
    const bool is_box = group.shape == ObstacleShape::kBox;
    const auto count = random.randint(group.min_count, group.max_count);
    for (std::int64_t i = 0; i < count; ++i) {
      const auto draw = [&](Vec2& centre, int& yaw_deg) {
        centre = draw_around(random, {0.0, 0.0}, settings.obstacle_centre_limit);
        if (is_box) yaw_deg = draw_yaw_deg(random);
      };
      Vec2 centre;
      int yaw_deg = 0;
      draw(centre, yaw_deg);
      // The reference counts a redraw before testing whether it may still be used, so the redraw
      // after the last allowed one is drawn and then thrown away.
      bool placed = true;
      for (int redraws = 0; !is_clear(centre, occupied, gap_squared);) {
        draw(centre, yaw_deg);
        if (++redraws > settings.obstacle_max_redraws) {
          placed = false;
          break;
        }
      }
      if (!placed) continue;
      occupied.push_back(centre);
      std::string id = fmt::format("{}-{}", group.id_prefix, i);
      if (is_box) {
        arena.obstacles.emplace_back(Box{std::move(id), centre, group.size, yaw_deg});
      } else {
        arena.obstacles.emplace_back(Cylinder{std::move(id), centre, group.radius});
      }
    }
  }
}

}  // namespace

void ArenaGeneratorSettings::validate() const {
  require_at_least(robot_count, 1, "arena.robot_count");
  if (robot_count > std::numeric_limits<NodeId::rep_type>::max())
    fail("arena.robot_count must be <= {} (got {})", std::numeric_limits<NodeId::rep_type>::max(), robot_count);
  require_finite_at_least(cluster_centre_limit, 0.0, "arena.cluster_centre_limit", "m");
  require_finite_at_least(robot_offset_limit, 0.0, "arena.robot_offset_limit", "m");
  require_finite_at_least(robot_retry_offset_limit, 0.0, "arena.robot_retry_offset_limit", "m");
  require_finite_at_least(min_robot_spacing, 0.0, "arena.min_robot_spacing", "m");
  require_at_least(max_robot_retries, 0, "arena.max_robot_retries");
  require_finite_at_least(obstacle_centre_limit, 0.0, "arena.obstacle_centre_limit", "m");
  require_finite_at_least(obstacle_gap, 0.0, "arena.obstacle_gap", "m");
  require_at_least(obstacle_max_redraws, 0, "arena.obstacle_max_redraws");
  require_finite_positive(half_extent, "arena.half_extent");
  require_finite_positive(wall_thickness, "arena.wall_thickness");

  const double robot_reach = cluster_centre_limit + std::max(robot_offset_limit, robot_retry_offset_limit);
  if (robot_reach >= half_extent)
    fail("arena.cluster_centre_limit + max(arena.robot_offset_limit, arena.robot_retry_offset_limit) = {} m "
         "must be less than arena.half_extent = {} m, or robots could start outside the walls",
         robot_reach, half_extent);
  if (obstacle_centre_limit >= half_extent)
    fail("arena.obstacle_centre_limit = {} m must be less than arena.half_extent = {} m, or obstacles could "
         "stand outside the walls",
         obstacle_centre_limit, half_extent);

  std::set<std::string> prefixes;
  for (std::size_t g = 0; g < obstacle_groups.size(); ++g) {
    const auto& group = obstacle_groups[g];
    const std::string field = fmt::format("arena.obstacle_groups[{}]", g);
    if (group.id_prefix.empty()) fail("{}.id_prefix must not be empty", field);
    if (!prefixes.insert(group.id_prefix).second)
      fail("{}.id_prefix \"{}\" is used by an earlier group; obstacle ids would clash", field, group.id_prefix);
    if (group.shape == ObstacleShape::kBox) {
      require_finite_positive(group.size.x, field + ".size_x");
      require_finite_positive(group.size.y, field + ".size_y");
    } else {
      require_finite_positive(group.radius, field + ".radius");
    }
    require_at_least(group.min_count, 0, field + ".min_count");
    if (group.max_count < group.min_count)
      fail("{0}.max_count = {1} must be >= {0}.min_count = {2}", field, group.max_count, group.min_count);
  }
}

ArenaGeneratorSettings scaled_for_swarm(const ArenaGeneratorSettings& paper, int robot_count) {
  require_at_least(robot_count, 1, "the robot count of a scaled arena");
  require_at_least(paper.robot_count, 1, "arena.robot_count");
  const double area_factor = static_cast<double>(robot_count) / static_cast<double>(paper.robot_count);
  const double length_factor = std::sqrt(area_factor);
  const auto scaled_count = [&](int count) { return static_cast<int>(std::lround(count * area_factor)); };
  ArenaGeneratorSettings scaled = paper;
  scaled.robot_count = robot_count;
  scaled.half_extent *= length_factor;
  scaled.cluster_centre_limit *= length_factor;
  scaled.robot_offset_limit *= length_factor;
  scaled.robot_retry_offset_limit *= length_factor;
  scaled.obstacle_centre_limit *= length_factor;
  for (ObstacleGroupSettings& group : scaled.obstacle_groups) {
    group.min_count = scaled_count(group.min_count);
    group.max_count = scaled_count(group.max_count);
  }
  return scaled;
}

std::vector<Box> make_boundary_walls(double half_extent, double thickness) {
  const double length = 2.0 * half_extent;
  return {
      Box{"wall-north", {0.0, half_extent}, {length, thickness}, 0},
      Box{"wall-south", {0.0, -half_extent}, {length, thickness}, 0},
      Box{"wall-east", {half_extent, 0.0}, {thickness, length}, 0},
      Box{"wall-west", {-half_extent, 0.0}, {thickness, length}, 0},
  };
}

Arena generate_arena(std::uint64_t seed, const ArenaGeneratorSettings& settings) {
  settings.validate();
  PythonRandom random(seed);
  Arena arena;
  arena.seed = seed;
  arena.half_extent = settings.half_extent;
  arena.walls = make_boundary_walls(settings.half_extent, settings.wall_thickness);
  place_robots(seed, settings, random, arena);
  place_obstacles(settings, random, arena);
  return arena;
}

}  // namespace mcswarm
