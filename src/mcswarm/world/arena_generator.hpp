// The arena generator: a seed in, an Arena (walls, obstacles, robot starts) out.
//
// This is a faithful port of the reference generator (`gen_frontier_config.py`, reference
// behaviour section 6), so that seed N gives exactly the arena the paper's runs used for seed N
// (checked against tests/testdata/reference-arenas.json for seeds 1..100). It draws from a
// PythonRandom seeded with the seed, in the reference's order:
//
//  1. the cluster centre (bx, by), each U(-cluster_centre_limit, +cluster_centre_limit);
//  2. robot by robot: x = bx + U(-robot_offset_limit, +), y likewise, yaw = randint(0, 360) degrees;
//     while the robot is closer than min_robot_spacing to an earlier robot, it is redrawn with the
//     wider robot_retry_offset_limit (at most max_robot_retries times, then the seed fails);
//  3. group by group (box-l, box-s, cyl-l, cyl-s by default): the group's count randint(min, max),
//     drawn just before its obstacles; per obstacle a centre U(-obstacle_centre_limit, +)^2 and, for
//     boxes only, a yaw randint(0, 360); redrawn while closer than obstacle_gap to a robot start or
//     an earlier placed obstacle. If neither the first draw nor any of obstacle_max_redraws redraws
//     is clear, one more redraw is made (its draws are consumed) and the obstacle is skipped,
//     whatever that last redraw gives. A skipped obstacle keeps its loop index, so its id is
//     missing from the arena (seed 47 has box-s-0, 1, 2, 4, 5).
//
// Distances are compared squared against the threshold squared as doubles, like the reference
// (0.8 * 0.8 is 0.6400000000000001). The arena depends only on the seed and the settings; the
// defaults reproduce the reference.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

enum class ObstacleShape { kBox, kCylinder };

/// One group of obstacles of the same shape and size, e.g. the large boxes "box-l-i".
struct ObstacleGroupSettings {
  std::string id_prefix;                    ///< obstacle ids are "<id_prefix>-<i>", i = loop index
  ObstacleShape shape = ObstacleShape::kBox;///< boxes also draw a yaw, cylinders do not
  Vec2 size;                                ///< boxes only: full side lengths, m
  double radius = 0.0;                      ///< cylinders only: m
  int min_count = 1;                        ///< the count is randint(min_count, max_count)
  int max_count = 1;
};

/// How arenas are generated. Field names are those of the [arena] table of an experiment config.
struct ArenaGeneratorSettings {
  int robot_count = 10;                 ///< robots node0 .. node<robot_count - 1>
  double cluster_centre_limit = 2.0;    ///< cluster centre coordinates ~ U(-limit, +limit), m
  double robot_offset_limit = 0.8;      ///< first try: robot = centre + U(-limit, +limit) per axis, m
  double robot_retry_offset_limit = 0.9;///< retries use this wider offset, m
  double min_robot_spacing = 0.3;       ///< a robot is redrawn while closer than this to an earlier one, m
  int max_robot_retries = 21;           ///< a robot still too close after this many retries fails the seed
  double obstacle_centre_limit = 2.1;   ///< obstacle centre coordinates ~ U(-limit, +limit), m
  double obstacle_gap = 0.8;            ///< centre-to-centre clearance to robot starts and obstacles, m
  int obstacle_max_redraws = 20;        ///< redraws that may still place an obstacle (then one more, and skip)
  std::vector<ObstacleGroupSettings> obstacle_groups = {
      {.id_prefix = "box-l", .shape = ObstacleShape::kBox, .size = {0.4, 0.4}, .radius = 0.0, .min_count = 1, .max_count = 4},
      {.id_prefix = "box-s", .shape = ObstacleShape::kBox, .size = {0.2, 0.2}, .radius = 0.0, .min_count = 2, .max_count = 6},
      {.id_prefix = "cyl-l", .shape = ObstacleShape::kCylinder, .size = {}, .radius = 0.2, .min_count = 1, .max_count = 3},
      {.id_prefix = "cyl-s", .shape = ObstacleShape::kCylinder, .size = {}, .radius = 0.1, .min_count = 1, .max_count = 4},
  };  ///< drawn in this order
  double half_extent = 3.0;             ///< walls centred on x = +-half_extent and y = +-half_extent, m
  double wall_thickness = 0.01;         ///< m (walls are 2 * half_extent long)

  /// Throws mcswarm::Error naming the offending field ("arena.robot_count", ...) if a value makes
  /// no sense: negative or non-finite sizes, min_count > max_count, robots or obstacle centres that
  /// could fall outside the walls, duplicate id prefixes.
  void validate() const;
};

/// The settings `paper` scaled to `robot_count` robots at the same density: an arena that grows
/// with the swarm (configs/swarm-1000.toml is this for 1000 robots from the paper's defaults).
/// With f = robot_count / paper.robot_count, every placement length (half_extent, the cluster
/// centre, robot offset and obstacle centre limits) grows by sqrt(f), so the arena, the robots'
/// start cluster and the obstacle field keep the paper's robots and obstacles per square metre;
/// each group's min_count and max_count grow by f (rounded to the nearest integer). Sizes of things
/// (robot spacing, obstacle gap and shapes, wall thickness) and the retry limits stay as they are.
/// The paper's generator itself is unchanged: the scaled settings only feed it other numbers.
/// Throws mcswarm::Error if robot_count is not positive.
[[nodiscard]] ArenaGeneratorSettings scaled_for_swarm(const ArenaGeneratorSettings& paper, int robot_count);

/// The four boundary walls, in the order north, south, east, west: boxes of 2 * half_extent by
/// thickness centred at (0, +-half_extent), and thickness by 2 * half_extent centred at
/// (+-half_extent, 0). Ids "wall-north", "wall-south", "wall-east", "wall-west".
[[nodiscard]] std::vector<Box> make_boundary_walls(double half_extent, double thickness);

/// The arena for `seed` (validates the settings first). Throws mcswarm::Error naming the seed and
/// the robot if a robot cannot be placed.
[[nodiscard]] Arena generate_arena(std::uint64_t seed, const ArenaGeneratorSettings& settings = {});

}  // namespace mcswarm
