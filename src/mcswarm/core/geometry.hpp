// Plane geometry for a flat arena: vectors, poses and angles.
//
// Everything is 2-D (the reference's z is always 0). Angles are radians, counter-clockwise from +x;
// lengths are metres. These are plain value types with no invariants beyond finiteness. Lengths,
// angles and rotations use the project's deterministic functions (det_math.hpp), never libm's.
#pragma once

#include <cmath>
#include <numbers>

#include "mcswarm/core/det_math.hpp"

namespace mcswarm {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {a.x * s, a.y * s}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {a.x * s, a.y * s}; }
  friend constexpr bool operator==(Vec2, Vec2) = default;
};

constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3-D cross product: positive when b is counter-clockwise of a.
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
constexpr double squared_norm(Vec2 a) { return dot(a, a); }
inline double norm(Vec2 a) { return dmath::hypot(a.x, a.y); }
inline double distance(Vec2 a, Vec2 b) { return norm(a - b); }
/// Angle of a vector, (-pi, pi].
inline double angle_of(Vec2 a) { return dmath::atan2(a.y, a.x); }
/// Unit vector at angle `radians`.
inline Vec2 unit_vector(double radians) {
  const dmath::SinCos turn = dmath::sincos(radians);
  return {turn.cos, turn.sin};
}
/// `a` turned counter-clockwise by `radians`.
inline Vec2 rotated(Vec2 a, double radians) {
  const dmath::SinCos turn = dmath::sincos(radians);
  return {turn.cos * a.x - turn.sin * a.y, turn.sin * a.x + turn.cos * a.y};
}
/// `a` turned by the angle whose cosine and sine are given (avoids recomputing them in loops).
constexpr Vec2 rotated(Vec2 a, double cos_angle, double sin_angle) {
  return {cos_angle * a.x - sin_angle * a.y, sin_angle * a.x + cos_angle * a.y};
}

/// An angle brought into [-pi, pi]: exactly std::remainder(radians, 2 pi), bit for bit.
inline double wrap_angle(double radians) {
  // The controller wraps a difference of two angles every tick, so the usual arguments lie within
  // +-2 pi, where the remainder needs no library call (which costs more than the rest of the
  // steering). The remainder is exact, and so are these shortcuts: up to pi the quotient rounds to
  // 0 (at exactly +-pi, a tie, to even), and beyond it to +-1, where x -+ 2 pi is exact by Sterbenz's
  // lemma (pi <= |x| <= 2 * 2 pi). A zero result (x = +-2 pi) takes the sign of x, as remainder's does.
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (std::fabs(radians) <= std::numbers::pi) return radians;
  if (std::fabs(radians) <= kTwoPi) {
    const double r = radians > 0.0 ? radians - kTwoPi : radians + kTwoPi;
    return r != 0.0 ? r : std::copysign(0.0, radians);
  }
  return std::remainder(radians, kTwoPi);
}

constexpr double degrees_to_radians(double degrees) { return degrees * (std::numbers::pi / 180.0); }
constexpr double radians_to_degrees(double radians) { return radians * (180.0 / std::numbers::pi); }

/// Position and heading (yaw) of a body in the arena frame.
struct Pose {
  Vec2 position;
  double yaw = 0.0;  ///< radians, counter-clockwise from +x
};

}  // namespace mcswarm
