// Tests of core/det_math.hpp: the documented error bounds over the whole domain, measured against
// the C library's long-double functions (64-bit or 113-bit significands: their own error is below
// 2^-11 ulp of a double); the special cases; and known answers, exact bits for fixed inputs, so
// that any platform or compiler that computed differently would show here.
#include "mcswarm/core/det_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

static_assert(std::numeric_limits<long double>::digits >= 64,
              "the reference needs a long double wider than double (x86-64: 64 bits, ARM64: 113)");

/// The error of `value` against the exact `reference`, in ulps of the double nearest the reference
/// (the ulp of a subnormal is 2^-1074).
double ulp_error(double value, long double reference) {
  const auto rounded = static_cast<double>(reference);
  if (std::isinf(rounded)) return value == rounded ? 0.0 : kInf;
  const int exponent = rounded == 0.0 ? -1074 : std::max(std::ilogb(rounded) - 52, -1074);
  return static_cast<double>(std::fabs(static_cast<long double>(value) - reference) / std::ldexp(1.0L, exponent));
}

/// The largest error seen and where.
struct WorstCase {
  double ulps = 0.0;
  double x = 0.0;
  double y = 0.0;
  void record(double error, double at_x, double at_y = 0.0) {
    if (error > ulps) *this = {error, at_x, at_y};
  }
};

/// A double with uniformly random significand and sign, exponent uniform in [min_exp, max_exp].
double random_double(RandomStream& random, int min_exp, int max_exp) {
  const auto exponent = min_exp + static_cast<int>(random.below(static_cast<std::uint64_t>(max_exp - min_exp + 1)));
  const double significand = 1.0 + random.uniform01();
  const double magnitude = std::ldexp(significand, exponent);
  return random.below(2) == 0 ? magnitude : -magnitude;
}

// --- sincos -------------------------------------------------------------------------------------

struct SinCosErrors {
  WorstCase sin;
  WorstCase cos;
  void check(double x) {
    const dmath::SinCos r = dmath::sincos(x);
    const long double lx = x;
    sin.record(ulp_error(r.sin, std::sin(lx)), x);
    cos.record(ulp_error(r.cos, std::cos(lx)), x);
  }
};

void expect_sincos_within_bound(const SinCosErrors& errors, const char* where) {
  EXPECT_LE(errors.sin.ulps, dmath::kSinCosMaxErrorUlp) << where << ": sin(" << std::hexfloat << errors.sin.x << ")";
  EXPECT_LE(errors.cos.ulps, dmath::kSinCosMaxErrorUlp) << where << ": cos(" << std::hexfloat << errors.cos.x << ")";
  std::printf("  %s: max error sin %.3f ulp at %a, cos %.3f ulp at %a\n", where, errors.sin.ulps, errors.sin.x,
              errors.cos.ulps, errors.cos.x);
}

TEST(DetSinCos, WithinBoundOnTheSimulationsAngles) {
  // Headings and heading errors: densely over [-2 pi, 2 pi], the range the simulation uses.
  SinCosErrors errors;
  constexpr int kSamples = 2'000'000;
  for (int i = 0; i <= kSamples; ++i) errors.check(-2 * kPi + 4 * kPi * i / kSamples);
  RandomStream random(1, StreamKind::kController);
  for (int i = 0; i < 1'000'000; ++i) errors.check(random.uniform(-2 * kPi, 2 * kPi));
  expect_sincos_within_bound(errors, "[-2 pi, 2 pi]");
}

TEST(DetSinCos, WithinBoundInEveryBinade) {
  // Every binade from 2^-40 (below 2^-27 the results are x and 1) to the largest doubles, both
  // signs, 4000 random significands each: the Cody-Waite and the Payne-Hanek reductions.
  SinCosErrors medium;
  SinCosErrors large;
  RandomStream random(2, StreamKind::kController);
  for (int exponent = -40; exponent <= 1023; ++exponent)
    for (int i = 0; i < 4000; ++i) {
      const double x = random_double(random, exponent, exponent);
      (std::fabs(x) < dmath::detail::kMediumReductionLimit ? medium : large).check(x);
    }
  expect_sincos_within_bound(medium, "|x| < 512");
  expect_sincos_within_bound(large, "|x| >= 512");
}

