// The rarely used parts of det_math.hpp: the Payne-Hanek reduction for large arguments and the
// special cases of atan2 and hypot.
#include "mcswarm/core/det_math.hpp"

#include <array>
#include <limits>

#include "mcswarm/core/assert.hpp"

namespace mcswarm::dmath::detail {
namespace {

// The first 1280 fraction bits of 2/pi, most significant first (tools/det_math_constants.py).
// x = m 2^e needs the bits from 2^-(e - 1) on, and e <= 971.
constexpr std::array<std::uint64_t, 20> kTwoOverPiBits = {
    0xa2f9836e4e441529, 0xfc2757d1f534ddc0, 0xdb6295993c439041, 0xfe5163abdebbc561,
    0xb7246e3a424dd2e0, 0x06492eea09d1921c, 0xfe1deb1cb129a73e, 0xe88235f52ebb4484,
    0xe99c7026b45f7e41, 0x3991d639835339f4, 0x9c845f8bbdf9283b, 0x1ff897ffde05980f,
    0xef2f118b5a0a6d1f, 0x6d367ecf27cb09b7, 0x4f463f669e5fea2d, 0x7527bac7ebe5f17b,
    0x3d0739f78a5292ea, 0x6bfb5fb11f8d5d08, 0x56033046fc7b6bab, 0xf0cfbc209af4361d,
};

/// The 128-bit product of two 64-bit words, from 32-bit halves (no compiler extension needed).
struct Product128 {
  std::uint64_t hi;
  std::uint64_t lo;
};
Product128 multiply(std::uint64_t a, std::uint64_t b) {
  const std::uint64_t a_lo = a & 0xffffffffU, a_hi = a >> 32;
  const std::uint64_t b_lo = b & 0xffffffffU, b_hi = b >> 32;
  const std::uint64_t lo_lo = a_lo * b_lo;
  const std::uint64_t hi_lo = a_hi * b_lo;
  const std::uint64_t lo_hi = a_lo * b_hi;
  const std::uint64_t hi_hi = a_hi * b_hi;
  const std::uint64_t middle = (lo_lo >> 32) + (hi_lo & 0xffffffffU) + (lo_hi & 0xffffffffU);
  return {hi_hi + (hi_lo >> 32) + (lo_hi >> 32) + (middle >> 32), (middle << 32) | (lo_lo & 0xffffffffU)};
}

/// Bits `first`.. `first + 63` (1-based fraction positions) of 2/pi as one word.
std::uint64_t two_over_pi_word(int first) {
  const int index = (first - 1) / 64;
  const int offset = (first - 1) % 64;
  const std::uint64_t high = kTwoOverPiBits[static_cast<std::size_t>(index)];
  if (offset == 0) return high;
  return (high << offset) | (kTwoOverPiBits[static_cast<std::size_t>(index) + 1] >> (64 - offset));
}

/// a * b = hi + lo exactly (Dekker's product from 26-bit halves; no overflow or underflow here).
DoubleDouble exact_product(double a, double b) {
  constexpr double kSplitter = 0x1p27 + 1.0;
  const double a_scaled = kSplitter * a;
  const double a_hi = a_scaled - (a_scaled - a);
  const double a_lo = a - a_hi;
  const double b_scaled = kSplitter * b;
  const double b_hi = b_scaled - (b_scaled - b);
  const double b_lo = b - b_hi;
  const double p = a * b;
  return {p, ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo};
}

}  // namespace

ReducedAngle reduce_large(double x) {
  // |x| = m 2^e with m a 53-bit integer (|x| >= 512 is normal). x 2/pi = sum_j b_j m 2^(e - j)
  // over the bits b_j of 2/pi; the terms with e - j >= 2 are multiples of 4 and drop out
  // (mod 2 pi), and those beyond j = e + 190 add less than 2^-137. So the bits j = first ..
  // first + 191, first = max(1, e - 1), times m give x 2/pi mod 4 to 2^-137.
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const int e = static_cast<int>((bits >> 52) & 0x7ff) - 1075;
  const std::uint64_t m = (bits & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1} << 52);
  const int first = e - 1 > 1 ? e - 1 : 1;

  // P = m * W, W the 192-bit window: four words, p[3] most significant.
  // Word w of P gets the low half of m times W's word w and the high half of the one before.
  std::array<std::uint64_t, 4> p{};
  for (std::size_t w = 0; w < 3; ++w) {  // W's words from the least significant
    const Product128 product = multiply(m, two_over_pi_word(first + 64 * (2 - static_cast<int>(w))));
    const std::uint64_t sum = p[w] + product.lo;
    p[w] = sum;
    p[w + 1] = product.hi + (sum < product.lo ? 1 : 0);  // product.hi < 2^53: no overflow
  }
  // P has `fraction` bits after the binary point (of x 2/pi); keep 2 integer + 126 fraction bits.
  const int fraction = first + 191 - e;
  const int shift = fraction - 126;  // 64 .. 109
  const auto word_at = [&](int bit) -> std::uint64_t {  // 64 bits of P from bit `bit` upwards
    const int index = bit / 64;
    const int offset = bit % 64;
    const std::uint64_t low = p[static_cast<std::size_t>(index)] >> offset;
    if (offset == 0 || index + 1 > 3) return low;
    return low | (p[static_cast<std::size_t>(index) + 1] << (64 - offset));
  };
  const std::uint64_t top = word_at(shift + 64);  // 2 integer bits, then 62 fraction bits
  const std::uint64_t low = word_at(shift);

