#include "mcswarm/robot/swarm_body.hpp"

#include <algorithm>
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

/// One tick of a body that cannot touch anything: it does not interact, so it runs all its sub-steps
/// in one go (the same operations on the same values as the sub-step-major order of the bodies in
/// contact), with its state in registers.
void advance_free(const PiPuckSpec& spec, const Substep& substep, BodyState& body_in_memory, WheelCommand command) {
  BodyState body = body_in_memory;
  const MotionTargets targets = motion_targets(spec, body.pose.yaw, command);
  for (int s = 0; s < spec.physics_substeps; ++s) {
    integrate_pose(body, substep);
    apply_servos(body, targets, substep);
  }
  body_in_memory = body;
}

}  // namespace

void advance_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                    std::span<const WheelCommand> commands, PhysicsScratch& scratch) {
  MCSWARM_ASSERT(bodies.size() == commands.size(), "one wheel command per body");
  for (const WheelCommand& c : commands) {
    MCSWARM_ASSERT(std::fabs(c.left) <= spec.max_wheel_speed && std::fabs(c.right) <= spec.max_wheel_speed,
                   "wheel command beyond max_wheel_speed (the controller must cap it)");
  }
  const double reach = broadphase_reach(spec, bodies);

  // Broadphase: the pairs of bodies that may touch, and every body's static shapes within reach.
  // The bodies with anything in reach become the members of the contact group, in index order.
  const double pair_limit = 2.0 * spec.body_radius + 2.0 * reach;
  const auto may_touch = [&](std::size_t i, std::size_t j) {
    return squared_norm(bodies[j].pose.position - bodies[i].pose.position) < pair_limit * pair_limit;
  };
  std::vector<BodyPair>& pairs = scratch.pairs_;
  scratch.sweep_.find_pairs(bodies, pair_limit, may_touch, pairs);
  constexpr std::int32_t kFree = -1;
  constexpr std::int32_t kPaired = 0;  // until numbered below
  std::vector<std::int32_t>& member_of = scratch.member_of_;
  member_of.assign(bodies.size(), kFree);
  for (const BodyPair& pair : pairs) member_of[pair.first] = member_of[pair.second] = kPaired;
  std::vector<std::uint32_t>& members = scratch.members_;
  std::vector<NearShapes>& static_shapes = scratch.static_shapes_;
  members.clear();
  static_shapes.clear();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const NearShapes near = scene.shapes_near(bodies[i].pose.position, spec.body_radius + reach);
    if (near.empty() && member_of[i] == kFree) continue;
    member_of[i] = static_cast<std::int32_t>(members.size());
    members.push_back(static_cast<std::uint32_t>(i));
    static_shapes.push_back(near);
  }

  const Substep substep = substep_of(spec);
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (member_of[i] == kFree) advance_free(spec, substep, bodies[i], commands[i]);
  if (members.empty()) return;

  // The contact group, sub-step by sub-step in the order of the header comment. The motion targets
  // come from the start-of-tick headings and stay fixed for the whole tick. Member numbers grow with
  // body indices, so the pairs stay sorted.
  for (BodyPair& pair : pairs) {
    pair.first = static_cast<std::uint32_t>(member_of[pair.first]);
    pair.second = static_cast<std::uint32_t>(member_of[pair.second]);
  }
  std::vector<MotionTargets>& targets = scratch.targets_;
  targets.clear();
  for (const std::uint32_t i : members) targets.push_back(motion_targets(spec, bodies[i].pose.yaw, commands[i]));
  scratch.corrections_.resize(members.size());
  const ContactCandidates candidates{members, static_shapes, pairs};
  for (int s = 0; s < spec.physics_substeps; ++s) {
    for (const std::uint32_t i : members) integrate_pose(bodies[i], substep);
    separate_bodies(spec, scene, bodies, candidates, scratch.corrections_);
    for (std::size_t m = 0; m < members.size(); ++m) apply_servos(bodies[members[m]], targets[m], substep);
    resolve_contact_velocities(spec, scene, bodies, candidates, scratch.corrections_);
  }
}

}  // namespace mcswarm