TEST(DetSinCos, WithinBoundNextToMultiplesOfHalfPi) {
  // The hardest arguments for the reduction: the doubles closest to k pi/2 (a few either side),
  // for k up to 2^20, and the double closest to a multiple of pi/2 of all (Kahan and McDonald):
  // 6381956970095103 2^797, about 2^-61 from one.
  SinCosErrors errors;
  const long double half_pi = std::numbers::pi_v<long double> / 2;
  for (long k = 1; k <= (1L << 20); k = k < 4096 ? k + 1 : k + 997) {
    const auto nearest = static_cast<double>(half_pi * static_cast<long double>(k));
    double x = nearest;
    for (int step = 0; step < 3; ++step) x = std::nextafter(x, 0.0);
    for (int step = 0; step < 7; ++step) {
      errors.check(x);
      errors.check(-x);
      x = std::nextafter(x, kInf);
    }
  }
  const double worst = std::ldexp(6381956970095103.0, 797);
  errors.check(worst);
  errors.check(-worst);
  errors.check(std::nextafter(worst, 0.0));
  errors.check(std::nextafter(worst, kInf));
  errors.check(0x1.6c6cbc45dc8dep5);  // the closest in the Cody-Waite range (tools/det_math_constants.py)
  expect_sincos_within_bound(errors, "next to k pi/2");
}

TEST(DetSinCos, WithinBoundAtTheReductionsEdges) {
  SinCosErrors errors;
  for (const double edge : {0x1p-27, kPi / 4, dmath::detail::kMediumReductionLimit, 0x1p52, 0x1p53, 0x1p1023}) {
    double x = edge;
    for (int step = 0; step < 20; ++step) x = std::nextafter(x, 0.0);
    for (int step = 0; step < 40; ++step) {
      errors.check(x);
      errors.check(-x);
      x = std::nextafter(x, kInf);
    }
  }
  errors.check(std::numeric_limits<double>::max());
  errors.check(std::numeric_limits<double>::denorm_min());
  errors.check(std::numeric_limits<double>::min());
  expect_sincos_within_bound(errors, "edges");
}

TEST(DetSinCos, SpecialCases) {
  const auto same_bits = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  EXPECT_TRUE(same_bits(dmath::sincos(0.0).sin, 0.0));
  EXPECT_TRUE(same_bits(dmath::sincos(-0.0).sin, -0.0));
  EXPECT_EQ(dmath::sincos(0.0).cos, 1.0);
  EXPECT_EQ(dmath::sincos(-0.0).cos, 1.0);
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(dmath::sincos(-tiny).sin, -tiny);
  EXPECT_EQ(dmath::sincos(-tiny).cos, 1.0);
  for (const double x : {kInf, -kInf}) {
    EXPECT_TRUE(same_bits(dmath::sincos(x).sin, kNaN));
    EXPECT_TRUE(same_bits(dmath::sincos(x).cos, kNaN));
  }
  const double payload = std::bit_cast<double>(std::uint64_t{0xfff8000000000123});
  EXPECT_TRUE(same_bits(dmath::sincos(payload).sin, payload));
  EXPECT_TRUE(same_bits(dmath::sincos(payload).cos, payload));
  // Odd and even: sin(-x) = -sin x, cos(-x) = cos x, bit for bit, in both reductions.
  RandomStream random(3, StreamKind::kController);
  for (int i = 0; i < 100000; ++i) {
    const double x = std::fabs(random_double(random, -30, 1023));
    EXPECT_TRUE(same_bits(dmath::sincos(-x).sin, -dmath::sincos(x).sin)) << std::hexfloat << x;
    EXPECT_TRUE(same_bits(dmath::sincos(-x).cos, dmath::sincos(x).cos)) << std::hexfloat << x;
  }
}

