#include "mcswarm/robot/motion.hpp"

#include <cmath>
#include <numbers>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {

MotionTargets motion_targets(const PiPuckSpec& spec, double heading, WheelCommand command) {
  const double speed = 0.5 * (command.left + command.right);
  return {unit_vector(heading) * speed, (command.right - command.left) / spec.wheel_base};
}

Substep substep_of(const PiPuckSpec& spec) {
  const double seconds = 1.0 / static_cast<double>(kTicksPerSecond) / spec.physics_substeps;
  return {seconds, spec.max_servo_force * seconds / spec.mass,
          spec.max_servo_torque * seconds / spec.moment_of_inertia};
}

void integrate_pose(BodyState& body, const Substep& substep) {
  body.pose.position += body.velocity * substep.seconds;
  // One sub-step turns by far less than a full turn, so one conditional correction keeps the
  // heading in (-pi, pi] without a call to remainder() in the hot loop.
  double yaw = body.pose.yaw + body.angular_velocity * substep.seconds;
  if (yaw > std::numbers::pi) yaw -= 2.0 * std::numbers::pi;
  else if (yaw <= -std::numbers::pi) yaw += 2.0 * std::numbers::pi;
  body.pose.yaw = yaw;
}

void apply_servos(BodyState& body, const MotionTargets& targets, const Substep& substep) {
  // The linear servo is a single 2-D force: the clamp applies to the length of the change.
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
