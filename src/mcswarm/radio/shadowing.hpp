// Log-normal shadowing that is correlated in space and time, from keyed Gaussian draws.
//
// Shadowing is the slow, location-dependent part of the received power: the same link is a few dB
// better or worse than the distance law says, for a while and over a region. Here each link pair
// {i, j} (unordered: the same value both ways, as the radio channel is reciprocal) has its own
// Gaussian field S_ij in dB over the link's midpoint m = (x_i + x_j) / 2 and the time t:
//
//     S_ij(m, t) = sigma * sum over the 8 corners (a, b, c) of the lattice cell around (m, t) of
//                  w(f_x)_a * w(f_y)_b * w(f_t)_c * Z_ij(a, b, c)
//
// on a lattice of spacing D = correlation_distance (m) in x and y and T = correlation_time (s) in t,
// where f_x, f_y, f_t in [0, 1) are the fractional positions of (m_x / D, m_y / D, t / T) in their
// cell, w(f)_0 = cos(pi f / 2) and w(f)_1 = sin(pi f / 2), and the knots Z_ij(a, b, c) are
// independent standard Gaussians, each drawn from the key (seed, kShadowing, pair, c, (a, b)).
// Because w_0^2 + w_1^2 = 1 in each dimension, S_ij has mean 0 and variance exactly sigma^2
// everywhere (plain linear interpolation would lower the variance between knots to as little as
// sigma^2 / 8). Correlation model (separable): the correlation between S_ij at two points is the
// product over x, y and t of the one-dimensional kernel products, e.g. in time alone
//
//     rho(t, t') = sum over the knots c the two share of w_c(f_t) w_c(f_t'),
//
// which within one cell is cos(f_t) cos(f_t') + sin(f_t) sin(f_t') (angles pi f / 2) =
// cos(pi (f_t' - f_t) / 2): 1/sqrt(2) at half a step, 0 one step apart on knots (independent
// knots). Points in neighbouring cells share one knot (e.g. 0.854 for f = 0.75 and f' = 0.25 of the
// next cell), points two or more steps apart none (rho = 0). So the field decorrelates within two
// steps (D in space, T in time) and is smooth in between. Different pairs are independent.
//
// Gaussians come from our own inverse normal CDF (Acklam's rational approximation, relative error
// below 1.2e-9), applied to a keyed uniform strictly inside (0, 1); nothing depends on the standard
// library's distributions, and its logarithm and the weights' cosines and sines are the
// deterministic ones (radio_math.hpp, core/det_math.hpp), so every machine gets the same field.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/tick.hpp"

namespace mcswarm {

/// The standard normal quantile Phi^-1(p) for p in (0, 1) (Acklam's approximation).
[[nodiscard]] double standard_normal_quantile(double p);

/// A standard Gaussian from a key: Phi^-1 of the key's 53 random bits mapped into (0, 1).
[[nodiscard]] double counter_gaussian(std::uint64_t key);

class ShadowingField {
 public:
  /// sigma >= 0 dB; correlation_distance > 0 m; correlation_time > 0 s.
  ShadowingField(std::uint64_t seed, double sigma_db, double correlation_distance_m, double correlation_time_s);

  /// S_ij in dB for link pair `pair` (any number that names the unordered pair) with midpoint
  /// `midpoint` at tick `t`.
  [[nodiscard]] double at(std::size_t pair, Vec2 midpoint, Tick t) const;

 private:
  std::uint64_t seed_;
  double sigma_db_;
  double per_metre_;  // 1 / D
  double per_tick_;   // 1 / (T in ticks)
};

}  // namespace mcswarm