TEST(DetSinCos, BoundedByOne) {
  RandomStream random(4, StreamKind::kController);
  for (int i = 0; i < 1'000'000; ++i) {
    const dmath::SinCos r = dmath::sincos(random.uniform(-8.0, 8.0));
    ASSERT_LE(std::fabs(r.sin), 1.0);
    ASSERT_LE(std::fabs(r.cos), 1.0);
  }
}

// --- atan2 --------------------------------------------------------------------------------------

struct Atan2Errors {
  WorstCase worst;
  void check(double y, double x) {
    const double value = dmath::atan2(y, x);
    worst.record(ulp_error(value, std::atan2(static_cast<long double>(y), static_cast<long double>(x))), y, x);
  }
};

void expect_atan2_within_bound(const Atan2Errors& errors, const char* where) {
  EXPECT_LE(errors.worst.ulps, dmath::kAtan2MaxErrorUlp)
      << where << ": atan2(" << std::hexfloat << errors.worst.x << ", " << errors.worst.y << ")";
  std::printf("  %s: max error atan2 %.3f ulp at (%a, %a)\n", where, errors.worst.ulps, errors.worst.x, errors.worst.y);
}

TEST(DetAtan2, WithinBoundOnTheSimulationsVectors) {
  // Vectors to goals: every direction, lengths from 1 mm to 10 m.
  Atan2Errors errors;
  RandomStream random(5, StreamKind::kController);
  for (int i = 0; i < 2'000'000; ++i) {
    const double angle = random.uniform(-kPi, kPi);
    const double length = std::exp2(random.uniform(-10.0, 3.4));
    errors.check(length * std::sin(angle), length * std::cos(angle));
  }
  for (int i = 0; i < 1'000'000; ++i) errors.check(random.uniform(-6.0, 6.0), random.uniform(-6.0, 6.0));
  expect_atan2_within_bound(errors, "vectors");
}

TEST(DetAtan2, WithinBoundOverAllExponents) {
  // Both operands with random exponents over the whole range, ratios from 2^-2100 to 2^2100.
  Atan2Errors errors;
  RandomStream random(6, StreamKind::kController);
  for (int i = 0; i < 2'000'000; ++i) errors.check(random_double(random, -1074, 1023), random_double(random, -1074, 1023));
  // Close exponents: the reduction's interesting ratios, every binade.
  for (int exponent = -1074; exponent <= 1023; ++exponent)
    for (int i = 0; i < 500; ++i)
      errors.check(random_double(random, exponent, std::min(exponent + 1, 1023)),
                   random_double(random, std::max(exponent - 1, -1074), exponent));
  expect_atan2_within_bound(errors, "all exponents");
}

TEST(DetAtan2, WithinBoundAtTheReductionsThresholds) {
  // Ratios just below and above each threshold and each centre, the diagonal, the special path's
  // limit, and the powers of two below 0.2, where atan t falls just below the power of two that t
  // is just above (the largest errors, see atan2_kernel).
  Atan2Errors errors;
  RandomStream random(7, StreamKind::kController);
  std::vector<double> ratios(std::begin(dmath::detail::kAtanThreshold), std::end(dmath::detail::kAtanThreshold));
  ratios.insert(ratios.end(), {0.25, 0.5, 1.0, 0x1p-60});
  for (int k = 3; k <= 30; ++k) ratios.push_back(std::ldexp(1.0, -k));
  for (const double ratio : ratios)
    for (int i = 0; i < 20000; ++i) {
      const double x = 1.0 + random.uniform01();
      const double y = x * ratio * (1.0 + (random.uniform01() - 0.5) * 0x1p-40);
      for (const double sx : {1.0, -1.0})
        for (const double sy : {1.0, -1.0}) {
          errors.check(sy * y, sx * x);
          errors.check(sy * x, sx * y);
        }
    }
  expect_atan2_within_bound(errors, "thresholds");
}

