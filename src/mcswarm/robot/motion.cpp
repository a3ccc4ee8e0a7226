#include "mcswarm/robot/motion.hpp"

#include <cmath>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {

Substep substep_of(const PiPuckSpec& spec) {
  const double seconds = 1.0 / static_cast<double>(kTicksPerSecond) / spec.physics_substeps;
  return {seconds, spec.max_servo_force * seconds / spec.mass,
          spec.max_servo_torque * seconds / spec.moment_of_inertia};
}

}  // namespace mcswarm
