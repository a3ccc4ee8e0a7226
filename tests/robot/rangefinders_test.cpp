// Tests of robot/rangefinders.hpp: readings at hand-computed distances from a wall, a box corner, a
// cylinder and other robots; own body invisible; and the fast path against a brute-force cast.
#include "mcswarm/robot/rangefinders.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "test_arena.hpp"

namespace mcswarm {
namespace {

using testing::at_rest;
using testing::walled_arena;

using testing::kPi;

/// Expects `readings` to be 0.1 except at the listed sensors.
void expect_readings(const RangeReadings& readings, const std::vector<std::pair<std::size_t, double>>& hits) {
  for (std::size_t k = 0; k < kRangefinderCount; ++k) {
    double expected = 0.1;
    for (const auto& [sensor, distance] : hits)
      if (sensor == k) expected = distance;
    EXPECT_NEAR(readings[k], expected, 1e-7) << "sensor " << k;
  }
}

TEST(Rangefinders, WallAhead) {
  // Robot at (2.9, 0) facing +x; the east wall's face is x = 2.995. Sensors 0 and 7: origin x =
  // 2.9 + 0.0333 = 2.9333, direction (0.976, +-0.218) / |1.00005| with x part 0.9759512, so the
  // reading is (2.995 - 2.9333) / 0.9759512 = 0.0632204. Sensors 1 and 6 would need
  // (2.995 - 2.9234) / (0.683 / 0.999694) = 0.1048 > 0.1; the others point sideways or back.
  const StaticScene scene(walled_arena());
  const std::vector<BodyState> bodies{at_rest({2.9, 0.0})};
  const RangeReadings r = read_rangefinders(PiPuckSpec{}, scene, bodies, 0);
  expect_readings(r, {{0, 0.0632204}, {7, 0.0632204}});
  EXPECT_DOUBLE_EQ(r[0], r[7]);
}

TEST(Rangefinders, BoxCorner) {
  // Box 0.2 x 0.2 at (1, 0) yawed 45 degrees: a corner points at -x, at x = 1 - 0.1 sqrt(2) =
  // 0.8585786. Robot at (0.75, 0) facing +y: sensor 2 (origin (0, -0.035), direction (0, -1) in the
  // robot frame) turns into origin (0.785, 0), direction +x, and hits the corner at
  // 0.8585786 - 0.785 = 0.0735786. Sensors 1 and 3 diverge from the box faces.
  const StaticScene scene(walled_arena({Box{"box", {1.0, 0.0}, {0.2, 0.2}, 45}}));
  const std::vector<BodyState> bodies{at_rest({0.75, 0.0}, kPi / 2)};
  expect_readings(read_rangefinders(PiPuckSpec{}, scene, bodies, 0), {{2, 0.0735786}});
}

TEST(Rangefinders, Cylinder) {
  // Cylinder r = 0.05 at (0, 0.135); robot at the origin facing +x. Sensor 5 starts at (0, 0.035)
  // and looks along +y: the cylinder's surface is at y = 0.085, 0.05 away.
  const StaticScene scene(walled_arena({Cylinder{"cyl", {0.0, 0.135}, 0.05}}));
  const std::vector<BodyState> bodies{at_rest({0.0, 0.0})};
  expect_readings(read_rangefinders(PiPuckSpec{}, scene, bodies, 0), {{5, 0.05}});
}

TEST(Rangefinders, OtherRobotsAreSeen) {
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  {
    // Robot b 0.1 m to the right of a (the next cell): a's sensor 2 starts at (0, -0.035) and meets
    // b's body at y = -0.1 + 0.0362 = -0.0638: 0.0288. b, facing +x too, sees a with its sensor 5.
    const std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.0, -0.1})};
    expect_readings(read_rangefinders(spec, scene, bodies, 0), {{2, 0.0288}});
    expect_readings(read_rangefinders(spec, scene, bodies, 1), {{5, 0.0288}});
  }
  {
    // b in the diagonal cell (0.1, 0.1): sensor 6, origin o = (0.0234, 0.0264), direction
    // d = (0.683, 0.730) / 0.999694 = (0.683209, 0.730223). With m = o - (0.1, 0.1) =
    // (-0.0766, -0.0736): b = m.d = -0.1060782, c = |m|^2 - 0.0362^2 = 0.0099741,
    // t = -b - sqrt(b^2 - c) = 0.1060782 - 0.0357562 = 0.0703220 (section 4.8: 0.070).
    const std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.1, 0.1})};
    expect_readings(read_rangefinders(spec, scene, bodies, 0), {{6, 0.0703220}});
  }
  {
    // b two cells away (0.2 m): out of range (0.2 - 0.0362 - 0.035 = 0.129 > 0.1).
    const std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.2, 0.0})};
    expect_readings(read_rangefinders(spec, scene, bodies, 0), {});
  }
}

TEST(Rangefinders, NothingInRangeAndOwnBodyInvisible) {
  // Alone in open space: every ray starts inside the robot's own body and sees nothing.
  const StaticScene scene(walled_arena());
  const std::vector<BodyState> bodies{at_rest({0.3, -0.7}, 2.0)};
  const RangeReadings r = read_rangefinders(PiPuckSpec{}, scene, bodies, 0);
  for (const double reading : r) EXPECT_EQ(reading, 0.1);
}