TEST(DetAtan2, SpecialCasesAsC) {
  const auto same_bits = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  const double pi = dmath::detail::kPiHi;
  const double half_pi = dmath::detail::kPio2Hi;
  // Zeros and infinities give exactly what C's atan2 gives (C17 Annex F.10.1.4).
  const double specials[] = {0.0, -0.0, kInf, -kInf, 1.0, -1.0, 0x1p-1074, -0x1p-1074, 0x1p1023, -0x1p1023};
  for (const double y : specials)
    for (const double x : specials) {
      if (!(y == 0.0 || x == 0.0 || std::isinf(y) || std::isinf(x))) continue;
      EXPECT_TRUE(same_bits(dmath::atan2(y, x), std::atan2(y, x))) << "atan2(" << y << ", " << x << ")";
    }
  EXPECT_TRUE(same_bits(dmath::atan2(0.0, -0.0), pi));
  EXPECT_TRUE(same_bits(dmath::atan2(-0.0, -1.0), -pi));
  EXPECT_TRUE(same_bits(dmath::atan2(-1.0, 0.0), -half_pi));
  EXPECT_TRUE(same_bits(dmath::atan2(-0.0, 0.0), -0.0));
  const double payload = std::bit_cast<double>(std::uint64_t{0x7ff8000000000042});
  EXPECT_TRUE(same_bits(dmath::atan2(payload, 1.0), payload));
  EXPECT_TRUE(same_bits(dmath::atan2(1.0, payload), payload));
  EXPECT_TRUE(same_bits(dmath::atan2(payload, kNaN), payload));
  EXPECT_TRUE(same_bits(dmath::atan2(kInf, payload), payload));
  // Results stay in [-pi, pi] and are odd in y.
  RandomStream random(8, StreamKind::kController);
  for (int i = 0; i < 100000; ++i) {
    const double y = random_double(random, -1074, 1023);
    const double x = random_double(random, -1074, 1023);
    const double angle = dmath::atan2(y, x);
    ASSERT_LE(std::fabs(angle), pi);
    ASSERT_TRUE(same_bits(dmath::atan2(-y, x), -angle));
  }
}

// --- hypot --------------------------------------------------------------------------------------

TEST(DetHypot, WithinBoundOverAllExponents) {
  WorstCase worst;
  const auto check = [&](double x, double y) {
    worst.record(ulp_error(dmath::hypot(x, y), std::hypot(static_cast<long double>(x), static_cast<long double>(y))), x, y);
  };
  RandomStream random(9, StreamKind::kController);
  for (int i = 0; i < 1'000'000; ++i) check(random_double(random, -1074, 1023), random_double(random, -1074, 1023));
  for (int exponent = -1074; exponent <= 1023; ++exponent)
    for (int i = 0; i < 500; ++i)
      check(random_double(random, exponent, exponent), random_double(random, std::max(exponent - 27, -1074), exponent));
  for (int i = 0; i < 1'000'000; ++i) check(random.uniform(-6.0, 6.0), random.uniform(-6.0, 6.0));
  EXPECT_LE(worst.ulps, dmath::kHypotMaxErrorUlp) << "hypot(" << std::hexfloat << worst.x << ", " << worst.y << ")";
  std::printf("  max error hypot %.3f ulp at (%a, %a)\n", worst.ulps, worst.x, worst.y);
}

TEST(DetHypot, SpecialCases) {
  const auto same_bits = [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); };
  EXPECT_EQ(dmath::hypot(kInf, kNaN), kInf);
  EXPECT_EQ(dmath::hypot(kNaN, -kInf), kInf);
  EXPECT_TRUE(std::isnan(dmath::hypot(kNaN, 1.0)));
  EXPECT_TRUE(same_bits(dmath::hypot(0.0, -0.0), 0.0));
  EXPECT_EQ(dmath::hypot(-3.0, 0.0), 3.0);
  EXPECT_EQ(dmath::hypot(0.0, -0x1p-1074), 0x1p-1074);
  EXPECT_EQ(dmath::hypot(3.0, 4.0), 5.0);
  EXPECT_EQ(dmath::hypot(3e300, 4e300), 5e300);
  EXPECT_EQ(dmath::hypot(0x1.8p-1070, 0x1p-1069), 0x1.4p-1069);  // 3, 4 -> 5 in subnormal units of 2^-1071
  EXPECT_EQ(dmath::hypot(std::numeric_limits<double>::max(), std::numeric_limits<double>::max()), kInf);
}

