#include "mcswarm/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

namespace mcswarm {

namespace {

constexpr double kHalfCell = 0.5 / kCellsPerMetre;

// Separating-axis test of an axis-aligned square against an oriented box: they overlap unless
// their projections are disjoint on one of the four face normals.
bool square_overlaps_box(Vec2 square_centre, const Box& box) {
  const Vec2 u = unit_vector(box.yaw());
  const Vec2 v{-u.y, u.x};
  const Vec2 half{box.size.x / 2.0, box.size.y / 2.0};
  const Vec2 d = box.centre - square_centre;
  const auto separated = [&](Vec2 axis) {
    const double square_extent = kHalfCell * (std::fabs(axis.x) + std::fabs(axis.y));
    const double box_extent = half.x * std::fabs(dot(u, axis)) + half.y * std::fabs(dot(v, axis));
    return std::fabs(dot(d, axis)) > square_extent + box_extent;
  };
  return !(separated({1.0, 0.0}) || separated({0.0, 1.0}) || separated(u) || separated(v));
}

bool square_overlaps_cylinder(Vec2 square_centre, const Cylinder& cylinder) {
  const Vec2 d = cylinder.centre - square_centre;
  const Vec2 closest{std::clamp(d.x, -kHalfCell, kHalfCell), std::clamp(d.y, -kHalfCell, kHalfCell)};
  return squared_norm(d - closest) <= cylinder.radius * cylinder.radius;
}

}  // namespace

GroundTruth::GroundTruth(const Arena& arena) {
  for (int cx = 0; cx < kGridSize; ++cx) {
    for (int cy = 0; cy < kGridSize; ++cy) {
      const CellIndex cell{cx, cy};
      const Vec2 centre = cell_centre(cell);
      bool hit = std::any_of(arena.walls.begin(), arena.walls.end(),
                             [&](const Box& wall) { return square_overlaps_box(centre, wall); });
      for (const auto& obstacle : arena.obstacles) {
        if (hit) break;
        hit = std::visit(
            [&](const auto& shape) {
              if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, Box>) {
                return square_overlaps_box(centre, shape);
              } else {
                return square_overlaps_cylinder(centre, shape);
              }
            },
            obstacle);
      }
      blocked_[cell.linear()] = hit;
    }
  }
}

}  // namespace mcswarm
