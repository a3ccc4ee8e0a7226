#include "mcswarm/robot/swarm_body.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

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

/// Whether any body may touch a static shape or another body this tick (all pairs: for small swarms).
bool any_contact_possible(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                          double reach) {
  const double pair_limit = 2.0 * spec.body_radius + 2.0 * reach;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!scene.shapes_near(bodies[i].pose.position, spec.body_radius + reach).empty()) return true;
    for (std::size_t j = i + 1; j < bodies.size(); ++j)
      if (squared_norm(bodies[j].pose.position - bodies[i].pose.position) < pair_limit * pair_limit) return true;
  }
  return false;
}

/// Whether two velocity states are the same bits (a servo that maps a state to itself is settled).
bool same_velocities(const BodyState& a, const BodyState& b) {
  return std::bit_cast<std::uint64_t>(a.velocity.x) == std::bit_cast<std::uint64_t>(b.velocity.x) &&
         std::bit_cast<std::uint64_t>(a.velocity.y) == std::bit_cast<std::uint64_t>(b.velocity.y) &&
         std::bit_cast<std::uint64_t>(a.angular_velocity) == std::bit_cast<std::uint64_t>(b.angular_velocity);
}

/// One tick of the bodies that cannot touch anything (those for which `is_free(i)`): each runs all
/// its sub-steps on its own, with its state in registers (the formulas of motion.hpp in the order of
/// the header comment, so the same bits). A template over the test, so that each caller's loop has
/// the sub-steps inlined.
///
/// The servos are a function of the velocities and the tick's fixed targets alone, so once a
/// sub-step's servos leave the velocities as they were (bit for bit), every later sub-step's servos
/// would too, and only the pose still moves. The targets change little from tick to tick, so this
/// is common: skipping those servos saves 4 % of the paper's run's instructions.
template <class IsFree>
void advance_free_bodies(const PiPuckSpec& spec, const Substep& substep, std::span<BodyState> bodies,
                         std::span<const WheelCommand> commands, IsFree is_free) {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (!is_free(i)) continue;
    BodyState body = bodies[i];
    const MotionTargets targets = motion_targets(spec, body.pose.yaw, commands[i]);
    int s = 0;
    while (s < spec.physics_substeps) {
      integrate_pose(body, substep);
      ++s;
      const BodyState before = body;
      apply_servos(body, targets, substep);
      if (same_velocities(before, body)) break;
    }
    for (; s < spec.physics_substeps; ++s) integrate_pose(body, substep);
    bodies[i] = body;
  }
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
  const Substep substep = substep_of(spec);
  if (bodies.size() <= BodyGrid::kAllPairsUpTo && !any_contact_possible(spec, scene, bodies, reach)) {
    advance_free_bodies(spec, substep, bodies, commands, [](std::size_t) { return true; });
    return;
  }

  // Broadphase: the pairs of bodies that may touch, and every body's static shapes within reach.
  // The bodies with anything in reach become the members of the contact group, in index order.
  const double pair_limit = 2.0 * spec.body_radius + 2.0 * reach;
  const auto may_touch = [&](std::size_t i, std::size_t j) {
    return squared_norm(bodies[j].pose.position - bodies[i].pose.position) < pair_limit * pair_limit;
  };
  std::vector<BodyPair>& pairs = scratch.pairs_;
  scratch.grid_.find_pairs(bodies, pair_limit, may_touch, pairs);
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

  advance_free_bodies(spec, substep, bodies, commands, [&](std::size_t i) { return member_of[i] == kFree; });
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