// --- Known answers ------------------------------------------------------------------------------
// Exact bits of this implementation for fixed inputs. They were computed on x86-64 with g++ and
// must come out the same with every compiler on every IEEE-754 machine: a difference here is a
// platform dependence to fix, never a constant to update (unless the functions are changed on
// purpose, which changes the simulation's results too: bump the behaviour version).

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(DetMathKnownAnswers, SinCos) {
  struct Case {
    double x;
    std::uint64_t sin;
    std::uint64_t cos;
  };
  const Case cases[] = {
      {1.0, 0x3feaed548f090cee, 0x3fe14a280fb5068c},
      {-2.5, 0xbfe326af0dcfcab0, 0xbfe9a2f7ef858b7d},
      {0.1, 0x3fb98eaecb8bcb2c, 0x3fefd712f9a817c1},
      {3.141592653589793, 0x3ca1a62633145c07, 0xbff0000000000000},
      {0x1.6c6cbc45dc8dep5, 0x3ff0000000000000, 0xbc26d61b58c99c43},
      {1e22, 0xbfeb453ab76bf397, 0x3fe0be2cef01c8f4},
      {-0x1.fffffffffffffp1023, 0xbf7452fc98b34e97, 0xbfefffe62ecfab75},
      {6381956970095103.0 * 0x1p797, 0x3ff0000000000000, 0xbc214ae72e6ba22f},
  };
  for (const Case& c : cases) {
    const dmath::SinCos r = dmath::sincos(c.x);
    EXPECT_EQ(bits(r.sin), c.sin) << std::hexfloat << c.x;
    EXPECT_EQ(bits(r.cos), c.cos) << std::hexfloat << c.x;
  }
}

TEST(DetMathKnownAnswers, Atan2AndHypot) {
  struct Case {
    double y;
    double x;
    std::uint64_t atan2;
    std::uint64_t hypot;
  };
  const Case cases[] = {
      {1.0, 2.0, 0x3fddac670561bb4f, 0x4001e3779b97f4a8},
      {-3.0, -4.0, 0xc003fc176b7a8560, 0x4014000000000000},
      {0.3, -0.7, 0x4005e4c36ca0118a, 0x3fe85ed7614b038c},
      {2.0, 0.5, 0x3ff5368c951e9cfd, 0x40007e0f66afed07},
      {1e-300, 1e300, 0x0000000000000000, 0x7e37e43c8800759c},
      {-0x1.71075a3cdcf19p-1, 1.0, 0xbfe3fc176b7a8560, 0x3ff3b90c0e8c087e},
      {5e-324, -3e-320, 0x400921a4fbe5c98a, 0x00000000000017b8},
  };
  for (const Case& c : cases) {
    const double angle = dmath::atan2(c.y, c.x);
    const double length = dmath::hypot(c.x, c.y);
    EXPECT_EQ(bits(angle), c.atan2) << std::hexfloat << c.y << ", " << c.x;
    EXPECT_EQ(bits(length), c.hypot) << std::hexfloat << c.y << ", " << c.x;
  }
}

// --- Use -----------------------------------------------------------------------------------------

