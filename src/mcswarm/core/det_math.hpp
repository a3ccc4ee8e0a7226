// Deterministic elementary functions: the same bits for the same arguments on every IEEE-754 machine.
//
// The C library's sin, cos, atan2 and hypot are not specified to the bit: glibc, musl, macOS and
// the vendors' libraries round differently, and even glibc has changed its results between
// versions. A simulation that called them could give other runs on another machine. These are the
// project's own, built only from operations IEEE 754 specifies exactly (+ - * / and sqrt of doubles
// rounded to nearest, comparisons, exact conversions and bit manipulation), evaluated in a fixed
// order with no fused multiply-add (-ffp-contract=off), so every x86-64 or ARM64 machine, and
// every compiler we build with, gives the same bits (docs/determinism.md).
//
// | function     | maximum error (whole domain) | special cases                                          |
// |--------------|------------------------------|--------------------------------------------------------|
// | sincos(x)    | 0.9 ulp, sin and cos         | sin(+-0) = +-0, cos(+-0) = 1; +-inf -> NaN; NaN -> x    |
// | atan2(y, x)  | 1.6 ulp                      | as C's atan2 (C17 F.10.1.4): signed zeros, infinities; |
// |              |                              | NaN -> the NaN argument (y first)                      |
// | hypot(x, y)  | 2 ulp (relative 2^-52)       | +inf if either is +-inf (even with a NaN); NaN -> NaN  |
//
// "NaN" is the default quiet NaN with the sign bit clear (0x7ff8000000000000). The bounds come from
// the error analysis in the comments below; tests/core/det_math_test.cpp checks them against the C
// library's long-double functions (64-bit significands: their own error is 2^-11 ulp of a double)
// over the whole domain (dense samples of every binade, the doubles closest to multiples of pi/2,
// the reductions' edges and thresholds), where the largest errors seen are 0.80, 1.46 and 1.17 ulp.
// Its known-answer tests pin exact bits. bench/det_math_bench.cpp compares the speed with glibc's.
//
// How:
//  * sincos: x = k pi/2 + r with |r| <= pi/4. For |x| < 512 (every angle the simulation uses)
//    r comes from a three-part Cody-Waite reduction (pi/2 = P1 + P2 + P3 with 33, 33 and 53 bits,
//    so k P1 and k P2 are exact) carried as a double-double hi + lo; the double closest to a
//    multiple of pi/2 in that range, 0x1.6c6cbc45dc8dep5 (k = 29), has |r| = 2^-60.5, where the
//    reduction is still accurate to 2^-56.4 relative. From 512 on, the Payne-Hanek reduction with
//    1280 bits of 2/pi in exact integer arithmetic (det_math.cpp) gives r to 2^-62 relative or
//    better for any double. Then minimax polynomials: sin r = r + r^3 S(r^2) (S of degree 6, error
//    2^-61) and cos r = 1 - r^2/2 + r^4 C(r^2) (C of degree 5, error 2^-63.9) on |r| <= 0.7854.
//  * atan2: the ratio t = min(|x|,|y|) / max(|x|,|y|) in [0, 1] is reduced around one of
//    c = 0, 1/4, 1/2, 1 by atan t = atan c + atan t', t' = (t - c) / (1 + t c), computed with one
//    division as (min - c max) / (max + c min) (c is a power of two, so c max and c min are exact);
//    |t'| <= 0.2, where atan t' = t' + t'^3 A(t'^2) (A of degree 7, error 2^-63). The octant and
//    quadrant come from the signs and the swap, with the base angles stored as double-doubles.
//  * hypot: sqrt(x^2 + y^2), both scaled by a power of two when the squares could overflow or
//    underflow. Three roundings before the square root and one after: relative error below 2u.
//
// Besides + - * / and sqrt, the Payne-Hanek reduction and the special cases use scaleB and logB
// (std::ldexp, std::ilogb), which IEEE 754 also defines exactly, and integer arithmetic. Every
// constant is derived by tools/det_math_constants.py (mpmath); rerun it to check them.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace mcswarm::dmath {

/// The documented maximum errors (the table above), in ulps of the exact result; the tests check them.
inline constexpr double kSinCosMaxErrorUlp = 0.9;
inline constexpr double kAtan2MaxErrorUlp = 1.6;
inline constexpr double kHypotMaxErrorUlp = 2.0;

/// sin x and cos x of the same angle.
struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

[[nodiscard]] inline SinCos sincos(double x);
/// The angle of (x, y) in [-pi, pi], as C's atan2(y, x).
[[nodiscard]] inline double atan2(double y, double x);
/// sqrt(x^2 + y^2) without intermediate overflow or underflow.
[[nodiscard]] inline double hypot(double x, double y);

