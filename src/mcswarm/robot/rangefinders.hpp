// The Pi-Puck's eight infrared rangefinders, as the reference's sensor model reads them.
//
// Each rangefinder is a ray from its mount origin (robot frame, turned into the world by the robot's
// pose) along its mount direction (normalised for the cast; the reference's vectors are within
// 0.0005 of unit length), up to `rangefinder_range` (0.1 m). The reading is the distance from the
// sensor origin to the first surface hit, among walls, obstacles and the bodies of OTHER robots,
// or exactly `rangefinder_range` when nothing is hit. There is no noise (reference behaviour
// section 4.1). The robot's own body is never hit: the origins lie inside it, so by the ray-cast
// convention (raycast.hpp) it could not be hit anyway, and it is also left out explicitly.
//
// Fast path: a ray can only reach surfaces within body_radius + range of the robot centre (the
// origins lie inside the body). If no static shape and no other robot comes that close, all eight
// readings are `rangefinder_range` and nothing is cast; this is the usual case in open space.
// `read_all_rangefinders` reads every robot at once and gives the same readings; it finds the pairs
// of robots within reach of each other on a uniform grid (body_grid.hpp) instead of testing every
// pair, so its cost grows with the robots and not with their pairs, and keeps its working
// memory in a `RangefinderScratch` from tick to tick, so that a tick does not allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mcswarm/robot/body_grid.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

/// Slack added to the fast path's reach, m (guards the exact boundary against rounding).
inline constexpr double kRangefinderReachMargin = 1e-6;

/// The readings of robot `self` among `bodies`, in mount order.
[[nodiscard]] RangeReadings read_rangefinders(const PiPuckSpec& spec, const StaticScene& scene,
                                              std::span<const BodyState> bodies, std::size_t self);

/// Working memory of read_all_rangefinders, kept between ticks (its contents carry no state).
class RangefinderScratch {
 private:
  friend void read_all_rangefinders(const PiPuckSpec&, const StaticScene&, std::span<const BodyState>,
                                    std::span<RangeReadings>, RangefinderScratch&);
  BodyGrid grid_;
  std::vector<BodyPair> pairs_;            ///< robots within reach of each other, both ways round, sorted
  std::vector<std::uint32_t> neighbours_;  ///< the second robot of each of pairs_
};

/// The readings of every robot: `readings[i] = read_rangefinders(spec, scene, bodies, i)`. Both spans
/// have the same length.
void read_all_rangefinders(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                           std::span<RangeReadings> readings, RangefinderScratch& scratch);
/// The same with scratch memory of its own (tests, one-off calls).
inline void read_all_rangefinders(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                                  std::span<RangeReadings> readings) {
  RangefinderScratch scratch;
  read_all_rangefinders(spec, scene, bodies, readings, scratch);
}

}  // namespace mcswarm
