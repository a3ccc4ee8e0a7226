#include "mcswarm/radio/radio_math.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace mcswarm::radio_math {
namespace {

// ln 2 = kLn2Hi + kLn2Lo; kLn2Hi has 32 significant bits (its low 21 bits are 0), so k * kLn2Hi is
// exact for |k| < 2^21 (every exponent of a double).
constexpr double kLn2Hi = 0x1.62e42feep-1;
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
constexpr double kInvLn2 = 0x1.71547652b82fep0;  // 1 / ln 2, rounded
constexpr double kInvLn10 = 0x1.bcb7b1526e50ep-2;  // 1 / ln 10, rounded
constexpr double kSqrtHalf = 0x1.6a09e667f3bcdp-1;

// 1 / n! for n = 0..13: n! is exact in a double for these n, so each coefficient is rounded once.
constexpr std::array<double, 14> kInverseFactorials = [] {
  std::array<double, 14> c{};
  double factorial = 1.0;
  for (std::size_t n = 0; n < c.size(); ++n) {
    if (n > 0) factorial *= static_cast<double>(n);
    c[n] = 1.0 / factorial;
  }
  return c;
}();

// 2 / (2 n + 3) for n = 0..9 (2/3, 2/5, ..., 2/21), each rounded once.
constexpr std::array<double, 10> kTwoOverOdd = [] {
  std::array<double, 10> c{};
  for (std::size_t n = 0; n < c.size(); ++n) c[n] = 2.0 / static_cast<double>(2 * n + 3);
  return c;
}();

}  // namespace

double det_exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.1332191019412) return 0.0;
  const double k = std::round(x * kInvLn2);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = kInverseFactorials.back();
  for (std::size_t n = kInverseFactorials.size() - 1; n-- > 0;) p = p * r + kInverseFactorials[n];
  return std::ldexp(p, static_cast<int>(k));
}

double det_log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [1/2, 1); exact, subnormals included
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  const double f = m - 1.0;  // exact: m is within a factor 2 of 1
  const double s = f / (2.0 + f);
  const double z = s * s;
  // ln(1 + f) = 2 s + s R with R = 2 z/3 + 2 z^2/5 + ...; and 2 s = f - f^2/2 + s f^2/2, so
  // ln(1 + f) = f - (f^2/2 - s (f^2/2 + R)): f exact, the rest a small correction.
  double series = kTwoOverOdd.back();
  for (std::size_t n = kTwoOverOdd.size() - 1; n-- > 0;) series = series * z + kTwoOverOdd[n];
  const double r = z * series;
  const double half_f_squared = 0.5 * f * f;
  const double log_m = f - (half_f_squared - s * (half_f_squared + r));
  const double exponent = static_cast<double>(e);
  return exponent * kLn2Hi + (exponent * kLn2Lo + log_m);
}

double det_log1p(double y) {
  const double u = 1.0 + y;
  if (u == 1.0) return y;  // |y| below half an ulp of 1: ln(1 + y) = y to within y^2 / 2
  return det_log(u) * (y / (u - 1.0));
}

double det_log10(double x) { return det_log(x) * kInvLn10; }

}  // namespace mcswarm::radio_math
