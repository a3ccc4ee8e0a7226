// Tests of core/geometry.hpp and core/tick.hpp.
#include "mcswarm/core/geometry.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "mcswarm/core/random.hpp"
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

/// Whether two doubles have the same bits (so +0 and -0 differ, and so do NaNs of another sign).
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

TEST(Geometry, WrapAngleIsExactlyTheRemainder) {
  // wrap_angle skips the library call within +-2 pi; it must still give remainder's every bit,
  // at the switch points (+-pi, where the quotient 1/2 rounds to even 0; +-2 pi, whose zero takes
  // the sign of x), around them, and anywhere else.
  const double two_pi = 2 * kPi;
  std::vector<double> xs = {0.0, -0.0, kPi, -kPi, two_pi, -two_pi, 3 * kPi, -3 * kPi, 1e300, -1e-300};
  for (const double edge : {kPi, -kPi, two_pi, -two_pi, 3 * kPi, -3 * kPi}) {
    double up = edge;
    double down = edge;
    for (int k = 0; k < 4; ++k) {
      up = std::nextafter(up, 10.0 * kPi);
      down = std::nextafter(down, -10.0 * kPi);
      xs.push_back(up);
      xs.push_back(down);
    }
  }
  RandomStream random(stream_key(7, StreamKind::kNodePlacement, 0));
  for (int i = 0; i < 100000; ++i) xs.push_back(random.uniform(-5 * kPi, 5 * kPi));
  for (const double x : xs) ASSERT_TRUE(same_bits(wrap_angle(x), std::remainder(x, two_pi))) << x;
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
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
