// The arena: a fixed description of walls, obstacles and robot start poses.
//
// An Arena is immutable during a run (the "model" half of the model/state split): it is produced by
// the arena generator (arena_generator.hpp) from a seed, or built by hand in tests, and read by
// ray casting and contact resolution. The reference arena is 6 x 6 m with 0.01 m thick walls
// centred on x = +-3 and y = +-3; obstacles are boxes (with yaw) and cylinders, all static.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"

namespace mcswarm {

/// A rectangular static body: walls and box obstacles.
struct Box {
  std::string id;  ///< e.g. "box-l-0", "wall-north"
  Vec2 centre;     ///< m
  Vec2 size;       ///< full side lengths along the box's own x and y axes, m
  int yaw_deg = 0; ///< yaw as generated (whole degrees, counter-clockwise)
  [[nodiscard]] double yaw() const { return degrees_to_radians(yaw_deg); }
};

/// A circular static body.
struct Cylinder {
  std::string id;  ///< e.g. "cyl-s-0"
  Vec2 centre;     ///< m
  double radius = 0.0;  ///< m
};

using Obstacle = std::variant<Box, Cylinder>;

/// Where and how a robot starts.
struct RobotStart {
  NodeId id;
  Vec2 position;   ///< m
  int yaw_deg = 0; ///< heading as generated (whole degrees)
  [[nodiscard]] Pose pose() const { return {position, degrees_to_radians(yaw_deg)}; }
};

struct Arena {
  std::uint64_t seed = 0;          ///< the generator seed this arena came from (0 for hand-built ones)
  double half_extent = 3.0;        ///< walls stand on x = +-half_extent and y = +-half_extent, m
  std::vector<Box> walls;          ///< the four boundary walls
  std::vector<Obstacle> obstacles; ///< in generation order
  std::vector<RobotStart> robots;  ///< in creation order (node0 first)
};

}  // namespace mcswarm
