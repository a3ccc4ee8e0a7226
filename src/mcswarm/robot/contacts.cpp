#include "mcswarm/robot/contacts.hpp"

#include <algorithm>
#include <cmath>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {
namespace {

/// `a` turned a quarter turn counter-clockwise: the contact tangent for normal `a`.
constexpr Vec2 perpendicular(Vec2 a) { return {-a.y, a.x}; }

/// The unit vector from `a` to `b` (+x if they coincide) and the distance between them.
struct Separation {
  Vec2 normal;
  double distance = 0.0;
};
Separation separation(Vec2 a, Vec2 b) {
  const Vec2 offset = b - a;
  const double length = std::sqrt(squared_norm(offset));  // not hypot: slow, and no overflow here
  return {length > 0.0 ? offset * (1.0 / length) : Vec2{1.0, 0.0}, length};
}

void check_candidates(std::span<BodyState> bodies, const ContactCandidates& candidates, std::span<Vec2> scratch) {
  MCSWARM_ASSERT(candidates.static_shapes.size() == candidates.bodies.size() &&
                     scratch.size() == candidates.bodies.size(),
                 "contact candidates and scratch must have one entry per body taking part");
  MCSWARM_ASSERT(candidates.bodies.empty() || candidates.bodies.back() < bodies.size(), "candidate body out of range");
}

}  // namespace

Vec2 static_contact_velocity_change(const BodyState& body, Vec2 normal, double body_radius, double friction) {
  const double normal_speed = dot(body.velocity, normal);
  if (normal_speed >= 0.0) return {};  // resting or leaving
  const double removed = -normal_speed;
  const Vec2 tangent = perpendicular(normal);
  // The contact point is at -radius * normal from the centre; turning moves it by -radius * omega
  // along the tangent.
  const double slip = dot(body.velocity, tangent) - body_radius * body.angular_velocity;
  const double friction_change = std::min(friction * removed, std::fabs(slip));
  return normal * removed - tangent * std::copysign(friction_change, slip);
}

Vec2 robot_contact_velocity_change(const BodyState& a, const BodyState& b, Vec2 normal, double body_radius,
                                   double friction) {
  const Vec2 relative = a.velocity - b.velocity;
  const double approach = dot(relative, normal);
  if (approach <= 0.0) return {};  // resting or separating
  // Perfectly inelastic, equal masses: each body takes half of the relative normal velocity.
  const double normal_change = 0.5 * approach;
  const Vec2 tangent = perpendicular(normal);
  // a's contact point is at +radius * normal, b's at -radius * normal; both turn with their bodies.
  const double slip = dot(relative, tangent) + body_radius * (a.angular_velocity + b.angular_velocity);
  // Cancelling the slip completely takes half of it from each body.
  const double friction_change = std::min(friction * normal_change, 0.5 * std::fabs(slip));
  return -(normal * normal_change) - tangent * std::copysign(friction_change, slip);
}

void separate_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                     const ContactCandidates& candidates, std::span<Vec2> scratch) {
  check_candidates(bodies, candidates, scratch);
  const double radius = spec.body_radius;
  const std::span<const std::uint32_t> members = candidates.bodies;

  if (!candidates.robots.empty()) {
    // Jacobi: every pair's correction is computed from the positions before the pass.
    const std::span<Vec2> shifts = scratch;
    std::fill(shifts.begin(), shifts.end(), Vec2{});
    for (const BodyPair& pair : candidates.robots) {
      const Separation s = separation(bodies[members[pair.first]].pose.position, bodies[members[pair.second]].pose.position);
      const double overlap = 2.0 * radius - s.distance;
      if (overlap <= 0.0) continue;
      shifts[pair.first] -= s.normal * (0.5 * overlap);
      shifts[pair.second] += s.normal * (0.5 * overlap);
    }
    for (std::size_t k = 0; k < members.size(); ++k) bodies[members[k]].pose.position += shifts[k];
  }

  // Static shapes come last, so that what robots do to each other never leaves one inside a wall.
  // With one candidate shape a single push is exact; a body wedged between several shapes takes
  // passes until none pushes (or kContactIterations).
  const std::span<const StaticShape> shapes = scene.shapes();
  for (std::size_t m = 0; m < members.size(); ++m) {
    const NearShapes near = candidates.static_shapes[m];
    if (near.empty()) continue;
    const int passes = near.size() == 1 ? 1 : kContactIterations;
    Vec2& position = bodies[members[m]].pose.position;
    for (int pass = 0; pass < passes; ++pass) {
      bool pushed = false;
      for (const std::size_t k : near) {
        const SurfaceDistance d = surface_distance(shapes[k], position);
        if (d.distance >= radius) continue;
        position += d.normal * (radius - d.distance);
        pushed = true;
      }
      if (!pushed) break;
    }
  }
}

void resolve_contact_velocities(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                                const ContactCandidates& candidates, std::span<Vec2> scratch) {
  check_candidates(bodies, candidates, scratch);
  const double radius = spec.body_radius;
  const std::span<const std::uint32_t> members = candidates.bodies;
  const bool robot_pairs = !candidates.robots.empty();
  const std::span<const StaticShape> shapes = scene.shapes();

  // A body's contacts with one static shape are settled in one pass; robot pairs and bodies
  // touching several shapes at once take passes until nothing changes (or kContactIterations).
  bool several_contacts = robot_pairs;
  for (const NearShapes near : candidates.static_shapes) several_contacts = several_contacts || near.size() > 1;
  const int passes = several_contacts ? kContactIterations : 1;

  for (int pass = 0; pass < passes; ++pass) {
    bool changed = false;
    if (robot_pairs) {
      // Jacobi, as in separate_bodies: independent of the order of the robots.
      const std::span<Vec2> changes = scratch;
      std::fill(changes.begin(), changes.end(), Vec2{});
      for (const BodyPair& pair : candidates.robots) {
        const BodyState& a = bodies[members[pair.first]];
        const BodyState& b = bodies[members[pair.second]];
        const Separation s = separation(a.pose.position, b.pose.position);
        if (s.distance >= 2.0 * radius + kContactSkin) continue;
        const Vec2 change = robot_contact_velocity_change(a, b, s.normal, radius, spec.robot_friction);
        if (change == Vec2{}) continue;
        changes[pair.first] += change;
        changes[pair.second] -= change;
        changed = true;
      }
      if (changed)
        for (std::size_t k = 0; k < members.size(); ++k) bodies[members[k]].velocity += changes[k];
    }
    for (std::size_t m = 0; m < members.size(); ++m) {
      BodyState& body = bodies[members[m]];
      for (const std::size_t k : candidates.static_shapes[m]) {
        const SurfaceDistance d = surface_distance(shapes[k], body.pose.position);
        if (d.distance >= radius + kContactSkin) continue;
        const Vec2 change = static_contact_velocity_change(body, d.normal, radius, spec.wall_friction);
        if (change == Vec2{}) continue;
        body.velocity += change;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace mcswarm