  // Round to the nearest quadrant k (mod 4); the rest, in [-1/2, 1/2), as a signed 128-bit number.
  const std::uint64_t quadrant = ((top + (std::uint64_t{1} << 61)) >> 62) & 3U;
  std::uint64_t rest_hi = top - (quadrant << 62);
  std::uint64_t rest_lo = low;
  const bool negative = (rest_hi >> 63) != 0;
  if (negative) {  // two's complement negation of the 128-bit pair
    rest_lo = ~rest_lo + 1;
    rest_hi = ~rest_hi + (rest_lo == 0 ? 1 : 0);
  }
  // The magnitude in units of 2^-126 quadrants, as hi + lo: the leading 53 bits, then the next 53.
  // It is never 0 for a double: no double is that close to a multiple of pi/2 (|r| > 2^-62).
  MCSWARM_ASSERT(rest_hi != 0 || rest_lo != 0, "Payne-Hanek reduction to an exact multiple of pi/2");
  const int leading = rest_hi != 0 ? std::countl_zero(rest_hi) : 64 + std::countl_zero(rest_lo);
  std::uint64_t norm_hi = rest_hi;
  std::uint64_t norm_lo = rest_lo;
  if (leading >= 64) {
    norm_hi = rest_lo << (leading - 64);
    norm_lo = 0;
  } else if (leading > 0) {
    norm_hi = (rest_hi << leading) | (rest_lo >> (64 - leading));
    norm_lo = rest_lo << leading;
  }
  const std::uint64_t first53 = norm_hi >> 11;
  const std::uint64_t next53 = ((norm_hi & 0x7ff) << 42) | (norm_lo >> 22);
  // first53 stands for 2^(128 - 53 - leading - 126) = 2^-(51 + leading) quadrants.
  const double unit = std::ldexp(1.0, -51 - leading);
  const double quadrants_hi = static_cast<double>(first53) * unit;
  const double quadrants_lo = static_cast<double>(next53) * (unit * 0x1p-53);

  // r = (quadrants_hi + quadrants_lo) pi/2 as a double-double.
  const DoubleDouble product = exact_product(quadrants_hi, kPio2Hi);
  const double tail = product.lo + (quadrants_hi * kPio2Lo + quadrants_lo * kPio2Hi);
  double hi = product.hi + tail;
  double lo = tail - (hi - product.hi);
  std::uint64_t q = quadrant;
  if (negative) {
    hi = -hi;
    lo = -lo;
  }
  if (std::signbit(x)) {  // x = -|x| = (-k) pi/2 + (-r)
    hi = -hi;
    lo = -lo;
    q = (4 - q) & 3U;
  }
  return {hi, lo, q};
}

SinCos sincos_large(double x) {
  if (std::isnan(x)) return {x, x};
  if (std::isinf(x)) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    return {kNaN, kNaN};
  }
  const ReducedAngle r = reduce_large(x);
  return place_in_quadrant(sin_kernel(r.hi, r.lo), cos_kernel(r.hi, r.lo), r.quadrant);
}

double atan2_special(double y, double x) {
  if (std::isnan(y)) return y;
  if (std::isnan(x)) return x;
  const bool x_negative = std::signbit(x);
  if (std::isinf(y)) {
    // pi/4 and 3 pi/4 correctly rounded.
    const double angle = std::isinf(x) ? (x_negative ? kAtanBase[3][2].hi : kAtanBase[3][0].hi) : kPio2Hi;
    return std::copysign(angle, y);
  }
  if (std::isinf(x)) return std::copysign(x_negative ? kPiHi : 0.0, y);
  if (y == 0.0) return std::copysign(x_negative ? kPiHi : 0.0, y);
  if (x == 0.0) return std::copysign(kPio2Hi, y);

  // Both finite and non-zero, but tiny or huge. Far apart (ratio below 2^-60), atan t = t to
  // within 2^-120 relative, so the ratio itself, correctly rounded even where it underflows, is the
  // reduced angle. Otherwise scaling both by one power of two is exact (the smaller stays normal)
  // and brings them into the kernel's range.
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool swapped = ay > ax;
  const double num = swapped ? ax : ay;
  const double den = swapped ? ay : ax;
  const bool y_negative = std::signbit(y);
  if (num < den * 0x1p-60) {
    const double t = num / den;
    const DoubleDouble& base = kAtanBase[0][static_cast<int>(swapped) + 2 * static_cast<int>(x_negative)];
    const double angle = base.hi + (base.lo + (swapped != x_negative ? -t : t));
    return y_negative ? -angle : angle;
  }
  const int exponent = std::ilogb(den);
  return atan2_kernel(std::ldexp(num, -exponent), std::ldexp(den, -exponent), swapped, x_negative, y_negative);
}

double hypot_special(double x, double y) {
  if (std::isinf(x) || std::isinf(y)) return std::numeric_limits<double>::infinity();
  if (std::isnan(x)) return x;
  if (std::isnan(y)) return y;
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const double big = ax > ay ? ax : ay;
  if (big == 0.0) return 0.0;
  // Scale by the power of two that brings the larger into [1, 2): exact for it, and for the smaller
  // unless that one underflows, when its square is below 2^-1000 of the larger's and cannot matter.
  // Scaling back rounds once more only where the result overflows or is subnormal.
  const int exponent = std::ilogb(big);
  const double sx = std::ldexp(ax, -exponent);
  const double sy = std::ldexp(ay, -exponent);
  return std::ldexp(std::sqrt(sx * sx + sy * sy), exponent);
}

}  // namespace mcswarm::dmath::detail
