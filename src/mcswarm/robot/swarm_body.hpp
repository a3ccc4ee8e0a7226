// One physics tick for the whole swarm: the single entry point the simulation calls.
//
// `advance_bodies` is step 3 of the reference tick (reference behaviour section 1.2): the wheel
// commands copied in the Act phase become each robot's motion targets (motion.hpp) from its heading
// at the start of the tick, and then `physics_substeps` sub-steps of 2 ms run, each being
//
//   move every body (integrate_pose) -> remove overlaps (separate_bodies)
//   -> servos (apply_servos) -> contact velocities (resolve_contact_velocities).
//
// A broadphase runs once per tick, before the sub-steps: for each robot, the static shapes
// (StaticScene::shapes_near) and the other robots that it could reach during this tick. The reach
// is twice the distance the fastest body (or the fastest possible command) covers in one tick plus
// 1 mm, which is far more than any body can move, since contacts only ever average or remove
// velocity. A robot in open space thus costs one clearance look-up per tick and then only its own
// free motion; when no contact is possible anywhere (the usual case), each body runs all its
// sub-steps in one go, which gives the same result since the bodies do not interact.
//
// The call does not allocate. It handles at most kMaxBodies bodies.
#pragma once

#include <span>

#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

/// Slack added to the broadphase reach, m.
inline constexpr double kBroadphaseMargin = 1e-3;

/// Advance every body by one tick (10 ms) under its wheel command. `commands[i]` drives
/// `bodies[i]`; both spans have the same length (at most kMaxBodies). Each wheel speed must be
/// within +-spec.max_wheel_speed (the controller caps them; anything else is a bug).
void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                    std::span<const WheelCommand> commands);

}  // namespace mcswarm
