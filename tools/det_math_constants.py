#!/usr/bin/python3
"""Derives every constant of src/mcswarm/core/det_math.{hpp,cpp} from first principles (mpmath).

Run it with Debian's Python (python3-mpmath):

    /usr/bin/python3 tools/det_math_constants.py

It prints, as C++ hexadecimal floating-point literals:

  * the splits of pi/2 for the Cody-Waite argument reduction of sin/cos: P1 and P2 with 33
    significant bits each (so that k * P1 and k * P2 are exact for |k| < 2^20), P3 the rest rounded
    to 53 bits; and pi/2 as a double-double for the Payne-Hanek reduction;
  * the bits of 2/pi as 64-bit words for the Payne-Hanek reduction;
  * minimax polynomial coefficients (Remez exchange on the weighted error, then rounded to double)
    for the sin, cos and atan kernels, with the maximum relative error of the rounded polynomial;
  * the base angles of atan2 as double-doubles;
  * the worst case of the Cody-Waite reduction: the double in (pi/4, 512) closest to a multiple of
    pi/2, and the relative error the three-part reduction makes there.

The committed constants are the output of this script; rerunning it must reproduce them. Nothing
here runs at build time.
"""

import mpmath
from mpmath import mp, mpf

mp.prec = 200


def hexd(x):
    """x rounded to the nearest double, as a C++ hexadecimal literal."""
    return float(x).hex().replace("+", "")


def to_double(x):
    return mpf(float(x))


def round_to_bits(x, bits):
    """x rounded to `bits` significant bits."""
    if x == 0:
        return mpf(0)
    e = mpmath.floor(mpmath.log(abs(x), 2))
    scale = mpf(2) ** (bits - 1 - e)
    return mpmath.nint(x * scale) / scale


# --- pi/2 splits -------------------------------------------------------------------------------

PIO2 = mp.pi / 2
P1 = round_to_bits(PIO2, 33)
P2 = round_to_bits(PIO2 - P1, 33)
P3 = to_double(PIO2 - P1 - P2)
PIO2_HI = to_double(PIO2)
PIO2_LO = to_double(PIO2 - PIO2_HI)
TWO_OVER_PI = to_double(2 / mp.pi)


def two_over_pi_words(count):
    """The first 64 * count fraction bits of 2/pi, most significant word first."""
    with mp.workprec(64 * count + 64):
        value = int(mpmath.floor((2 / mp.pi) * mpf(2) ** (64 * count)))
    return [(value >> (64 * (count - 1 - i))) & ((1 << 64) - 1) for i in range(count)]


# --- Remez exchange -----------------------------------------------------------------------------


def remez(target, weight, degree, lo, hi, iterations=8):
    """Coefficients c_0..c_degree minimising max |weight(z) * (sum c_i z^i - target(z))| on [lo, hi]."""
    n = degree + 2
    ref = [(lo + hi) / 2 - (hi - lo) / 2 * mpmath.cos(mp.pi * i / (n - 1)) for i in range(n)]
    grid = [lo + (hi - lo) * mpf(i) / 2000 for i in range(2001)]
    coeffs = None
    for _ in range(iterations):
        # Solve sum c_j z_i^j + (-1)^i E / w(z_i) = f(z_i).
        rows = []
        rhs = []
        for i, z in enumerate(ref):
            rows.append([z**j for j in range(degree + 1)] + [(-1) ** i / weight(z)])
            rhs.append(target(z))
        solution = mpmath.lu_solve(mpmath.matrix(rows), mpmath.matrix(rhs))
        coeffs = [solution[j] for j in range(degree + 1)]

        def err(z):
            return weight(z) * (poly(coeffs, z) - target(z))

        # New reference: the extrema of the error, one per sign change.
        values = [err(z) for z in grid]
        extrema = []
        start = 0
        for i in range(1, len(grid) + 1):
            if i == len(grid) or (values[i] > 0) != (values[start] > 0):
                best = max(range(start, i), key=lambda j: abs(values[j]))
                extrema.append(grid[best])
                start = i
        if len(extrema) < n:
            break
        # Keep the n consecutive extrema with the largest minimum (usually all of them).
        while len(extrema) > n:
            if abs(err(extrema[0])) < abs(err(extrema[-1])):
                extrema.pop(0)
            else:
                extrema.pop()
        ref = [golden_refine(err, z, (hi - lo) / 2000, lo, hi) for z in extrema]
    return coeffs


