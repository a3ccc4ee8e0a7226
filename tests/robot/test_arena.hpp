// Hand-built arenas and small driving helpers shared by the robot module's tests.
#pragma once

#include <cstddef>
#include <numbers>
#include <vector>

#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/world/arena.hpp"
#include "mcswarm/world/arena_generator.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm::testing {

inline constexpr double kPi = std::numbers::pi;
/// The Pi-Puck's body radius, m.
inline constexpr double kRadius = PiPuckSpec{}.body_radius;

/// The reference's four walls (section 6): 0.01 m thick, centred on +-3, so the inner faces are
/// at +-2.995; plus the given obstacles.
inline Arena walled_arena(std::vector<Obstacle> obstacles = {}) {
  Arena arena;
  arena.walls = make_boundary_walls(3.0, 0.01);
  arena.obstacles = std::move(obstacles);
  return arena;
}

/// A body at rest.
inline BodyState at_rest(Vec2 position, double yaw = 0.0) { return BodyState{Pose{position, yaw}, {}, 0.0}; }

/// Both wheels at `speed`.
inline WheelCommand straight(double speed) { return {speed, speed}; }

}  // namespace mcswarm::testing