TEST(Rangefinders, TouchingAWallStillReadsTheDistanceFromTheSensor) {
  // Pressed against the east wall (centre at 2.995 - 0.0362): sensor 7's origin is 0.0362 - 0.0333 =
  // 0.0029 from the face along x, so it reads 0.0029 / 0.9759512 = 0.0029715.
  const StaticScene scene(walled_arena());
  const std::vector<BodyState> bodies{at_rest({2.995 - 0.0362, 0.0})};
  const RangeReadings r = read_rangefinders(PiPuckSpec{}, scene, bodies, 0);
  EXPECT_NEAR(r[7], 0.0029715, 1e-7);
  EXPECT_NEAR(r[0], 0.0029715, 1e-7);
}

/// Every ray against every shape and every other robot, no fast path.
RangeReadings brute_force(const PiPuckSpec& spec, const StaticScene& scene, const std::vector<BodyState>& bodies,
                          std::size_t self) {
  RangeReadings readings;
  const Pose pose = bodies[self].pose;
  for (std::size_t k = 0; k < kRangefinderCount; ++k) {
    const RangefinderMount& m = spec.rangefinders[k];
    const Vec2 origin = pose.position + rotated(m.origin, pose.yaw);
    const Vec2 direction = rotated(m.direction * (1.0 / norm(m.direction)), pose.yaw);
    double nearest = spec.rangefinder_range;
    for (const StaticShape& shape : scene.shapes())
      if (const auto t = cast_ray(origin, direction, spec.rangefinder_range, shape)) nearest = std::min(nearest, *t);
    for (std::size_t j = 0; j < bodies.size(); ++j)
      if (j != self)
        if (const auto t = cast_ray(origin, direction, spec.rangefinder_range,
                                    Circle{bodies[j].pose.position, spec.body_radius}))
          nearest = std::min(nearest, *t);
    readings[k] = nearest;
  }
  return readings;
}

TEST(Rangefinders, FastPathAgreesWithTheFullCast) {
  const StaticScene scene(walled_arena({Box{"box-l", {-1.0, 0.5}, {0.4, 0.4}, 256}, Box{"box-s", {0.8, -0.9}, {0.2, 0.2}, 13},
                                        Cylinder{"cyl-l", {1.2, 1.1}, 0.2}, Cylinder{"cyl-s", {-1.5, -1.6}, 0.1}}));
  const PiPuckSpec spec;
  RandomStream random(stream_key(11, StreamKind::kNodePlacement, 0));
  int seen = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // Ten robots in a 1.2 m square somewhere in the arena (near walls and obstacles too), kept
    // outside static shapes and each other.
    const Vec2 centre{random.uniform(-2.3, 2.3), random.uniform(-2.3, 2.3)};
    std::vector<BodyState> bodies;
    while (bodies.size() < 10) {
      const Vec2 p = centre + Vec2{random.uniform(-0.6, 0.6), random.uniform(-0.6, 0.6)};
      bool clear = true;
      for (const StaticShape& shape : scene.shapes()) clear = clear && surface_distance(shape, p).distance > 0.0362;
      for (const BodyState& b : bodies) clear = clear && distance(b.pose.position, p) > 0.0724;
      if (clear) bodies.push_back(at_rest(p, random.uniform(-kPi, kPi)));
    }
    for (std::size_t self = 0; self < bodies.size(); ++self) {
      const RangeReadings expected = brute_force(spec, scene, bodies, self);
      const RangeReadings got = read_rangefinders(spec, scene, bodies, self);
      for (std::size_t k = 0; k < kRangefinderCount; ++k) {
        ASSERT_NEAR(got[k], expected[k], 1e-15) << "trial " << trial << " robot " << self << " sensor " << k;
        seen += expected[k] < 0.1 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(seen, 1000);
}

TEST(Rangefinders, ReadingAllAtOnceGivesEveryRobotsOwnReadings) {
  // read_all_rangefinders tests each pair of robots once; the readings must be those of
  // read_rangefinders bit for bit, in crowds (robots in reach of each other) and near walls.
  const StaticScene scene(walled_arena({Box{"box", {0.4, 0.3}, {0.2, 0.2}, 31}, Cylinder{"cyl", {-0.5, -0.4}, 0.1}}));
  const PiPuckSpec spec;
  RandomStream random(stream_key(12, StreamKind::kNodePlacement, 0));
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 centre{random.uniform(-2.6, 2.6), random.uniform(-2.6, 2.6)};
    std::vector<BodyState> bodies;
    while (bodies.size() < 10) {
      const Vec2 p = centre + Vec2{random.uniform(-0.4, 0.4), random.uniform(-0.4, 0.4)};
      bool clear = true;
      for (const StaticShape& shape : scene.shapes()) clear = clear && surface_distance(shape, p).distance > 0.0362;
      for (const BodyState& b : bodies) clear = clear && distance(b.pose.position, p) > 0.0724;
      if (clear) bodies.push_back(at_rest(p, random.uniform(-kPi, kPi)));
    }
    std::vector<RangeReadings> all(bodies.size());
    read_all_rangefinders(spec, scene, bodies, all);
    for (std::size_t self = 0; self < bodies.size(); ++self) {
      const RangeReadings one = read_rangefinders(spec, scene, bodies, self);
      for (std::size_t k = 0; k < kRangefinderCount; ++k) {
        ASSERT_EQ(all[self][k], one[k]) << "trial " << trial << " robot " << self << " sensor " << k;
        hits += one[k] < 0.1 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(hits, 5000);
}

}  // namespace
}  // namespace mcswarm
