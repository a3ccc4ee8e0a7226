// Tests of core/geometry.hpp and core/tick.hpp.
#include "mcswarm/core/geometry.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Geometry, RotationByQuarterTurn) {
  const Vec2 r = rotated(Vec2{1.0, 0.0}, kPi / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-15);
  EXPECT_NEAR(r.y, 1.0, 1e-15);
}

TEST(Geometry, DotCrossNorm) {
  EXPECT_EQ(dot({1, 2}, {3, 4}), 11.0);
  EXPECT_EQ(cross({1, 0}, {0, 1}), 1.0);
  EXPECT_EQ(norm({3, 4}), 5.0);
  EXPECT_EQ(distance({1, 1}, {4, 5}), 5.0);
}

TEST(Geometry, WrapAngleIntoMinusPiPi) {
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-15);
}

TEST(Tick, ArithmeticWithDurations) {
  Tick t(1);
  t += Ticks(99);
  EXPECT_EQ(t.count(), 100);
  EXPECT_DOUBLE_EQ(t.seconds(), 1.0);
  EXPECT_EQ((Tick(120000) - Tick(0)), seconds_to_ticks(1200));
  EXPECT_LT(Tick(3), Tick(4));
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::milliseconds>(Ticks(1)).count(), 10);
}

}  // namespace
}  // namespace mcswarm