/// Calls of the C library's functions whose results are not exactly specified, in `code` (comments
/// already removed): `std::sin(`, `sin(`, `::sinf(` and so on, but not `dmath::sin...`, members
/// or other identifiers ending in such a name.
std::vector<std::string> inexact_libm_calls(const std::string& code) {
  static const std::vector<std::string> kNames = {
      "sin",  "cos",   "tan",  "asin",  "acos",  "atan", "atan2", "sinh", "cosh",   "tanh",  "asinh",  "acosh",
      "atanh", "exp",  "exp2", "expm1", "log",   "log2", "log10", "log1p", "pow",   "cbrt",  "hypot",  "erf",
      "erfc", "tgamma", "lgamma", "sincos"};
  std::vector<std::string> found;
  const auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; };
  for (std::size_t i = 0; i < code.size(); ++i) {
    if (!std::isalpha(static_cast<unsigned char>(code[i])) || (i > 0 && is_word(code[i - 1]))) continue;
    std::size_t end = i;
    while (end < code.size() && is_word(code[end])) ++end;
    std::string name = code.substr(i, end - i);
    std::size_t after = end;
    while (after < code.size() && code[after] == ' ') ++after;
    if (after >= code.size() || code[after] != '(') continue;
    std::string base = name;
    if (std::find(kNames.begin(), kNames.end(), base) == kNames.end() && base.size() > 1 &&
        (base.back() == 'f' || base.back() == 'l'))
      base.pop_back();
    if (std::find(kNames.begin(), kNames.end(), base) == kNames.end()) continue;
    // Qualified: only std:: and the global :: count; a member (.x, ->x) or another namespace does not.
    const std::string before = code.substr(i >= 7 ? i - 7 : 0, i >= 7 ? 7 : i);
    const bool std_call = before.size() >= 5 && before.substr(before.size() - 5) == "std::";
    const bool member = i > 0 && (code[i - 1] == '.' || code[i - 1] == '>');
    const bool other_namespace = !std_call && i >= 2 && code[i - 1] == ':' && code[i - 2] == ':' &&
                                 i >= 3 && is_word(code[i - 3]);
    if (member || other_namespace) continue;
    found.push_back(name);
  }
  return found;
}

/// `text` without // and /* */ comments and without string literals.
std::string code_only(const std::string& text) {
  std::string code;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 2, "//") == 0) {
      while (i < text.size() && text[i] != '\n') ++i;
      code += '\n';
    } else if (text.compare(i, 2, "/*") == 0) {
      const std::size_t close = text.find("*/", i + 2);
      i = close == std::string::npos ? text.size() : close + 1;
    } else if (text[i] == '"') {
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      code += "\"\"";
    } else {
      code += text[i];
    }
  }
  return code;
}

TEST(DetMathUse, TheScannerFindsLibmCalls) {
  EXPECT_EQ(inexact_libm_calls("x = std::atan2(y, x); z = sinf(a) + ::cos (b);"),
            (std::vector<std::string>{"atan2", "sinf", "cos"}));
  EXPECT_TRUE(inexact_libm_calls("dmath::sincos(a).cos; v.sin(); p->exp(1); cos_sign(1); expected(2); std::sqrt(4);")
                  .empty());
  EXPECT_EQ(code_only("a; // std::sin(x)\nb /* cos(y) */ \"exp(1)\" c"), "a; \nb  \"\" c");
}

TEST(DetMathUse, NoInexactLibmFunctionInTheSimulationOrItsOutputs) {
  // Everything the program computes goes through det_math.hpp; only exactly specified functions
  // (sqrt, fabs, floor, ceil, round, lround, remainder, fmod, copysign, nextafter, ldexp, ilogb)
  // may come from the C library. The tests and benchmarks compare against libm, so they may use it.
  std::vector<std::string> offenders;
  for (const char* top : {"src", "apps", "examples"}) {
    const std::filesystem::path root = std::filesystem::path(MCSWARM_SOURCE_DIR) / top;
    if (!std::filesystem::exists(root)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
      const auto extension = entry.path().extension();
      if (!entry.is_regular_file() || (extension != ".cpp" && extension != ".hpp" && extension != ".h")) continue;
      if (entry.path().stem() == "det_math") continue;  // where the replacements are defined
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      for (const std::string& call : inexact_libm_calls(code_only(text.str())))
        offenders.push_back(std::filesystem::relative(entry.path(), MCSWARM_SOURCE_DIR).string() + ": " + call);
    }
  }
  EXPECT_TRUE(offenders.empty()) << "use core/det_math.hpp instead of:\n" << ::testing::PrintToString(offenders);
}

}  // namespace
}  // namespace mcswarm