def golden_refine(err, z, step, lo, hi):
    """The point near z where |err| is largest (on a fine local grid)."""
    best = z
    for _ in range(3):
        candidates = [max(lo, min(hi, best + step * mpf(k) / 20)) for k in range(-20, 21)]
        best = max(candidates, key=lambda c: abs(err(c)))
        step /= 20
    return best


def poly(coeffs, z):
    result = mpf(0)
    for c in reversed(coeffs):
        result = result * z + c
    return result


def max_weighted_error(coeffs, target, weight, lo, hi):
    grid = [lo + (hi - lo) * mpf(i) / 20000 for i in range(20001)]
    return max(abs(weight(z) * (poly(coeffs, z) - target(z))) for z in grid)


def series(terms):
    """A function of z summing terms(k) for k = 0, 1, ... until they vanish."""

    def f(z):
        total = mpf(0)
        k = 0
        while True:
            term = terms(k, z)
            total += term
            if abs(term) < mpf(2) ** -300 and k > 4:
                return total
            k += 1

    return f


# sin(r) = r + r^3 S(r^2): S(z) = sum_k (-1)^(k+1) z^(k-1) / (2k+1)!, k >= 1.
SIN_TAIL = series(lambda k, z: (-1) ** (k + 1) * z**k / mpmath.factorial(2 * k + 3))
# cos(r) = 1 - r^2/2 + r^4 C(r^2): C(z) = sum_k (-1)^k z^(k-2) / (2k)!, k >= 2.
COS_TAIL = series(lambda k, z: (-1) ** k * z**k / mpmath.factorial(2 * k + 4))
# atan(t) = t + t^3 A(t^2): A(z) = sum_k (-1)^k z^(k-1) / (2k+1), k >= 1.
ATAN_DEGREE = 7
ATAN_TAIL = series(lambda k, z: (-1) ** (k + 1) * z**k / (2 * k + 3))


def fit(name, target, weight, degree, lo, hi):
    """Minimax coefficients in double. The constant term is rounded first and the others refitted
    around it: its rounding error would otherwise dominate (it is the largest coefficient)."""
    # The reference points stay off z = 0, where the relative weight of sin and atan vanishes.
    fit_lo = hi * mpf(10) ** -4
    lead = to_double(remez(target, weight, degree, fit_lo, hi)[0])
    rest = remez(lambda z: (target(z) - lead) / z, lambda z: weight(z) * z, degree - 1, fit_lo, hi)
    rounded = [lead] + [to_double(c) for c in rest]
    error = max_weighted_error(rounded, target, weight, lo, hi)
    print(f"// {name}: degree {degree} in z on [0, {mpmath.nstr(hi, 8)}], max relative error of the"
          f" rounded polynomial 2^{mpmath.nstr(mpmath.log(error, 2), 4)}")
    for i, c in enumerate(rounded):
        print(f"  {hexd(c)},  // z^{i}")
    return rounded


