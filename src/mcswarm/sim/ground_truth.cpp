#include "mcswarm/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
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

/// Half the sides of a shape's axis-aligned bounding rectangle.
Vec2 bounding_half_extent(const Box& box) {
  const Vec2 u = unit_vector(box.yaw());
  const Vec2 half{box.size.x / 2.0, box.size.y / 2.0};
  return {half.x * std::fabs(u.x) + half.y * std::fabs(u.y), half.x * std::fabs(u.y) + half.y * std::fabs(u.x)};
}
Vec2 bounding_half_extent(const Cylinder& cylinder) { return {cylinder.radius, cylinder.radius}; }

/// The grid columns (or rows) whose squares may reach [lo, hi] (m), with a cell to spare each side.
std::pair<int, int> cells_reaching(const MapGrid& grid, double lo, double hi) {
  const double first = std::floor((lo - kHalfCell) * kCellsPerMetre) - 1.0 + grid.offset();
  const double last = std::ceil((hi + kHalfCell) * kCellsPerMetre) + 1.0 + grid.offset();
  const double top = grid.size() - 1;
  return {static_cast<int>(std::clamp(first, 0.0, top)), static_cast<int>(std::clamp(last, 0.0, top))};
}

}  // namespace

GroundTruth::GroundTruth(const Arena& arena)
    : grid_(MapGrid::for_half_extent(arena.half_extent)), blocked_(grid_.cell_count(), 0) {
  // Each shape marks the cells it overlaps among those near its bounding rectangle (no cell farther
  // from the rectangle than a cell can overlap it); shapes outside the grid mark nothing.
  const auto mark = [&](const auto& shape, auto overlaps) {
    const Vec2 e = bounding_half_extent(shape);
    if (!(std::isfinite(shape.centre.x) && std::isfinite(shape.centre.y))) return;
    const auto [cx_lo, cx_hi] = cells_reaching(grid_, shape.centre.x - e.x, shape.centre.x + e.x);
    const auto [cy_lo, cy_hi] = cells_reaching(grid_, shape.centre.y - e.y, shape.centre.y + e.y);
    for (int cx = cx_lo; cx <= cx_hi; ++cx) {
      for (int cy = cy_lo; cy <= cy_hi; ++cy) {
        const CellIndex cell{cx, cy};
        if (overlaps(grid_.cell_centre(cell), shape)) blocked_[grid_.linear(cell)] = 1;
      }
    }
  };
  for (const Box& wall : arena.walls) mark(wall, square_overlaps_box);
  for (const Obstacle& obstacle : arena.obstacles) {
    std::visit(
        [&](const auto& shape) {
          if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, Box>) {
            mark(shape, square_overlaps_box);
          } else {
            mark(shape, square_overlaps_cylinder);
          }
        },
        obstacle);
  }
  free_cells_ = static_cast<std::size_t>(std::count(blocked_.begin(), blocked_.end(), std::uint8_t{0}));
}

}  // namespace mcswarm
