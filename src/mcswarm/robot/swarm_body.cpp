#include "mcswarm/robot/swarm_body.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/robot/contacts.hpp"

namespace mcswarm {

namespace {

/// The broadphase reach of this tick (see the header), m.
double broadphase_reach(const PiPuckSpec& spec, std::span<const BodyState> bodies) {
  double fastest_squared = spec.max_wheel_speed * spec.max_wheel_speed;
  for (const BodyState& body : bodies) fastest_squared = std::max(fastest_squared, squared_norm(body.velocity));
  const double tick_seconds = 1.0 / static_cast<double>(kTicksPerSecond);
  return 2.0 * std::sqrt(fastest_squared) * tick_seconds + kBroadphaseMargin;
}

/// The static shapes body `i` may touch this tick.
SmallIndexSet static_candidates_of(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                                   std::size_t i, double reach) {
  return scene.shapes_near(bodies[i].pose.position, spec.body_radius + reach);
}

/// Whether bodies i and j may touch each other this tick.
bool may_touch(const PiPuckSpec& spec, std::span<const BodyState> bodies, std::size_t i, std::size_t j, double reach) {
  const double pair_limit = 2.0 * spec.body_radius + 2.0 * reach;
  return squared_norm(bodies[j].pose.position - bodies[i].pose.position) < pair_limit * pair_limit;
}

bool any_contact_possible(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                          double reach) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!static_candidates_of(spec, scene, bodies, i, reach).empty()) return true;
    for (std::size_t j = i + 1; j < bodies.size(); ++j)
      if (may_touch(spec, bodies, i, j, reach)) return true;
  }
  return false;
}

/// One tick of bodies that cannot touch anything: they do not interact, so each runs all its
/// sub-steps in one go (the same operations on the same values as the sub-step-major order of
/// advance_with_contacts), with its state in registers.
void advance_free(const PiPuckSpec& spec, std::span<BodyState> bodies, std::span<const WheelCommand> commands) {
  const Substep substep = substep_of(spec);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    BodyState body = bodies[i];
    const MotionTargets targets = motion_targets(spec, body.pose.yaw, commands[i]);
    for (int s = 0; s < spec.physics_substeps; ++s) {
      integrate_pose(body, substep);
      apply_servos(body, targets, substep);
    }
    bodies[i] = body;
  }
}

/// One tick with contacts possible: the sub-steps in the order of the header comment. The motion
/// targets come from the start-of-tick headings and stay fixed for the whole tick.
void advance_with_contacts(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                           std::span<const WheelCommand> commands, double reach) {
  const std::size_t count = bodies.size();
  std::array<SmallIndexSet, kMaxBodies> static_candidates;
  std::array<SmallIndexSet, kMaxBodies> robot_candidates;
  std::array<MotionTargets, kMaxBodies> targets;
  for (std::size_t i = 0; i < count; ++i) {
    static_candidates[i] = static_candidates_of(spec, scene, bodies, i, reach);
    for (std::size_t j = i + 1; j < count; ++j)
      if (may_touch(spec, bodies, i, j, reach)) robot_candidates[i].insert(j);
    targets[i] = motion_targets(spec, bodies[i].pose.yaw, commands[i]);
  }
  const ContactCandidates candidates{std::span(static_candidates).first(count),
                                     std::span(robot_candidates).first(count)};
  const Substep substep = substep_of(spec);
  for (int s = 0; s < spec.physics_substeps; ++s) {
    for (BodyState& body : bodies) integrate_pose(body, substep);
    separate_bodies(spec, scene, bodies, candidates);
    for (std::size_t i = 0; i < count; ++i) apply_servos(bodies[i], targets[i], substep);
    resolve_contact_velocities(spec, scene, bodies, candidates);
  }
}

}  // namespace

void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                    std::span<const WheelCommand> commands) {
  MCSWARM_ASSERT(bodies.size() == commands.size(), "one wheel command per body");
  MCSWARM_ASSERT(bodies.size() <= kMaxBodies, "too many bodies");
  for (const WheelCommand& c : commands) {
    MCSWARM_ASSERT(std::fabs(c.left) <= spec.max_wheel_speed && std::fabs(c.right) <= spec.max_wheel_speed,
                   "wheel command beyond max_wheel_speed (the controller must cap it)");
  }
  const double reach = broadphase_reach(spec, bodies);
  if (any_contact_possible(spec, scene, bodies, reach))
    advance_with_contacts(spec, scene, bodies, commands, reach);
  else
    advance_free(spec, bodies, commands);
}

}  // namespace mcswarm
