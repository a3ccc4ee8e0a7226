// Tests of robot/motion.hpp: the motion law of reference behaviour section 4.1, piece by piece and
// over whole ticks in open space (advance_bodies with no shapes near).
#include "mcswarm/robot/motion.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "mcswarm/robot/swarm_body.hpp"
#include "test_arena.hpp"

namespace mcswarm {
namespace {

using testing::at_rest;
using testing::straight;

using testing::kPi;

/// One robot alone in an empty arena.
class OneRobot : public ::testing::Test {
 protected:
  void tick(WheelCommand command) {
    advance_bodies(spec_, scene_, std::span(&body_, 1), std::span(&command, 1));
  }
  PiPuckSpec spec_;
  StaticScene scene_{Arena{}};
  BodyState body_ = at_rest({0, 0});
};

TEST(MotionTargets, FromWheelSpeeds) {
  const PiPuckSpec spec;
  const MotionTargets forward = motion_targets(spec, 0.0, straight(0.1));
  EXPECT_DOUBLE_EQ(forward.velocity.x, 0.1);
  EXPECT_DOUBLE_EQ(forward.velocity.y, 0.0);
  EXPECT_DOUBLE_EQ(forward.angular_velocity, 0.0);
  // Opposite wheels: Omega = (0.1 - (-0.1)) / 0.0565 = 3.5398 rad/s, no linear target.
  const MotionTargets spin = motion_targets(spec, 1.0, {-0.1, 0.1});
  EXPECT_NEAR(spin.angular_velocity, 3.5398230088, 1e-9);
  EXPECT_DOUBLE_EQ(norm(spin.velocity), 0.0);
  // Heading 90 degrees, wheels (0.02, 0.08): V = 0.05 along +y, Omega = 0.06 / 0.0565 = 1.0619 rad/s.
  const MotionTargets arc = motion_targets(spec, kPi / 2, {0.02, 0.08});
  EXPECT_NEAR(arc.velocity.x, 0.0, 1e-17);
  EXPECT_DOUBLE_EQ(arc.velocity.y, 0.05);
  EXPECT_NEAR(arc.angular_velocity, 1.0619469027, 1e-9);
}

TEST(MotionTargets, SpinsSkipTheSincosButNotASingleBit) {
  // With no linear speed the target velocity is a signed zero worked out without cos and sin; it
  // must carry exactly the signs cos(h) * speed and sin(h) * speed would, for +0 and -0 speeds,
  // at the quadrant boundaries and anywhere in [-pi, pi] (and beyond, where sincos is called).
  const PiPuckSpec spec;
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  std::vector<double> headings = {0.0, -0.0, kPi, -kPi, 4.0, -4.0, 3 * kPi};
  for (const double edge : {kPi / 2, -kPi / 2, kPi, -kPi, 0.0}) {
    double up = edge;
    double down = edge;
    for (int k = 0; k < 3; ++k) {
      up = std::nextafter(up, 10.0);
      down = std::nextafter(down, -10.0);
      headings.push_back(up);
      headings.push_back(down);
    }
  }
  for (int i = 0; i <= 2000; ++i) headings.push_back(-kPi + 2 * kPi * i / 2000.0);
  for (const double h : headings) {
    for (const WheelCommand c : {WheelCommand{-0.1, 0.1}, WheelCommand{0.07, -0.07}, WheelCommand{0.0, 0.0},
                                 WheelCommand{-0.0, -0.0}}) {
      const double speed = 0.5 * (c.left + c.right);
      const MotionTargets t = motion_targets(spec, h, c);
      ASSERT_EQ(bits(t.velocity.x), bits(std::cos(h) * speed)) << h;
      ASSERT_EQ(bits(t.velocity.y), bits(std::sin(h) * speed)) << h;
      ASSERT_EQ(t.angular_velocity, (c.right - c.left) / spec.wheel_base);
    }
  }
}

TEST(Substep, ServoLimitsFromTheSpec) {
  const Substep s = substep_of(PiPuckSpec{});
  EXPECT_DOUBLE_EQ(s.seconds, 0.002);                  // 10 ms / 5
  EXPECT_DOUBLE_EQ(s.max_velocity_change, 0.0075);     // 1.5 N * 0.002 s / 0.4 kg
  // 1.5 N m * 0.002 s / (0.4 * 0.0724^2 / 2 = 1.048352e-3 kg m^2) = 2.86163 rad/s
  EXPECT_NEAR(s.max_angular_velocity_change, 2.8616, 1e-4);
}

TEST(ApplyServos, ClampsTheLengthOfTheTwoDimensionalChange) {
  const Substep s = substep_of(PiPuckSpec{});
  BodyState body = at_rest({0, 0});
  apply_servos(body, MotionTargets{{0.1, 0.1}, 0.0}, s);
  // The change (0.1, 0.1) is cut to length 0.0075 along (1, 1)/sqrt(2): 0.0053033 per axis.
  EXPECT_NEAR(body.velocity.x, 0.0075 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(body.velocity.y, 0.0075 / std::sqrt(2.0), 1e-15);
  // A change within the limit is made in full.
  apply_servos(body, MotionTargets{{0.0055, 0.005}, -1.0}, s);
  EXPECT_DOUBLE_EQ(body.velocity.x, 0.0055);
  EXPECT_DOUBLE_EQ(body.velocity.y, 0.005);
  EXPECT_DOUBLE_EQ(body.angular_velocity, -1.0);
}

TEST(IntegratePose, MovesWithCurrentVelocityAndWrapsTheHeading) {
  const Substep s = substep_of(PiPuckSpec{});
  BodyState body{Pose{{1, 2}, kPi - 0.001}, {0.1, -0.05}, 3.0};
  integrate_pose(body, s);
  EXPECT_DOUBLE_EQ(body.pose.position.x, 1.0002);   // 1 + 0.1 * 0.002
  EXPECT_DOUBLE_EQ(body.pose.position.y, 1.9999);   // 2 - 0.05 * 0.002
  EXPECT_NEAR(body.pose.yaw, -kPi + 0.005, 1e-12);  // pi - 0.001 + 0.006, wrapped
}

TEST_F(OneRobot, AccelerationFromRest) {
  // Sub-step speeds (m/s) at which the body moves: tick 1: 0, 0.0075, 0.015, 0.0225, 0.03, sum 0.075,
  // times 0.002 s = 0.15 mm, ending at 0.0375 m/s. Tick 2: 0.0375 .. 0.0675, sum 0.2625 -> 0.525 mm,
  // ending at 0.075. Tick 3: 0.075, 0.0825, 0.09, 0.0975, 0.1, sum 0.445 -> 0.89 mm, ending at 0.1.
  const std::array<double, 3> speeds{0.0375, 0.075, 0.1};
  const std::array<double, 3> distances{0.15e-3, 0.525e-3, 0.89e-3};
  for (std::size_t t = 0; t < 3; ++t) {
    const double x_before = body_.pose.position.x;
    tick(straight(0.1));
    EXPECT_NEAR(body_.velocity.x, speeds[t], 1e-15) << "tick " << t + 1;
    EXPECT_NEAR(body_.pose.position.x - x_before, distances[t], 1e-15) << "tick " << t + 1;
  }
  // 1.565 mm after three ticks: 1.435 mm behind an instant start (3 mm).
  EXPECT_NEAR(body_.pose.position.x, 1.565e-3, 1e-15);
}

TEST_F(OneRobot, StraightLineAtOneMillimetrePerTick) {
  const double heading = degrees_to_radians(37.0);
  body_ = at_rest({0.5, -0.25}, heading);
  for (int t = 0; t < 3; ++t) tick(straight(0.1));
  for (int t = 0; t < 200; ++t) {
    const Vec2 before = body_.pose.position;
    tick(straight(0.1));
    const Vec2 step = body_.pose.position - before;
    EXPECT_NEAR(norm(step), 1e-3, 1e-15);
    EXPECT_NEAR(cross(unit_vector(heading), step), 0.0, 1e-15);  // along the heading (rounding only)
    EXPECT_DOUBLE_EQ(body_.pose.yaw, heading);
  }
}

TEST_F(OneRobot, SpinOnTheSpot) {
  // Omega = 0.2 / 0.0565 = 3.53982 rad/s. Tick 1: sub-step 1 turns 0 and the servo reaches 2.86163;
  // sub-step 2 turns 2.86163 * 0.002 = 0.0057233 and the servo reaches Omega; sub-steps 3-5 turn
  // 3 * 3.53982 * 0.002 = 0.0212389. Total 0.0269622 rad (1.545 degrees). Later ticks: 0.0353982.
  tick({-0.1, 0.1});
  EXPECT_NEAR(body_.pose.yaw, 0.0269622, 1e-7);
  double yaw = body_.pose.yaw;
  for (int t = 0; t < 50; ++t) {
    tick({-0.1, 0.1});
    EXPECT_NEAR(wrap_angle(body_.pose.yaw - yaw), 0.2 / 0.0565 * 0.01, 1e-12);
    EXPECT_GT(body_.pose.yaw, -kPi);
    EXPECT_LE(body_.pose.yaw, kPi);
    yaw = body_.pose.yaw;
  }
  EXPECT_DOUBLE_EQ(body_.pose.position.x, 0.0);  // no translation at all
  EXPECT_DOUBLE_EQ(body_.pose.position.y, 0.0);
  // The opposite direction turns clockwise at the same rate.
  for (int t = 0; t < 5; ++t) tick({0.1, -0.1});
  EXPECT_NEAR(body_.angular_velocity, -3.5398230088, 1e-9);
}

TEST_F(OneRobot, AngularRateIsTheWheelDifferenceOverTheWheelBase) {
  for (int t = 0; t < 5; ++t) tick({0.02, 0.08});
  EXPECT_NEAR(body_.angular_velocity, (0.08 - 0.02) / 0.0565, 1e-12);
  EXPECT_NEAR(norm(body_.velocity), 0.05, 1e-15);
}

TEST_F(OneRobot, TravelDirectionIsTheStartOfTickHeading) {
  // Already turning at Omega = 0.1 / 0.0565 and moving at 0.05 m/s along +x: within one tick the
  // heading advances by 0.0176991 rad but the target velocity stays (0.05, 0).
  body_ = BodyState{Pose{{0, 0}, 0.0}, {0.05, 0.0}, 0.1 / 0.0565};
  tick({0.0, 0.1});
  EXPECT_DOUBLE_EQ(body_.velocity.x, 0.05);
  EXPECT_DOUBLE_EQ(body_.velocity.y, 0.0);
  EXPECT_NEAR(body_.pose.position.x, 0.5e-3, 1e-15);
  EXPECT_NEAR(body_.pose.yaw, 0.1 / 0.0565 * 0.01, 1e-15);
  // The next tick's target is along the new heading.
  const double heading = body_.pose.yaw;
  tick({0.0, 0.1});
  EXPECT_NEAR(angle_of(body_.velocity), heading, 1e-12);
}

TEST_F(OneRobot, BrakingTakesThreeTicksAndCoasts) {
  for (int t = 0; t < 5; ++t) tick(straight(0.1));
  ASSERT_DOUBLE_EQ(body_.velocity.x, 0.1);
  // Sub-step speeds: 0.1, 0.0925, 0.085, 0.0775, 0.07 (0.85 mm), ending at 0.0625; then 0.0625 ..
  // 0.0325 (0.475 mm), ending at 0.025; then 0.025, 0.0175, 0.01, 0.0025, 0 (0.11 mm). 1.435 mm in all.
  const double x0 = body_.pose.position.x;
  const std::array<double, 3> speeds{0.0625, 0.025, 0.0};
  for (std::size_t t = 0; t < 3; ++t) {
    tick(straight(0.0));
    EXPECT_NEAR(body_.velocity.x, speeds[t], 1e-15);
  }
  EXPECT_NEAR(body_.pose.position.x - x0, 1.435e-3, 1e-15);
  tick(straight(0.0));
  EXPECT_NEAR(body_.pose.position.x - x0, 1.435e-3, 1e-15);  // at rest
}

}  // namespace
}  // namespace mcswarm
