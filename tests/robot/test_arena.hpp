// Hand-built arenas and small driving helpers shared by the robot module's tests.
#pragma once

#include <cstddef>
#include <vector>

#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/world/arena.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm::testing {

/// The reference's four walls (section 6): 0.01 m thick, centred on +-3, so the inner faces are
/// at +-2.995; plus the given obstacles.
inline Arena walled_arena(std::vector<Obstacle> obstacles = {}) {
  Arena arena;
  arena.walls = {Box{"wall-n", {0, 3}, {6, 0.01}, 0}, Box{"wall-s", {0, -3}, {6, 0.01}, 0},
                 Box{"wall-e", {3, 0}, {0.01, 6}, 0}, Box{"wall-w", {-3, 0}, {0.01, 6}, 0}};
  arena.obstacles = std::move(obstacles);
  return arena;
}

/// A body at rest.
inline BodyState at_rest(Vec2 position, double yaw = 0.0) { return BodyState{Pose{position, yaw}, {}, 0.0}; }

/// Both wheels at `speed`.
inline WheelCommand straight(double speed) { return {speed, speed}; }

}  // namespace mcswarm::testing
