#include "mcswarm/robot/rangefinders.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/det_math.hpp"

namespace mcswarm {

namespace {

/// How close, m, a robot centre must come to surfaces for a ray to hit them: the sensor origins lie
/// within the body.
double reach_of(const PiPuckSpec& spec) { return spec.body_radius + spec.rangefinder_range + kRangefinderReachMargin; }

/// Whether two robots' centres are close enough for a ray of one to hit the other's body.
bool within_reach(const PiPuckSpec& spec, const BodyState& a, const BodyState& b) {
  const double robot_reach = reach_of(spec) + spec.body_radius;
  return squared_norm(b.pose.position - a.pose.position) <= robot_reach * robot_reach;
}

using UnitDirections = std::array<Vec2, kRangefinderCount>;

/// The mount directions scaled to unit length, in the robot frame.
UnitDirections unit_directions(const PiPuckSpec& spec) {
  UnitDirections units;
  for (std::size_t k = 0; k < kRangefinderCount; ++k) {
    const Vec2 d = spec.rangefinders[k].direction;
    units[k] = d * (1.0 / std::sqrt(squared_norm(d)));
  }
  return units;
}

/// The readings of robot `self` that has surfaces (`shapes`) or other robots (`robots`, indices into
/// `bodies`) within reach.
template <class Robots>
RangeReadings cast_all(const PiPuckSpec& spec, const UnitDirections& units, const StaticScene& scene,
                       std::span<const BodyState> bodies, std::size_t self, NearShapes shapes, const Robots& robots) {
  const Pose pose = bodies[self].pose;
  const dmath::SinCos turn = dmath::sincos(pose.yaw);
  const double c = turn.cos;
  const double s = turn.sin;
  RangeReadings readings;
  for (std::size_t k = 0; k < kRangefinderCount; ++k) {
    const Vec2 origin = pose.position + rotated(spec.rangefinders[k].origin, c, s);
    const Vec2 direction = rotated(units[k], c, s);
    double nearest = spec.rangefinder_range;
    if (const auto hit = scene.cast_ray(origin, direction, nearest, shapes)) nearest = hit->distance;
    for (const std::size_t j : robots)
      if (const auto t = cast_ray(origin, direction, nearest, Circle{bodies[j].pose.position, spec.body_radius}))
        nearest = std::min(nearest, *t);
    readings[k] = nearest;
  }
  return readings;
}

RangeReadings nothing_in_range(const PiPuckSpec& spec) {
  RangeReadings readings;
  readings.fill(spec.rangefinder_range);
  return readings;
}

/// Body indices as the set bits of one word, visited in increasing order: a small swarm's robots
/// within reach of one robot.
class BodyBits {
 public:
  explicit BodyBits(std::uint64_t bits) : bits_(bits) {}
  [[nodiscard]] bool empty() const { return bits_ == 0; }

  class Iterator {
   public:
    explicit Iterator(std::uint64_t rest) : rest_(rest) {}
    std::size_t operator*() const { return static_cast<std::size_t>(std::countr_zero(rest_)); }
    Iterator& operator++() {
      rest_ &= rest_ - 1;  // clear the lowest member
      return *this;
    }
    friend bool operator==(Iterator a, Iterator b) { return a.rest_ == b.rest_; }

   private:
    std::uint64_t rest_;
  };
  [[nodiscard]] Iterator begin() const { return Iterator(bits_); }
  [[nodiscard]] Iterator end() const { return Iterator(0); }

 private:
  std::uint64_t bits_;
};

/// read_all_rangefinders for a small swarm (at most BodyGrid::kAllPairsUpTo bodies): every pair
/// tested once (the squared distance is the same both ways round, a - b being exactly -(b - a)),
/// each robot's neighbours kept as bits of one word; no scratch memory. The same readings as the
/// general path, whose neighbour lists are in the same increasing order.
void read_small_swarm(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                      std::span<RangeReadings> readings) {
  static_assert(BodyGrid::kAllPairsUpTo <= 64, "one word of bits per body");
  std::array<std::uint64_t, BodyGrid::kAllPairsUpTo> robots;
  std::fill_n(robots.begin(), bodies.size(), std::uint64_t{0});
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      if (within_reach(spec, bodies[i], bodies[j])) {
        robots[i] |= std::uint64_t{1} << j;
        robots[j] |= std::uint64_t{1} << i;
      }
    }
  }
  std::optional<UnitDirections> units;  // 8 square roots and divisions: only if some robot casts
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const NearShapes shapes = scene.shapes_near(bodies[i].pose.position, reach_of(spec));
    const BodyBits near_robots(robots[i]);
    if (shapes.empty() && near_robots.empty()) {
      readings[i] = nothing_in_range(spec);
      continue;
    }
    if (!units) units = unit_directions(spec);
    readings[i] = cast_all(spec, *units, scene, bodies, i, shapes, near_robots);
  }
}

}  // namespace

RangeReadings read_rangefinders(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                                std::size_t self) {
  MCSWARM_ASSERT(self < bodies.size(), "rangefinder read of a body that is not there");
  std::vector<std::size_t> robots;
  for (std::size_t j = 0; j < bodies.size(); ++j)
    if (j != self && within_reach(spec, bodies[self], bodies[j])) robots.push_back(j);
  const NearShapes shapes = scene.shapes_near(bodies[self].pose.position, reach_of(spec));
  if (shapes.empty() && robots.empty()) return nothing_in_range(spec);
  return cast_all(spec, unit_directions(spec), scene, bodies, self, shapes, robots);
}

void read_all_rangefinders(const PiPuckSpec& spec, const StaticScene& scene, std::span<const BodyState> bodies,
                           std::span<RangeReadings> readings, RangefinderScratch& scratch) {
  MCSWARM_ASSERT(readings.size() == bodies.size(), "one reading per body");
  if (bodies.size() <= BodyGrid::kAllPairsUpTo) {
    read_small_swarm(spec, scene, bodies, readings);
    return;
  }
  // The pairs within reach, both ways round and sorted, so that each robot's neighbours (in
  // increasing index) follow one another in `pairs`.
  const double robot_reach = reach_of(spec) + spec.body_radius;
  const auto in_reach = [&](std::size_t i, std::size_t j) { return within_reach(spec, bodies[i], bodies[j]); };
  std::vector<BodyPair>& pairs = scratch.pairs_;
  scratch.grid_.find_pairs(bodies, robot_reach, in_reach, pairs);
  std::vector<std::uint32_t>& neighbours = scratch.neighbours_;
  neighbours.clear();
  if (!pairs.empty()) {
    const std::size_t one_way = pairs.size();
    for (std::size_t k = 0; k < one_way; ++k) pairs.push_back({pairs[k].second, pairs[k].first});
    std::sort(pairs.begin(), pairs.end());
    for (const BodyPair& pair : pairs) neighbours.push_back(pair.second);
  }
  std::size_t next_pair = 0;

  std::optional<UnitDirections> units;  // 8 square roots and divisions: only if some robot casts
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const NearShapes shapes = scene.shapes_near(bodies[i].pose.position, reach_of(spec));
    const std::size_t first_pair = next_pair;
    while (next_pair < pairs.size() && pairs[next_pair].first == i) ++next_pair;
    const std::span<const std::uint32_t> near_robots = std::span(neighbours).subspan(first_pair, next_pair - first_pair);
    if (shapes.empty() && near_robots.empty()) {
      readings[i] = nothing_in_range(spec);
      continue;
    }
    if (!units) units = unit_directions(spec);
    readings[i] = cast_all(spec, *units, scene, bodies, i, shapes, near_robots);
  }
}

}  // namespace mcswarm
