#include "mcswarm/radio/shadowing.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/det_math.hpp"
#include "mcswarm/core/random.hpp"
#include "mcswarm/radio/radio_math.hpp"

namespace mcswarm {

double standard_normal_quantile(double p) {
  MCSWARM_ASSERT(p > 0.0 && p < 1.0, "the normal quantile needs p in (0, 1)");
  // P. J. Acklam's rational approximations: a central one and one for each tail.
  constexpr std::array<double, 6> a{-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                    1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr std::array<double, 5> b{-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                    6.680131188771972e+01,  -1.328068155288572e+01};
  constexpr std::array<double, 6> c{-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                    -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr std::array<double, 4> d{7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                    3.754408661907416e+00};
  constexpr double kTail = 0.02425;
  const auto tail = [&](double q) {  // the lower tail at q < kTail
    const double x = std::sqrt(-2.0 * radio_math::det_log(q));
    return (((((c[0] * x + c[1]) * x + c[2]) * x + c[3]) * x + c[4]) * x + c[5]) /
           ((((d[0] * x + d[1]) * x + d[2]) * x + d[3]) * x + 1.0);
  };
  if (p < kTail) return tail(p);
  if (p > 1.0 - kTail) return -tail(1.0 - p);
  const double x = p - 0.5;
  const double r = x * x;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * x /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

double counter_gaussian(std::uint64_t key) {
  // (k + 1/2) 2^-53 for the top 53 bits k: strictly inside (0, 1), symmetric about 1/2.
  const double p = (static_cast<double>(mix64(key) >> 11) + 0.5) * 0x1.0p-53;
  return standard_normal_quantile(p);
}

ShadowingField::ShadowingField(std::uint64_t seed, double sigma_db, double correlation_distance_m,
                               double correlation_time_s)
    : seed_(seed),
      sigma_db_(sigma_db),
      per_metre_(1.0 / correlation_distance_m),
      per_tick_(1.0 / (correlation_time_s * static_cast<double>(kTicksPerSecond))) {
  MCSWARM_ASSERT(sigma_db >= 0.0 && correlation_distance_m > 0.0 && correlation_time_s > 0.0,
                 "shadowing needs sigma >= 0 and positive correlation distance and time");
}

namespace {

// A lattice coordinate: the cell's lower knot and the weights of the lower and upper knot.
struct Corner {
  std::int64_t knot;
  std::array<double, 2> weight;
};

Corner corner(double coordinate) {
  const double lower = std::floor(coordinate);
  const double angle = 0.5 * std::numbers::pi * (coordinate - lower);
  const dmath::SinCos w = dmath::sincos(angle);
  return {static_cast<std::int64_t>(lower), {w.cos, w.sin}};
}

// Two signed spatial knot indices in one key index (each as 32 bits; arenas span far fewer knots).
std::uint64_t spatial_knot(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint64_t>(static_cast<std::uint32_t>(b));
}

}  // namespace

double ShadowingField::at(std::size_t pair, Vec2 midpoint, Tick t) const {
  if (sigma_db_ == 0.0) return 0.0;
  const Corner x = corner(midpoint.x * per_metre_);
  const Corner y = corner(midpoint.y * per_metre_);
  const Corner time = corner(static_cast<double>(t.count()) * per_tick_);
  double sum = 0.0;
  for (std::int64_t dc = 0; dc < 2; ++dc) {
    const double wt = time.weight[static_cast<std::size_t>(dc)];
    if (wt == 0.0) continue;  // on a knot: the other knot's weight is 0 (skipping it changes nothing)
    const std::uint64_t prefix =
        stream_key_prefix(seed_, StreamKind::kShadowing, pair, static_cast<std::uint64_t>(time.knot + dc));
    for (std::int64_t da = 0; da < 2; ++da) {
      const double wx = x.weight[static_cast<std::size_t>(da)];
      if (wx == 0.0) continue;
      for (std::int64_t db = 0; db < 2; ++db) {
        const double wy = y.weight[static_cast<std::size_t>(db)];
        if (wy == 0.0) continue;
        sum += wt * wx * wy * counter_gaussian(stream_key_from_prefix(prefix, spatial_knot(x.knot + da, y.knot + db)));
      }
    }
  }
  return sigma_db_ * sum;
}

}  // namespace mcswarm
