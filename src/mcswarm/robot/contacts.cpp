#include "mcswarm/robot/contacts.hpp"

#include <algorithm>
#include <array>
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

bool any_robot_candidates(const ContactCandidates& candidates) {
  return std::any_of(candidates.robots.begin(), candidates.robots.end(),
                     [](SmallIndexSet s) { return !s.empty(); });
}

void check_candidates(std::span<BodyState> bodies, const ContactCandidates& candidates) {
  MCSWARM_ASSERT(candidates.static_shapes.size() == bodies.size() && candidates.robots.size() == bodies.size(),
                 "contact candidates must have one entry per body");
  MCSWARM_ASSERT(bodies.size() <= kMaxBodies, "too many bodies");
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
                     const ContactCandidates& candidates) {
  check_candidates(bodies, candidates);
  const double radius = spec.body_radius;

  if (any_robot_candidates(candidates)) {
    // Jacobi: every pair's correction is computed from the positions before the pass.
    std::array<Vec2, kMaxBodies> shifts{};
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (const std::size_t j : candidates.robots[i]) {
        const Separation s = separation(bodies[i].pose.position, bodies[j].pose.position);
        const double overlap = 2.0 * radius - s.distance;
        if (overlap <= 0.0) continue;
        shifts[i] -= s.normal * (0.5 * overlap);
        shifts[j] += s.normal * (0.5 * overlap);
      }
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) bodies[i].pose.position += shifts[i];
  }

  // Static shapes come last, so that what robots do to each other never leaves one inside a wall.
  // With one candidate shape a single push is exact; a body wedged between several shapes takes
  // passes until none pushes (or kContactIterations).
  const std::span<const StaticShape> shapes = scene.shapes();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const SmallIndexSet near = candidates.static_shapes[i];
    if (near.empty()) continue;
    const int passes = near.size() == 1 ? 1 : kContactIterations;
    Vec2& position = bodies[i].pose.position;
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
                                const ContactCandidates& candidates) {
  check_candidates(bodies, candidates);
  const double radius = spec.body_radius;
  const bool robot_pairs = any_robot_candidates(candidates);
  const std::span<const StaticShape> shapes = scene.shapes();

  // A body's contacts with one static shape are settled in one pass; robot pairs and bodies
  // touching several shapes at once take passes until nothing changes (or kContactIterations).
  bool several_contacts = robot_pairs;
  for (const SmallIndexSet near : candidates.static_shapes) several_contacts = several_contacts || near.size() > 1;
  const int passes = several_contacts ? kContactIterations : 1;

  for (int pass = 0; pass < passes; ++pass) {
    bool changed = false;
    if (robot_pairs) {
      // Jacobi, as in separate_bodies: independent of the order of the robots.
      std::array<Vec2, kMaxBodies> changes{};
      for (std::size_t i = 0; i < bodies.size(); ++i) {
        for (const std::size_t j : candidates.robots[i]) {
          const Separation s = separation(bodies[i].pose.position, bodies[j].pose.position);
          if (s.distance >= 2.0 * radius + kContactSkin) continue;
          const Vec2 change = robot_contact_velocity_change(bodies[i], bodies[j], s.normal, radius, spec.robot_friction);
          if (change == Vec2{}) continue;
          changes[i] += change;
          changes[j] -= change;
          changed = true;
        }
      }
      if (changed)
        for (std::size_t i = 0; i < bodies.size(); ++i) bodies[i].velocity += changes[i];
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (const std::size_t k : candidates.static_shapes[i]) {
        const SurfaceDistance d = surface_distance(shapes[k], bodies[i].pose.position);
        if (d.distance >= radius + kContactSkin) continue;
        const Vec2 change = static_contact_velocity_change(bodies[i], d.normal, radius, spec.wall_friction);
        if (change == Vec2{}) continue;
        bodies[i].velocity += change;
        changed = true;
      }
    }
    if (!changed) break;
  }
}

}  // namespace mcswarm
