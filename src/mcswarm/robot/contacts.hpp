// Contacts of robot bodies with the arena's static shapes and with each other.
//
// The reference resolves contacts inside chipmunk's iterative solver; what matters for the
// experiment is the behaviour that results (reference behaviour section 4.1, pitfall 21), which this
// file reproduces with a simpler, explicit model. It runs inside every 2 ms sub-step:
//
//  1. after the bodies have moved (`integrate_pose`), `separate_bodies` removes overlaps: two robots
//     that overlap are each moved back by half the overlap along the line between their centres,
//     then a robot that overlaps a wall, box or cylinder is pushed out along the surface normal.
//     Overlaps never grow beyond what one sub-step of motion creates (0.2 mm at 0.1 m/s), so a
//     body never penetrates a static shape or another body by more than 1 mm;
//  2. after the servos (`apply_servos`), `resolve_contact_velocities` handles every contact, i.e.
//     every pair of surfaces within kContactSkin of each other:
//     - robot vs static shape: the inward normal component of the velocity is removed and the
//       tangential slip at the contact point is reduced by wall_friction (0.07) times the removed
//       component, never past zero (Coulomb). The servo's push into the surface is therefore
//       cancelled every sub-step and the robot slides along the surface at the steady speed
//       |V| (sin phi - 0.07 cos phi), phi being the angle between its commanded direction and the
//       inward normal; it sticks only when it heads within atan(0.07) = 4.0 degrees of straight in;
//     - robot vs robot: a perfectly inelastic impact along the normal (equal masses, so both normal
//       components become their mean) with Coulomb friction robot_friction (0.49) on the tangential
//       slip. When a driving robot presses on a standing one both servos saturate and cancel, so
//       the pair keeps its post-impact velocity: a robot driving at 0.1 m/s shoves a standing one
//       at 0.05 m/s, and two robots driving head-on stop.
//
// Slip includes the surface speed of a turning body (omega times the radius), so a robot pressed
// against a spinning one is dragged round it. Contact impulses change linear velocities only: the
// friction torque (at most about 0.004 N m) is negligible next to the 1.5 N m angular servo, which
// the reference shows never being blocked by a contact.
//
// Order independence: robot pairs are resolved Jacobi-style (every pair's correction is computed
// from the state before the pass, then all are applied), and static contacts only ever involve one
// body, so the result does not depend on the order of the robots. What remains order dependent is
// the floating-point summation order when one body has several robot contacts in the same pass.
// Several contacts at once (a robot pinned between another robot and a wall, wedged between two
// shapes) are handled by repeating the passes, up to kContactIterations times.
#pragma once

#include <cstdint>
#include <span>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/robot/body_grid.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

/// Surfaces closer than this are in contact, m. It lets a contact persist while a body rests on a
/// surface it was just pushed onto; a separating contact has no effect.
inline constexpr double kContactSkin = 1e-6;
/// Passes of the contact resolution per sub-step (the reference's solver also runs 5 iterations).
inline constexpr int kContactIterations = 5;

/// Which contacts the bodies may have during a tick, found once per tick by the broadphase. Only the
/// bodies that may touch something take part; the others move freely and are not looked at.
struct ContactCandidates {
  std::span<const std::uint32_t> bodies;      ///< the bodies that may touch something, in increasing index
  std::span<const NearShapes> static_shapes;  ///< per entry of `bodies`: the static shapes it may touch
  std::span<const BodyPair> robots;           ///< pairs of entries of `bodies` that may touch, sorted
};

/// The velocity change of a body touching a static surface whose outward unit normal (pointing
/// from the surface to the body centre) is `normal`: zero unless the body moves into the surface.
[[nodiscard]] Vec2 static_contact_velocity_change(const BodyState& body, Vec2 normal, double body_radius,
                                                  double friction);

/// The velocity change of robot `a` touching robot `b`, with `normal` the unit vector from a's
/// centre to b's; b's change is the opposite. Zero unless the two approach each other.
[[nodiscard]] Vec2 robot_contact_velocity_change(const BodyState& a, const BodyState& b, Vec2 normal,
                                                 double body_radius, double friction);

/// Step 1 of a sub-step's contact handling (after integrate_pose): remove overlaps. `scratch` has one
/// entry per entry of `candidates.bodies` (working memory, so that the call does not allocate).
void separate_bodies(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                     const ContactCandidates& candidates, std::span<Vec2> scratch);

/// Step 2 (after apply_servos): resolve the velocities at every contact. `scratch` as above.
void resolve_contact_velocities(const PiPuckSpec& spec, const StaticScene& scene, std::span<BodyState> bodies,
                                const ContactCandidates& candidates, std::span<Vec2> scratch);

}  // namespace mcswarm
