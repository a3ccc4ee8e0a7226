// Tests of radio/radio_math: det_exp, det_log, det_log1p and det_log10 within their stated error
// against the C library's long-double functions (64-bit significands, far more accurate than the
// bound checked), over the ranges the link models use and beyond, exact values where the maths
// gives them, and the special cases.
#include "mcswarm/radio/radio_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "mcswarm/core/random.hpp"

namespace mcswarm::radio_math {
namespace {

// |computed - exact| in ulps of the exact value (rounded to a double); for results that are
// subnormal the ulp is the smallest subnormal.
double ulp_error(double computed, long double exact) {
  const double rounded = static_cast<double>(exact);
  const double ulp = std::nextafter(std::fabs(rounded), std::numeric_limits<double>::infinity()) - std::fabs(rounded);
  return static_cast<double>(std::fabs(static_cast<long double>(computed) - exact) / static_cast<long double>(ulp));
}

TEST(RadioMath, ExpWithinOneAndAHalfUlpFromUnderflowToOverflow) {
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 7001));
  for (int i = 0; i < 200000; ++i) {
    // Dense near 0 (the O-QPSK terms and SNRs), and across the whole range.
    const double x = i % 2 == 0 ? random.uniform(-60.0, 10.0) : random.uniform(-708.0, 709.7);
    const double error = ulp_error(det_exp(x), std::exp(static_cast<long double>(x)));
    ASSERT_LE(error, 1.5) << x;
  }
  EXPECT_EQ(det_exp(0.0), 1.0);
  EXPECT_EQ(det_exp(-0.0), 1.0);
  EXPECT_EQ(det_exp(1e-300), 1.0);
  EXPECT_EQ(det_exp(710.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(det_exp(-746.0), 0.0);
  EXPECT_EQ(det_exp(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isnan(det_exp(std::numeric_limits<double>::quiet_NaN())));
  // A subnormal result: within 1.5 ulp (of the smallest subnormal).
  EXPECT_LE(ulp_error(det_exp(-740.0), std::exp(-740.0L)), 1.5);
}

TEST(RadioMath, LogWithinOneAndAHalfUlpOverEveryBinade) {
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 7002));
  for (int i = 0; i < 200000; ++i) {
    // A random significand in a random binade from 2^-1074 (subnormal) to 2^1023.
    const int binade = static_cast<int>(random.uniform(-1074.0, 1023.0));
    const double x = std::ldexp(random.uniform(1.0, 2.0), binade);
    if (x == 0.0 || std::isinf(x)) continue;
    ASSERT_LE(ulp_error(det_log(x), std::log(static_cast<long double>(x))), 1.5) << x;
  }
  for (int i = 0; i < 100000; ++i) {  // around 1, where the models' arguments (1 - BER, uniforms) are
    const double x = random.uniform(0.5, 2.0);
    ASSERT_LE(ulp_error(det_log(x), std::log(static_cast<long double>(x))), 1.5) << x;
  }
  EXPECT_EQ(det_log(1.0), 0.0);
  EXPECT_EQ(det_log(2.0), 0x1.62e42fefa39efp-1);  // ln 2, correctly rounded
  EXPECT_EQ(det_log(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(det_log(std::numeric_limits<double>::infinity()), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(det_log(-1.0)));
  EXPECT_TRUE(std::isnan(det_log(std::numeric_limits<double>::quiet_NaN())));
}

TEST(RadioMath, Log1pKeepsItsAccuracyForTinyArguments) {
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 7003));
  for (int i = 0; i < 100000; ++i) {
    // -1 / (mean in ticks) for Gilbert-Elliott sojourns: from -1 to -1e-12, and small positive ones.
    const double y = i % 2 == 0 ? -std::ldexp(random.uniform(1.0, 2.0), static_cast<int>(random.uniform(-40.0, -1.0)))
                                : std::ldexp(random.uniform(1.0, 2.0), static_cast<int>(random.uniform(-60.0, 3.0)));
    ASSERT_LE(ulp_error(det_log1p(y), std::log1p(static_cast<long double>(y))), 3.0) << y;
  }
  EXPECT_EQ(det_log1p(0.0), 0.0);
  EXPECT_EQ(det_log1p(1e-20), 1e-20);
  EXPECT_EQ(det_log1p(-1.0), -std::numeric_limits<double>::infinity());
}

TEST(RadioMath, Log10OfPowersOfTenAndWithinTwoUlp) {
  for (int e = -20; e <= 20; ++e) {
    const double x = static_cast<double>(std::pow(10.0L, e));
    EXPECT_NEAR(det_log10(x), static_cast<double>(e), 4e-15 * std::max(1.0, std::fabs(static_cast<double>(e)))) << e;
  }
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 7004));
  for (int i = 0; i < 100000; ++i) {
    const double x = random.uniform(1.01, 1000.0);  // distances over the reference distance
    ASSERT_LE(ulp_error(det_log10(x), std::log10(static_cast<long double>(x))), 2.0) << x;
  }
}

}  // namespace
}  // namespace mcswarm::radio_math
