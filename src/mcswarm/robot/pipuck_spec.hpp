// The Pi-Puck robot as the reference simulator (ARGoS 3, dynamics2d) models it.
//
// A PiPuckSpec is fixed description (it never changes during a run). Values come from the ARGoS
// Pi-Puck model and the paper's controller; see ../shared/spec/reference-behaviour.md section 4.1.
// The rangefinder directions are the reference's own (slightly non-unit) vectors: the controller
// uses them as they are to estimate hit points, and ray casting normalises them.
#pragma once

#include <array>
#include <cstddef>

#include "mcswarm/core/geometry.hpp"

namespace mcswarm {

/// One infrared rangefinder, in the robot frame (x forward, y left).
struct RangefinderMount {
  Vec2 origin;     ///< m from the body centre
  Vec2 direction;  ///< ray direction as the reference defines it (length 1 +- 0.0005)
};

inline constexpr std::size_t kRangefinderCount = 8;

/// Wheel speeds in m/s; positive drives forward.
struct WheelCommand {
  double left = 0.0;
  double right = 0.0;
  friend bool operator==(const WheelCommand&, const WheelCommand&) = default;
};

struct PiPuckSpec {
  double body_radius = 0.0362;     ///< m
  double wheel_base = 0.0565;      ///< distance between the wheels, m
  double max_wheel_speed = 0.1;    ///< m/s, the cap the controller applies to each wheel
  double mass = 0.4;               ///< kg
  /// Moment of inertia, kg m^2: chipmunk's disc formula with the diameter passed as the radius,
  /// 0.4 * 0.0724^2 / 2, as the ARGoS model computes it.
  double moment_of_inertia = 0.4 * 0.0724 * 0.0724 / 2.0;
  double max_servo_force = 1.5;    ///< N, linear velocity servo limit
  double max_servo_torque = 1.5;   ///< N m, angular velocity servo limit
  int physics_substeps = 5;        ///< sub-steps of 2 ms per 10 ms tick
  double wall_friction = 0.07;     ///< contact friction robot vs wall/box/cylinder (0.7 x 0.1)
  double robot_friction = 0.49;    ///< contact friction robot vs robot (0.7 x 0.7)
  double rangefinder_range = 0.1;  ///< m; a reading of exactly this means "nothing hit"

  std::array<RangefinderMount, kRangefinderCount> rangefinders{{
      {{0.0333, -0.0096}, {0.976, -0.218}},
      {{0.0234, -0.0264}, {0.683, -0.730}},
      {{0.0000, -0.0350}, {0.0, -1.0}},
      {{-0.0280, -0.0212}, {-0.776, -0.630}},
      {{-0.0280, 0.0212}, {-0.776, 0.630}},
      {{0.0000, 0.0350}, {0.0, 1.0}},
      {{0.0234, 0.0264}, {0.683, 0.730}},
      {{0.0333, 0.0096}, {0.976, 0.218}},
  }};
};

/// Rangefinder readings in m, in mount order; `rangefinder_range` where nothing was hit.
using RangeReadings = std::array<double, kRangefinderCount>;

}  // namespace mcswarm
