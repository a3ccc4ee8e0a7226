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
// (StaticScene::shapes_near) and the other robots (BodyGrid) that it could reach during this tick.
// The reach is twice the distance the fastest body (or the fastest possible command) covers in one
// tick plus 1 mm, which is far more than any body can move, since contacts only ever average or
// remove velocity. Only the robots that could touch something go through the sub-steps above
// together; every other robot cannot interact with anything, so a free robot runs all its sub-steps
// on its own, with its state in registers (the same operations on the same values), and skips its
// servos from the first sub-step that leaves its velocities unchanged (every later one would do the
// same: they depend on nothing else). A robot in open space thus costs one clearance look-up and
// its share of the grid per tick, and then only its own free motion, however many robots there are.
//
// The scratch memory of the broadphase and the contact passes lives in a `PhysicsScratch` kept from
// tick to tick, so that a tick does not allocate once the buffers have reached their high-water
// marks (bounded by the number of bodies and pairs).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mcswarm/robot/body_grid.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

/// Slack added to the broadphase reach, m.
inline constexpr double kBroadphaseMargin = 1e-3;

/// Working memory of advance_bodies, kept between ticks (its contents carry no state: a fresh one
/// gives the same results).
class PhysicsScratch {
 private:
  friend void advance_bodies(const PiPuckSpec&, const StaticScene&, std::span<BodyState>, std::span<const WheelCommand>,
                             PhysicsScratch&);
  BodyGrid grid_;
  std::vector<BodyPair> pairs_;            ///< body pairs that may touch, then the same as entries of members_
  std::vector<std::int32_t> member_of_;    ///< per body: its entry in members_, or -1
  std::vector<std::uint32_t> members_;     ///< the bodies that may touch something
  std::vector<NearShapes> static_shapes_;  ///< per member
  std::vector<MotionTargets> targets_;     ///< per member
  std::vector<Vec2> corrections_;          ///< per member: the contact passes' working memory
};

/// Advance every body by one tick (10 ms) under its wheel command. `commands[i]` drives
/// `bodies[i]`; both spans have the same length. Each wheel speed must be within
/// +-spec.max_wheel_speed (the controller caps them; anything else is a bug).
void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                    std::span<const WheelCommand> commands, PhysicsScratch& scratch);
/// The same with scratch memory of its own (tests, one-off calls).
inline void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                           std::span<const WheelCommand> commands) {
  PhysicsScratch scratch;
  advance_bodies(spec, scene, bodies, commands, scratch);
}

}  // namespace mcswarm
