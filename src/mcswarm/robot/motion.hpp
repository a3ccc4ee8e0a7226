// Differential-drive motion of a Pi-Puck body, as the reference's physics engine produces it.
//
// The reference (ARGoS dynamics2d on chipmunk, reference behaviour section 4.1) does not move a
// robot kinematically. Once per tick the wheel speeds (l, r) become *target* velocities: angular
// Omega = (r - l) / wheel_base and linear V = (l + r) / 2 along the heading at the START of the tick;
// V is a world-frame vector that stays fixed for the whole tick even while the body turns. The
// tick is then split into `physics_substeps` sub-steps of 2 ms; each first moves the body with
// its current velocities (p += v dt, theta += omega dt) and then lets two force-limited servos pull
// the velocities towards the targets:
//
//   v     moves towards V     by at most max_servo_force  * dt / mass = 0.0075 m/s (a clamp on the
//                             length of the 2-D change, so the lateral velocity is servoed too);
//   omega moves towards Omega by at most max_servo_torque * dt / I    = 2.86 rad/s.
//
// Consequences (checked in tests/robot/motion_test.cpp): from rest, 0.1 m/s is reached in the third
// tick (0.0375, 0.075, 0.1 m/s at the ends of ticks 1-3, covering 0.15, 0.53 and 0.89 mm); braking
// is as slow; a spin at +-0.1 m/s reaches 3.54 rad/s in the second sub-step, turning 0.0270 rad in
// its first tick and 0.0354 rad in each later one. There is no friction or damping in free motion.
//
// This file has the pieces of a sub-step; `advance_bodies` (swarm_body.hpp) puts them in order with
// contact resolution (contacts.hpp) between them.
#pragma once

#include <cmath>
#include <numbers>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"

namespace mcswarm {

/// The changing physical state of one robot body.
struct BodyState {
  /// Position (m) and heading (rad). Every sub-step brings the heading back into (-pi, pi], so a
  /// start heading anywhere in (-3 pi, 3 pi] (such as 0..360 degrees) is in range after one tick.
  Pose pose;
  Vec2 velocity;                  ///< world frame, m/s
  double angular_velocity = 0.0;  ///< rad/s, counter-clockwise positive
};

/// What the servos pull a body towards during one tick.
struct MotionTargets {
  Vec2 velocity;                  ///< V, world frame, m/s
  double angular_velocity = 0.0;  ///< Omega, rad/s
};

/// The targets of one tick for a body whose heading at the start of the tick is `heading`.
[[nodiscard]] inline MotionTargets motion_targets(const PiPuckSpec& spec, double heading, WheelCommand command) {
  const double speed = 0.5 * (command.left + command.right);
  const double angular = (command.right - command.left) / spec.wheel_base;
  if (speed == 0.0 && std::fabs(heading) <= std::numbers::pi) {
    // A spin on the spot (a quarter of all robot ticks): the velocity target is the cosine and the
    // sine times a zero, i.e. a zero whose sign is the product of the signs, which needs no sincos
    // call. Within [-pi, pi] the cosine is negative exactly beyond +-pi/2 (it is never zero: no
    // double is an odd multiple of pi/2), and the sine has the sign of the heading (sin(-0) = -0).
    const double cos_sign = std::fabs(heading) > std::numbers::pi / 2 ? -1.0 : 1.0;
    const double sin_sign = std::signbit(heading) ? -1.0 : 1.0;
    return {{cos_sign * speed, sin_sign * speed}, angular};
  }
  return {unit_vector(heading) * speed, angular};
}

/// The duration of a sub-step and the servo limits per sub-step, derived from the spec.
struct Substep {
  double seconds = 0.0;                      ///< one tick / physics_substeps, s
  double max_velocity_change = 0.0;          ///< max_servo_force * seconds / mass, m/s
  double max_angular_velocity_change = 0.0;  ///< max_servo_torque * seconds / moment_of_inertia, rad/s
};
[[nodiscard]] Substep substep_of(const PiPuckSpec& spec);

// The two parts of a sub-step run 50 times per robot per simulated second, so they are inline.

/// First part of a sub-step: move the body with its current velocities.
inline void integrate_pose(BodyState& body, const Substep& substep) {
  body.pose.position += body.velocity * substep.seconds;
  // Back into (-pi, pi] by one conditional turn (a sub-step turns by far less than a full turn),
  // without a call to remainder().
  double yaw = body.pose.yaw + body.angular_velocity * substep.seconds;
  if (yaw > std::numbers::pi) yaw -= 2.0 * std::numbers::pi;
  else if (yaw <= -std::numbers::pi) yaw += 2.0 * std::numbers::pi;
  body.pose.yaw = yaw;
}

/// Last part of a sub-step: the servos pull the velocities towards the targets, within their limits.
inline void apply_servos(BodyState& body, const MotionTargets& targets, const Substep& substep) {
  // The linear servo clamps the length of the 2-D change; the angular one clamps the change to
  // +-limit (copysign(limit, change) beyond the limit).
  Vec2 change = targets.velocity - body.velocity;
  const double limit = substep.max_velocity_change;
  const double length_squared = squared_norm(change);
  if (length_squared > limit * limit) change *= limit / std::sqrt(length_squared);
  body.velocity += change;
  const double angular_limit = substep.max_angular_velocity_change;
  const double angular_change = targets.angular_velocity - body.angular_velocity;
  body.angular_velocity += std::fabs(angular_change) > angular_limit ? std::copysign(angular_limit, angular_change)
                                                                     : angular_change;
}

}  // namespace mcswarm
