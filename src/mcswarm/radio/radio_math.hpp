// Deterministic exp and log for the link models: the same bits on every IEEE-754 machine.
//
// The link models need exponentials and logarithms (path loss in dB, the O-QPSK curve, Gaussian
// quantiles, geometric sojourns), and the C library's exp, log, log10, log1p and pow are not
// specified to the bit (docs/determinism.md). core/det_math.hpp has sin, cos, atan2 and hypot but
// not these, so they are here, built the same way: only operations IEEE 754 specifies exactly
// (+ - * / of doubles rounded to nearest, comparisons, std::round, std::frexp and std::ldexp, which
// are exact or correctly rounded), in a fixed order, without fused multiply-add.
//
//  * det_exp(x): x = k ln2 + r with k = round(x / ln2) and ln2 = L1 + L2 (L1 with 32 significant
//    bits, so k L1 is exact for |k| < 2^21), |r| <= 0.347; e^r from its Taylor series to r^13
//    (truncation below 2^-58 relative) by Horner's rule; then scaled by 2^k (std::ldexp).
//  * det_log(x): x = 2^e m with m in [sqrt(1/2), sqrt(2)), f = m - 1 (exact), s = f / (2 + f);
//    ln m = 2 atanh s = 2 s + s R with R = 2 s^2/3 + 2 s^4/5 + ... + 2 s^20/21 (|s| <= 0.1716:
//    truncation below 2^-60 relative), evaluated as f - (f^2/2 - s (f^2/2 + R)) (fdlibm's
//    arrangement: f is exact, the rest a small correction); ln x = e L1 + (e L2 + ln m).
//  * det_log1p(y) = ln(1 + y), accurate for small |y| too: with u = 1 + y rounded,
//    ln u * y / (u - 1) (the rounding of u cancels to first order; Goldberg's method).
//  * det_log10(x) = det_log(x) * (1 / ln 10, rounded).
//
// Accuracy (tests/radio/radio_math_test.cpp checks these bounds against the C library's long-double
// functions over the whole range of det_exp and det_log and the ranges the models use of the
// others; the largest errors seen in 2 million samples each are in brackets): det_exp within
// 1.5 ulp [1.15], det_log 1.5 ulp [1.21], det_log1p 3 ulp [2.37], det_log10 2 ulp [1.76]. What the
// link models need is that every machine computes the same PDR, not its last bit. Special cases:
// det_exp(NaN) = NaN, det_exp(x) = +inf above 709.78 and 0 below -745.13; det_log(0) = -inf,
// det_log(x < 0) = NaN, det_log(+inf) = +inf; det_log1p(-1) = -inf.
//
// Should core/det_math gain exp and log, these become calls of those (one source of truth).
#pragma once

namespace mcswarm::radio_math {

[[nodiscard]] double det_exp(double x);
[[nodiscard]] double det_log(double x);
[[nodiscard]] double det_log1p(double y);
[[nodiscard]] double det_log10(double x);

}  // namespace mcswarm::radio_math
