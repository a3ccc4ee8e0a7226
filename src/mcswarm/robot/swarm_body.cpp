#include "mcswarm/robot/swarm_body.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/robot/contacts.hpp"

namespace mcswarm {

void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                    std::span<const WheelCommand> commands) {
  MCSWARM_ASSERT(bodies.size() == commands.size(), "one wheel command per body");
  MCSWARM_ASSERT(bodies.size() <= kMaxBodies, "too many bodies");
  const std::size_t count = bodies.size();

  // Targets from the start-of-tick headings; they stay fixed for the whole tick.
  std::array<MotionTargets, kMaxBodies> targets;
  double fastest_squared = spec.max_wheel_speed * spec.max_wheel_speed;
  for (std::size_t i = 0; i < count; ++i) {
    const WheelCommand& c = commands[i];
    MCSWARM_ASSERT(std::fabs(c.left) <= spec.max_wheel_speed && std::fabs(c.right) <= spec.max_wheel_speed,
                   "wheel command beyond max_wheel_speed (the controller must cap it)");
    targets[i] = motion_targets(spec, bodies[i].pose.yaw, c);
    fastest_squared = std::max(fastest_squared, squared_norm(bodies[i].velocity));
  }

  // Broadphase, once per tick.
  const double tick_seconds = 1.0 / static_cast<double>(kTicksPerSecond);
  const double reach = 2.0 * std::sqrt(fastest_squared) * tick_seconds + kBroadphaseMargin;
  std::array<SmallIndexSet, kMaxBodies> static_candidates;
  std::array<SmallIndexSet, kMaxBodies> robot_candidates;
  bool any_contact = false;
  const double pair_limit = 2.0 * spec.body_radius + 2.0 * reach;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 p = bodies[i].pose.position;
    static_candidates[i] = scene.shapes_near(p, spec.body_radius + reach);
    for (std::size_t j = i + 1; j < count; ++j)
      if (squared_norm(bodies[j].pose.position - p) < pair_limit * pair_limit) robot_candidates[i].insert(j);
    any_contact = any_contact || !static_candidates[i].empty() || !robot_candidates[i].empty();
  }
  const ContactCandidates candidates{std::span(static_candidates).first(count),
                                     std::span(robot_candidates).first(count)};

  const Substep substep = substep_of(spec);
  for (int s = 0; s < spec.physics_substeps; ++s) {
    for (BodyState& body : bodies) integrate_pose(body, substep);
    if (any_contact) separate_bodies(spec, scene, bodies, candidates);
    for (std::size_t i = 0; i < count; ++i) apply_servos(bodies[i], targets[i], substep);
    if (any_contact) resolve_contact_velocities(spec, scene, bodies, candidates);
  }
}

}  // namespace mcswarm