namespace detail {

// --- Constants (tools/det_math_constants.py) ---

inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
inline constexpr double kPio2Part1 = 0x1.921fb54400000p0;   // the first 33 bits of pi/2
inline constexpr double kPio2Part2 = 0x1.0b4611a600000p-34; // the next 33 bits
inline constexpr double kPio2Part3 = 0x1.3198a2e037073p-69; // the rest, rounded
inline constexpr double kPio2Hi = 0x1.921fb54442d18p0;      // pi/2 = kPio2Hi + kPio2Lo
inline constexpr double kPio2Lo = 0x1.1a62633145c07p-54;
inline constexpr double kPiHi = 0x1.921fb54442d18p1;        // pi = kPiHi + kPiLo
inline constexpr double kPiLo = 0x1.1a62633145c07p-53;

/// Arguments below this go through the Cody-Waite reduction, the rest through Payne-Hanek.
inline constexpr double kMediumReductionLimit = 0x1p9;

// sin r = r + r^3 S(r^2), |r| <= 0.7854: relative error 2^-61.05 with these rounded coefficients.
inline constexpr double kSin[] = {-0x1.5555555555555p-3, 0x1.1111111111068p-7,  -0x1.a01a019ffe281p-13,
                                  0x1.71de3a3359995p-19, -0x1.ae642bd6a91c8p-26, 0x1.6109617bb9d28p-33,
                                  -0x1.9fc9d7e0b1befp-41};
// cos r = 1 - r^2/2 + r^4 C(r^2), |r| <= 0.7854: error 2^-63.86.
inline constexpr double kCos[] = {0x1.555555555554bp-5,   -0x1.6c16c16c15015p-10, 0x1.a01a019c8f277p-16,
                                  -0x1.27e4f7f1935dcp-22, 0x1.1ee9dbd0ad0f9p-29,  -0x1.8fa6858639aa7p-37};
// atan t = t + t^3 A(t^2), |t| <= 0.2: relative error 2^-63.03.
inline constexpr double kAtan[] = {-0x1.5555555555551p-2, 0x1.9999999997ddfp-3,  -0x1.24924922aea40p-3,
                                   0x1.c71c6fc9687abp-4,  -0x1.745c828badc4cp-4, 0x1.3afa560f9ba25p-4,
                                   -0x1.0e8b42e2785ffp-4, 0x1.9bb69832db11ap-5};

// atan2's reduction centres c = 0, 1/4, 1/2, 1 and the ratios t above which each next one is used:
// 0.2, then the tangents of the midpoints between atan 1/4, atan 1/2 and atan 1. In every region
// c/2 <= t <= 2c (or c = 0), so t - c is exact by Sterbenz's lemma.
inline constexpr double kAtanCentre[] = {0.0, 0.25, 0.5, 1.0};
inline constexpr double kAtanThreshold[] = {0.2, 0x1.7acd608564de1p-2, 0x1.71075a3cdcf19p-1};

struct DoubleDouble {
  double hi;
  double lo;
};
// Per centre c, the base angle of each octant form (see atan2): atan c, pi/2 - atan c,
// pi - atan c, pi/2 + atan c, as hi + lo.
inline constexpr DoubleDouble kAtanBase[4][4] = {
    {{0.0, 0.0}, {kPio2Hi, kPio2Lo}, {kPiHi, kPiLo}, {kPio2Hi, kPio2Lo}},
    {{0x1.f5b75f92c80ddp-3, 0x1.8ab6e3cf7afbdp-57},
     {0x1.5368c951e9cfdp0, -0x1.96f47948a99f1p-54},
     {0x1.72c43f4b1650ap1, 0x1.c1b6f4f44e10bp-53},
     {0x1.d0d6a1369bd34p0, -0x1.a23602a65700cp-57}},
    {{0x1.dac670561bb4fp-2, 0x1.a2b7f222f65e2p-56},
     {0x1.1b6e192ebbe44p0, 0x1.b1b466a88828ep-54},
     {0x1.56c6e7397f5aep1, 0x1.660b64ece6f4bp-53},
     {0x1.0468a8ace4df6p1, 0x1.0620bf7406affp-55}},
    {{0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
     {0x1.921fb54442d18p-1, 0x1.1a62633145c07p-55},
     {0x1.2d97c7f3321d2p1, 0x1.a79394c9e8a0ap-54},
     {0x1.2d97c7f3321d2p1, 0x1.a79394c9e8a0ap-54}},
};

/// a + b = hi + lo exactly (Knuth's two-sum: no condition on the magnitudes).
inline DoubleDouble two_sum(double a, double b) {
  const double hi = a + b;
  const double a_part = hi - b;
  const double b_part = hi - a_part;
  return {hi, (a - a_part) + (b - b_part)};
}

// --- sin and cos ---

/// x = quadrant * pi/2 + (hi + lo) (mod 2 pi), |hi + lo| <= 0.7854, |lo| <= ulp(hi).
struct ReducedAngle {
  double hi;
  double lo;
  std::uint64_t quadrant;  ///< 0..3
};

/// The reduction of 2^-27 <= |x| < kMediumReductionLimit.
inline ReducedAngle reduce_medium(double x) {
  // k = round(x 2/pi), ties to even: adding 1.5 2^52 leaves no fraction bits (|x 2/pi| < 2^51).
  // An x within 2^-44 of an odd multiple of pi/4 may get the other neighbour; its r then lies
  // within 1e-13 beyond pi/4, which the polynomials cover.
  constexpr double kRoundingShift = 0x1.8p52;
  const double k = (x * kTwoOverPi + kRoundingShift) - kRoundingShift;
  const double a = x - k * kPio2Part1;  // k P1 exact (|k| < 2^9); the difference exact (Sterbenz)
  // a - k P2 (exact product) as an exact double-double: after cancellation |a| may be the smaller.
  const DoubleDouble r = two_sum(a, -(k * kPio2Part2));
  // The error: k (pi/2 - P1 - P2 - P3) <= 2^-118 and the rounding of k P3 and of the subtraction,
  // at most 2^-116.9 together, against |r| >= 2^-60.5: relative 2^-56.4.
  const double lo = r.lo - k * kPio2Part3;
  return {r.hi, lo, static_cast<std::uint64_t>(static_cast<std::int64_t>(k)) & 3U};
}

/// The reduction of |x| >= kMediumReductionLimit (finite): Payne-Hanek, in det_math.cpp.
ReducedAngle reduce_large(double x);

/// Estrin's scheme: the same sum as Horner's with a shorter dependency chain.
inline double sin_tail(double z) {
  const double z2 = z * z;
  const double z4 = z2 * z2;
  return ((kSin[0] + kSin[1] * z) + z2 * (kSin[2] + kSin[3] * z)) + z4 * ((kSin[4] + kSin[5] * z) + z2 * kSin[6]);
}
inline double cos_tail(double z) {
  const double z2 = z * z;
  const double z4 = z2 * z2;
  return ((kCos[0] + kCos[1] * z) + z2 * (kCos[2] + kCos[3] * z)) + z4 * (kCos[4] + kCos[5] * z);
}

/// sin(hi + lo) = sin hi + lo cos hi + O(lo^2), and lo cos hi = lo (1 - hi^2/2) to far below an
/// ulp. The tail T = hi z S + lo (1 - z/2) goes through five roundings (z, hi z, S's last
/// addition, the product, the sum), within 5.1 u |T| (u = 2^-53), and |T| = hi - sin hi <= 0.0783
/// (at pi/4): 0.40 ulp of results in [0.5, 1), 0.24 ulp of those below 0.5 (|T| <= 0.0236
/// there). The final addition rounds once more (0.5 ulp): 0.9 ulp in all.
inline double sin_kernel(double hi, double lo) {
  const double z = hi * hi;
  return hi + (hi * z * sin_tail(z) + lo * (1.0 - 0.5 * z));
}

/// cos(hi + lo) = cos hi - lo sin hi + O(lo^2). 1 - z/2 is formed with its rounding error
/// recovered exactly ((1 - w) is exact by Sterbenz's lemma, w >= 0.69), so besides the final
/// rounding (0.5 ulp) the errors are the rounding of z = hi^2, u z/2 <= 0.31 ulp, and those of the
/// small terms (|z^2 C| <= 0.016), below 0.09 ulp: 0.9 ulp in all.
inline double cos_kernel(double hi, double lo) {
  const double z = hi * hi;
  const double half_z = 0.5 * z;
  const double w = 1.0 - half_z;
  return w + (((1.0 - w) - half_z) + (z * z * cos_tail(z) - hi * lo));
}

/// The sine and cosine of quadrant pi/2 + r from those of r, without branches (quadrants of
/// steering angles are unpredictable): q = 1 swaps them and negates the cosine, q = 2 negates
/// both, q = 3 swaps them and negates the sine.
inline SinCos place_in_quadrant(double sin_r, double cos_r, std::uint64_t quadrant) {
  const std::uint64_t swap = 0 - (quadrant & 1U);  // all ones when odd
  const auto s = std::bit_cast<std::uint64_t>(sin_r);
  const auto c = std::bit_cast<std::uint64_t>(cos_r);
  const std::uint64_t sin_bits = (s & ~swap) | (c & swap);
  const std::uint64_t cos_bits = (c & ~swap) | (s & swap);
  const std::uint64_t sin_sign = (quadrant & 2U) << 62;
  const std::uint64_t cos_sign = ((quadrant + 1) & 2U) << 62;
  return {std::bit_cast<double>(sin_bits ^ sin_sign), std::bit_cast<double>(cos_bits ^ cos_sign)};
}

/// sincos of +-inf, NaN and |x| >= kMediumReductionLimit (det_math.cpp).
SinCos sincos_large(double x);

// --- atan2 ---

/// atan2 of zeros, infinities, NaN and of operands whose reduction could overflow or lose bits
/// (det_math.cpp).
double atan2_special(double y, double x);
/// atan2 once num = min(|x|, |y|) and den = max(|x|, |y|) satisfy den in [2^-960, 2^1000] and
/// num >= 2^-60 den, where c den and c num below are exact.
///
/// With t = num / den: atan t = atan c + atan t', t' = (t - c) / (1 + t c) = N / D with
/// N = num - c den (exact: c is 0 or a power of two, and Sterbenz's lemma) and D = den + c num
/// (rounded). So t' is within 2 u |t'| (u = 2^-53) of its value, from D and the division; the
/// result is base +- (t' + tail), with the base angle's hi and t' added exactly (two-sum), so the
/// error is that 2 u |t'| plus the final rounding (0.5 ulp) plus below 0.03 ulp from the tail
/// (|tail| <= |t'|^3 / 3 <= 0.0027) and the polynomial (2^-63). Where c > 0, |t'| is at most 0.33
/// of the result (at t = 0.3696: t' = 0.1163 against 0.3543), within 0.97 ulp in all. Where c = 0
/// the result is t' + tail itself, and t' = num / den is within 0.5 ulp of t'; that is one ulp of
/// the result where atan t falls just below the power of two above which t lies, hence 1.5 ulp.
inline double atan2_kernel(double num, double den, bool swapped, bool x_negative, bool y_negative) {
  const int centre = static_cast<int>(num > kAtanThreshold[0] * den) + static_cast<int>(num > kAtanThreshold[1] * den) +
                     static_cast<int>(num > kAtanThreshold[2] * den);
  const double c = kAtanCentre[centre];
  const double t = (num - c * den) / (den + c * num);
  const double z = t * t;
  const double z2 = z * z;
  const double z4 = z2 * z2;
  const double poly = ((kAtan[0] + kAtan[1] * z) + z2 * (kAtan[2] + kAtan[3] * z)) +
                      z4 * ((kAtan[4] + kAtan[5] * z) + z2 * (kAtan[6] + kAtan[7] * z));
  const double tail = t * z * poly;
  // The four octant forms: atan c + atan t' (x > 0, |y| <= |x|), pi/2 - atan c - atan t'
  // (|y| > |x|), pi - atan c - atan t' (x < 0), pi/2 + atan c + atan t' (both).
  const int form = static_cast<int>(swapped) + 2 * static_cast<int>(x_negative);
  const DoubleDouble& base = kAtanBase[centre][form];
  const bool subtract = swapped != x_negative;
  const DoubleDouble sum = two_sum(base.hi, subtract ? -t : t);
  const double angle = sum.hi + (sum.lo + (base.lo + (subtract ? -tail : tail)));
  return y_negative ? -angle : angle;
}

// --- hypot ---

/// hypot of zeros, infinities, NaN, and of squares that would overflow or underflow (det_math.cpp).
double hypot_special(double x, double y);

}  // namespace detail

inline SinCos sincos(double x) {
  const double ax = std::fabs(x);
  if (!(ax < detail::kMediumReductionLimit)) [[unlikely]]
    return detail::sincos_large(x);
  // sin x = x (1 - x^2/6) and cos x = 1 - x^2/2 round to x and 1 (for x = +-0 too).
  if (ax < 0x1p-27) [[unlikely]]
    return {x, 1.0};
  const detail::ReducedAngle r = detail::reduce_medium(x);
  return detail::place_in_quadrant(detail::sin_kernel(r.hi, r.lo), detail::cos_kernel(r.hi, r.lo), r.quadrant);
}

inline double atan2(double y, double x) {
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool swapped = ay > ax;  // false if either is NaN
  const double num = swapped ? ax : ay;
  const double den = swapped ? ay : ax;
  // Zeros, infinities, NaN (which fails every comparison) and extreme magnitudes or ratios go to
  // the special path.
  if (!(num >= den * 0x1p-60 && den >= 0x1p-960 && den <= 0x1p1000)) [[unlikely]]
    return detail::atan2_special(y, x);
  return detail::atan2_kernel(num, den, swapped, std::signbit(x), std::signbit(y));
}

inline double hypot(double x, double y) {
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  const bool swapped = ay > ax;
  const double small = swapped ? ax : ay;
  const double big = swapped ? ay : ax;
  if (!(small >= 0x1p-500 && big <= 0x1p500)) [[unlikely]]
    return detail::hypot_special(x, y);
  return std::sqrt(ax * ax + ay * ay);
}

}  // namespace mcswarm::dmath