def main():
    print("// --- pi/2 splits (Cody-Waite) ---")
    print(f"P1 = {hexd(P1)}  P2 = {hexd(P2)}  P3 = {hexd(P3)}")
    print(f"PIO2_HI = {hexd(PIO2_HI)}  PIO2_LO = {hexd(PIO2_LO)}  TWO_OVER_PI = {hexd(TWO_OVER_PI)}")
    print(f"PI_HI = {hexd(mp.pi)}  PI_LO = {hexd(mp.pi - to_double(mp.pi))}")

    words = two_over_pi_words(20)
    print("// --- 2/pi, 64 fraction bits per word ---")
    for i in range(0, len(words), 4):
        print("  " + ", ".join(f"0x{w:016x}" for w in words[i : i + 4]) + ",")

    # sin/cos kernels: |r| <= pi/4 plus a margin for the rounding of k = round(x * 2/pi).
    r_max = mpf("0.7854")
    z_max = r_max**2
    fit("sin tail S", SIN_TAIL, lambda z: z * mpmath.sqrt(z) / mpmath.sin(mpmath.sqrt(z)) if z > 0 else mpf(0),
        7 - 1, mpf(0), z_max)
    fit("cos tail C", COS_TAIL, lambda z: z * z / mpmath.cos(mpmath.sqrt(z)), 6 - 1, mpf(0), z_max)

    # atan2: reduced arguments t' = (t - c) / (1 + t c) with c in {0, 1/4, 1/2, 1}. Between the
    # centres 1/4, 1/2 and 1 the thresholds are the tangents of the midpoint angles; the first is
    # 0.2, past the midpoint, so that |t'| stays small against the result where c = 1/4 takes over
    # and c/2 <= t <= 2c holds in every region (then t - c is exact by Sterbenz's lemma).
    centres = [mpf(0), mpf(1) / 4, mpf(1) / 2, mpf(1)]
    thresholds = [to_double(mpf("0.2"))] + [
        to_double(mpmath.tan((mpmath.atan(a) + mpmath.atan(b)) / 2)) for a, b in zip(centres[1:], centres[2:])
    ]
    print("// --- atan2 ---")
    print("thresholds: " + ", ".join(hexd(t) for t in thresholds))
    edges = [mpf(0)] + thresholds + [mpf(1)]
    t_max = mpf(0)
    for c, a, b in zip(centres, edges, edges[1:]):
        assert c == 0 or (c / 2 <= a and b <= 2 * c)
        for t in (a * (1 - mpf(2) ** -50), b * (1 + mpf(2) ** -50)):
            t_max = max(t_max, abs((t - c) / (1 + t * c)))
    t_max = min(t_max, mpf(1))
    print(f"max |t'| = {mpmath.nstr(t_max, 10)}")
    fit_t = t_max * (1 + mpf(10) ** -6)
    fit("atan tail A", ATAN_TAIL, lambda z: z * mpmath.sqrt(z) / mpmath.atan(mpmath.sqrt(z)) if z > 0 else mpf(0),
        ATAN_DEGREE, mpf(0), fit_t**2)
    for c in centres:
        for label, base in (("atan(c)", mpmath.atan(c)), ("pi/2 - atan(c)", PIO2 - mpmath.atan(c)),
                            ("pi - atan(c)", mp.pi - mpmath.atan(c)), ("pi/2 + atan(c)", PIO2 + mpmath.atan(c))):
            hi = to_double(base)
            print(f"c = {mpmath.nstr(c, 3)}: {label:15} hi {hexd(hi)} lo {hexd(base - hi)}")

    # Worst case of the Cody-Waite reduction for |x| in (pi/4, 512).
    worst = None
    for k in range(1, 327):
        target = k * PIO2
        e = int(mpmath.floor(mpmath.log(target, 2)))
        ulp = mpf(2) ** (e - 52)
        below = mpmath.floor(target / ulp) * ulp
        for x in (below, below + ulp):
            if mp.pi / 4 < x < 512:
                r = abs(x - target)
                if worst is None or r < worst[0]:
                    worst = (r, x, k)
    r, x, k = worst
    representation = abs(PIO2 - P1 - P2 - P3) * k
    print(f"// closest double to k pi/2 in (pi/4, 512): x = {hexd(x)} (k = {k}), |r| = 2^"
          f"{mpmath.nstr(mpmath.log(r, 2), 5)}; k |pi/2 - P1 - P2 - P3| = 2^"
          f"{mpmath.nstr(mpmath.log(representation, 2), 5)} (relative 2^{mpmath.nstr(mpmath.log(representation / r, 2), 4)})")


if __name__ == "__main__":
    main()
