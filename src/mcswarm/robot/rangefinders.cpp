#include "mcswarm/robot/rangefinders.hpp"

#include <algorithm>
#include <cmath>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

RangeReadings read_rangefinders(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                                std::size_t self) {
  MCSWARM_ASSERT(self < bodies.size() && bodies.size() <= kMaxBodies, "rangefinder read of a body that is not there");
  const double range = spec.rangefinder_range;
  RangeReadings readings;
  readings.fill(range);

  const Pose pose = bodies[self].pose;
  const double reach = spec.body_radius + range + kRangefinderReachMargin;
  const SmallIndexSet shapes = scene.shapes_near(pose.position, reach);
  SmallIndexSet robots;
  const double robot_reach = reach + spec.body_radius;
  for (std::size_t j = 0; j < bodies.size(); ++j)
    if (j != self && squared_norm(bodies[j].pose.position - pose.position) <= robot_reach * robot_reach)
      robots.insert(j);
  if (shapes.empty() && robots.empty()) return readings;

  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  for (std::size_t k = 0; k < kRangefinderCount; ++k) {
    const RangefinderMount& mount = spec.rangefinders[k];
    const Vec2 origin = pose.position + rotated(mount.origin, c, s);
    const Vec2 direction = rotated(mount.direction * (1.0 / std::sqrt(squared_norm(mount.direction))), c, s);
    double nearest = range;
    if (const auto hit = scene.cast_ray(origin, direction, nearest, shapes)) nearest = hit->distance;
    for (const std::size_t j : robots)
      if (const auto t = cast_ray(origin, direction, nearest, Circle{bodies[j].pose.position, spec.body_radius}))
        nearest = std::min(nearest, *t);
    readings[k] = nearest;
  }
  return readings;
}

}  // namespace mcswarm
