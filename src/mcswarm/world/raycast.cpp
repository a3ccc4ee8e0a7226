#include "mcswarm/world/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using detail::perpendicular;
using detail::to_box_frame;

/// A box-frame vector in the world frame.
Vec2 from_box_frame(const StaticShape& box, Vec2 local) {
  return box.axis * local.x + perpendicular(box.axis) * local.y;
}

/// +1 or -1; zero counts as positive so that degenerate cases pick a definite side.
constexpr double side_of(double v) { return v < 0.0 ? -1.0 : 1.0; }

/// Half extents of the shape's axis-aligned bounding rectangle.
Vec2 bounding_half_extent(const StaticShape& shape) {
  if (shape.kind == ShapeKind::kCircle) return {shape.radius, shape.radius};
  const double c = std::fabs(shape.axis.x);
  const double s = std::fabs(shape.axis.y);
  return {c * shape.half_size.x + s * shape.half_size.y, s * shape.half_size.x + c * shape.half_size.y};
}

}  // namespace

StaticShape StaticShape::from(const Box& box) {
  if (!(box.size.x > 0.0 && box.size.y > 0.0 && std::isfinite(box.size.x) && std::isfinite(box.size.y)))
    fail("arena box '{}': size ({}, {}) must be positive", box.id, box.size.x, box.size.y);
  if (!(std::isfinite(box.centre.x) && std::isfinite(box.centre.y)))
    fail("arena box '{}': centre is not finite", box.id);
  StaticShape shape;
  shape.kind = ShapeKind::kBox;
  shape.centre = box.centre;
  shape.axis = unit_vector(box.yaw());
  shape.half_size = box.size * 0.5;
  return shape;
}

StaticShape StaticShape::from(const Cylinder& cylinder) {
  if (!(cylinder.radius > 0.0 && std::isfinite(cylinder.radius)))
    fail("arena cylinder '{}': radius {} must be positive", cylinder.id, cylinder.radius);
  if (!(std::isfinite(cylinder.centre.x) && std::isfinite(cylinder.centre.y)))
    fail("arena cylinder '{}': centre is not finite", cylinder.id);
  StaticShape shape;
  shape.kind = ShapeKind::kCircle;
  shape.centre = cylinder.centre;
  shape.radius = cylinder.radius;
  return shape;
}

namespace {

/// Where a point lies relative to a box: what the two distance functions below share.
struct BoxRelative {
  Vec2 p;             ///< the point in the box's frame, from its centre
  double qx, qy;      ///< |p| less the half sizes: > 0 beyond the +-x (or +-y) faces
  [[nodiscard]] bool outside() const { return qx > 0.0 || qy > 0.0; }
  /// Outside: from the box's point nearest to the point to the point, in the box's frame.
  [[nodiscard]] Vec2 beyond() const { return {side_of(p.x) * std::max(qx, 0.0), side_of(p.y) * std::max(qy, 0.0)}; }
};

BoxRelative relative_to(const StaticShape& box, Vec2 point) {
  const Vec2 p = to_box_frame(box, point - box.centre);
  return {p, std::fabs(p.x) - box.half_size.x, std::fabs(p.y) - box.half_size.y};
}

/// surface_distance(shape, point).distance, bit for bit, without working out the normal (a
/// division and a rotation the proximity queries do not need).
double signed_distance(const StaticShape& shape, Vec2 point) {
  if (shape.kind == ShapeKind::kCircle) return std::sqrt(squared_norm(point - shape.centre)) - shape.radius;
  const BoxRelative r = relative_to(shape, point);
  if (r.outside()) return std::sqrt(squared_norm(r.beyond()));
  return r.qx > r.qy ? r.qx : r.qy;
}

}  // namespace

SurfaceDistance surface_distance(const StaticShape& shape, Vec2 point) {
  if (shape.kind == ShapeKind::kCircle) {
    const Vec2 offset = point - shape.centre;
    const double length = std::sqrt(squared_norm(offset));  // hypot is slow, and lengths here are small
    const Vec2 normal = length > 0.0 ? offset * (1.0 / length) : Vec2{1.0, 0.0};
    return {length - shape.radius, normal};
  }
  const BoxRelative r = relative_to(shape, point);
  if (r.outside()) {
    // Outside: the closest point is on a face or, in a corner region, the corner itself.
    const Vec2 beyond = r.beyond();
    const double length = std::sqrt(squared_norm(beyond));
    return {length, from_box_frame(shape, beyond * (1.0 / length))};
  }
  // Inside (or on the surface): the nearest face is the one with the larger (less negative) q.
  if (r.qx > r.qy) return {r.qx, from_box_frame(shape, {side_of(r.p.x), 0.0})};
  return {r.qy, from_box_frame(shape, {0.0, side_of(r.p.y)})};
}

StaticScene::StaticScene(const Arena& arena) {
  const std::size_t count = arena.walls.size() + arena.obstacles.size();
  shapes_.reserve(count);
  for (const Box& wall : arena.walls) shapes_.push_back(StaticShape::from(wall));
  wall_count_ = arena.walls.size();
  for (const Obstacle& obstacle : arena.obstacles)
    shapes_.push_back(std::visit([](const auto& o) { return StaticShape::from(o); }, obstacle));
  // Each shape's bounding rectangle, for building the bins and the clearance grid; the queries keep
  // it grown by the slack of their `apart` test.
  std::vector<Bounds> bounds;
  bounds.reserve(count);
  reach_bounds_.reserve(count);
  const Vec2 slack{kBoundsSlack, kBoundsSlack};
  for (const StaticShape& shape : shapes_) {
    const Vec2 e = bounding_half_extent(shape);
    bounds.push_back({shape.centre - e, shape.centre + e});
    reach_bounds_.push_back({bounds.back().lo - slack, bounds.back().hi + slack});
  }
  if (shapes_.empty()) return;

  // The grid covers the union of the shapes' bounding rectangles grown by the margin; every bin
  // lists the shapes whose grown rectangle overlaps it, counted first, then filled in shape order.
  const Vec2 margin{kBinMargin, kBinMargin};
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -lo;
  for (const Bounds& b : bounds) {
    lo = {std::min(lo.x, b.lo.x - margin.x), std::min(lo.y, b.lo.y - margin.y)};
    hi = {std::max(hi.x, b.hi.x + margin.x), std::max(hi.y, b.hi.y + margin.y)};
  }
  grid_origin_ = lo;
  columns_ = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(std::ceil((hi.x - lo.x) / kBinSize)));
  rows_ = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(std::ceil((hi.y - lo.y) / kBinSize)));
  const auto bin_count = static_cast<std::size_t>(columns_ * rows_);
  const auto for_each_bin_of = [&](std::size_t i, auto&& visit) {
    const Vec2 e = bounding_half_extent(shapes_[i]) + margin;
    const BinSpan span = bin_span(shapes_[i].centre - e, shapes_[i].centre + e);
    for (std::ptrdiff_t r = span.row_lo; r <= span.row_hi; ++r)
      for (std::ptrdiff_t k = span.column_lo; k <= span.column_hi; ++k) visit(static_cast<std::size_t>(r * columns_ + k));
  };
  std::vector<std::uint32_t> listed(bin_count, 0);
  for (std::size_t i = 0; i < shapes_.size(); ++i) for_each_bin_of(i, [&](std::size_t bin) { ++listed[bin]; });
  bin_starts_.assign(bin_count + 1, 0);
  for (std::size_t bin = 0; bin < bin_count; ++bin) {
    if (listed[bin] > kMaxShapesPerBin) {
      const Vec2 corner = grid_origin_ + Vec2{static_cast<double>(static_cast<std::ptrdiff_t>(bin) % columns_) * kBinSize,
                                              static_cast<double>(static_cast<std::ptrdiff_t>(bin) / columns_) * kBinSize};
      fail("arena: {} walls and obstacles come within {} m of the {} m square at ({:.2f}, {:.2f}) m; at most {} may",
           listed[bin], kBinMargin, kBinSize, corner.x, corner.y, kMaxShapesPerBin);
    }
    bin_starts_[bin + 1] = bin_starts_[bin] + listed[bin];
  }
  bin_shapes_.resize(bin_starts_.back());
  std::vector<std::uint32_t> filled(bin_starts_.begin(), bin_starts_.end() - 1);
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    for_each_bin_of(i, [&](std::size_t bin) { bin_shapes_[filled[bin]++] = static_cast<std::uint32_t>(i); });

  // Clearance: the signed distance to a surface changes by at most the distance moved, so the
  // distance from a cell's centre less half its diagonal bounds the distance from every point of
  // the cell; the slack covers rounding (in the distances and in which cell a point falls). A
  // shape is only evaluated in the cells within the margin of its bounding rectangle; everywhere
  // else, including beyond the grid (whose points look up an edge cell), it is farther than the
  // margin, which is why every clearance is capped just below it.
  clearance_columns_ = columns_ * kClearanceCellsPerBin;
  clearance_rows_ = rows_ * kClearanceCellsPerBin;
  constexpr double kCellSize = kBinSize / kClearanceCellsPerBin;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * kCellSize;
  clearance_.assign(static_cast<std::size_t>(clearance_columns_ * clearance_rows_), kMaxNearRadius);
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const Vec2 lo_corner = bounds[i].lo - margin;
    const Vec2 hi_corner = bounds[i].hi + margin;
    const std::ptrdiff_t column_lo = cell_index(lo_corner.x, grid_origin_.x, kClearanceCellsPerMetre, clearance_columns_);
    const std::ptrdiff_t column_hi = cell_index(hi_corner.x, grid_origin_.x, kClearanceCellsPerMetre, clearance_columns_);
    const std::ptrdiff_t row_lo = cell_index(lo_corner.y, grid_origin_.y, kClearanceCellsPerMetre, clearance_rows_);
    const std::ptrdiff_t row_hi = cell_index(hi_corner.y, grid_origin_.y, kClearanceCellsPerMetre, clearance_rows_);
    for (std::ptrdiff_t r = row_lo; r <= row_hi; ++r) {
      for (std::ptrdiff_t k = column_lo; k <= column_hi; ++k) {
        const Vec2 centre = grid_origin_ + Vec2{(static_cast<double>(k) + 0.5) * kCellSize,
                                                (static_cast<double>(r) + 0.5) * kCellSize};
        const double bound = signed_distance(shapes_[i], centre) - half_diagonal - kBoundsSlack;
        double& cell = clearance_[static_cast<std::size_t>(r * clearance_columns_ + k)];
        cell = std::min(cell, bound);
      }
    }
  }
}

namespace {

/// Whether the closed segment from `from` to `to` meets the closed shape.
bool segment_meets(const StaticShape& shape, Vec2 from, Vec2 to) {
  if (shape.kind == ShapeKind::kCircle) {
    // The segment's point nearest to the centre: from + s (to - from) with s clamped to [0, 1].
    const Vec2 along = to - from;
    const double length_squared = squared_norm(along);
    const double s = length_squared > 0.0 ? std::clamp(dot(shape.centre - from, along) / length_squared, 0.0, 1.0) : 0.0;
    return squared_norm(from + along * s - shape.centre) <= shape.radius * shape.radius;
  }
  // Slab clipping in the box's frame: the part of the segment (parameter in [0, 1]) inside both slabs.
  const Vec2 p = to_box_frame(shape, from - shape.centre);
  const Vec2 u = to_box_frame(shape, to - from);
  double enter = 0.0;
  double leave = 1.0;
  const double ps[2] = {p.x, p.y};
  const double us[2] = {u.x, u.y};
  const double hs[2] = {shape.half_size.x, shape.half_size.y};
  for (int axis = 0; axis < 2; ++axis) {
    if (us[axis] == 0.0) {
      if (std::fabs(ps[axis]) > hs[axis]) return false;  // parallel to the slab and outside it
      continue;
    }
    double t1 = (-hs[axis] - ps[axis]) / us[axis];
    double t2 = (hs[axis] - ps[axis]) / us[axis];
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  return enter <= leave;
}

}  // namespace

SegmentCrossings StaticScene::segment_crossings(Vec2 from, Vec2 to) const {
  const Bounds segment{{std::min(from.x, to.x), std::min(from.y, to.y)}, {std::max(from.x, to.x), std::max(from.y, to.y)}};
  SegmentCrossings crossings;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (apart(i, segment) || !segment_meets(shapes_[i], from, to)) continue;
    if (i < wall_count_) {
      ++crossings.walls;
    } else {
      ++crossings.obstacles;
    }
  }
  return crossings;
}

std::ptrdiff_t StaticScene::bin_index(double coordinate, double origin, std::ptrdiff_t count) {
  return cell_index(coordinate, origin, 1.0 / kBinSize, count);
}

StaticScene::BinSpan StaticScene::bin_span(Vec2 lo, Vec2 hi) const {
  return {bin_index(lo.x, grid_origin_.x, columns_), bin_index(hi.x, grid_origin_.x, columns_),
          bin_index(lo.y, grid_origin_.y, rows_), bin_index(hi.y, grid_origin_.y, rows_)};
}

std::size_t StaticScene::bin_at(Vec2 point) const {
  return static_cast<std::size_t>(bin_index(point.y, grid_origin_.y, rows_) * columns_ +
                                  bin_index(point.x, grid_origin_.x, columns_));
}

NearShapes StaticScene::shapes_near_exact(Vec2 point, double radius) const {
  MCSWARM_ASSERT(!bin_starts_.empty(), "a scene without shapes has infinite clearance");
  const Bounds query{point - Vec2{radius, radius}, point + Vec2{radius, radius}};
  // The bin of the point lists every shape within the margin of it.
  const std::span<const std::uint32_t> candidates = bin_shapes(bin_at(point));
  std::uint64_t near = 0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const std::size_t i = candidates[k];
    if (!apart(i, query) && signed_distance(shapes_[i], point) <= radius) near |= std::uint64_t{1} << k;
  }
  return {candidates.data(), near};
}

std::optional<RayHit> StaticScene::cast_ray(Vec2 origin, Vec2 unit_direction, double max_range) const {
  MCSWARM_ASSERT(std::isfinite(origin.x) && std::isfinite(origin.y) && max_range >= 0.0 && std::isfinite(max_range),
                 "ray cast needs a finite origin and range");
  if (bin_starts_.empty()) return std::nullopt;
  // The part [enter, leave] of the segment inside the grid (outside it every shape is farther than
  // the margin, so nothing can be hit there).
  const Vec2 grid_end = grid_origin_ + Vec2{static_cast<double>(columns_) * kBinSize, static_cast<double>(rows_) * kBinSize};
  double enter = 0.0;
  double leave = max_range;
  const double os[2] = {origin.x, origin.y};
  const double us[2] = {unit_direction.x, unit_direction.y};
  const double los[2] = {grid_origin_.x, grid_origin_.y};
  const double his[2] = {grid_end.x, grid_end.y};
  for (int axis = 0; axis < 2; ++axis) {
    if (us[axis] == 0.0) {
      if (os[axis] < los[axis] || os[axis] > his[axis]) return std::nullopt;
      continue;
    }
    double t1 = (los[axis] - os[axis]) / us[axis];
    double t2 = (his[axis] - os[axis]) / us[axis];
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  if (enter > leave) return std::nullopt;

  // Walk the bins the segment passes through, nearest first. A shape the ray enters at distance t
  // is listed in the bin holding that point, which the walk reaches no earlier than t; so once the
  // nearest hit so far lies before the bin's exit (with slack for the rounding of the walk), no
  // later bin can improve on it, not even by a tie with a lower index.
  const Bounds ray = ray_bounds(origin, unit_direction, max_range);
  const Vec2 start = origin + unit_direction * enter;
  std::ptrdiff_t column = bin_index(start.x, grid_origin_.x, columns_);
  std::ptrdiff_t row = bin_index(start.y, grid_origin_.y, rows_);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const auto next_boundary = [&](double u, double o, double lo_edge, std::ptrdiff_t index) {
    if (u == 0.0) return kInfinity;
    const double edge = lo_edge + static_cast<double>(index + (u > 0.0 ? 1 : 0)) * kBinSize;
    return (edge - o) / u;
  };
  double next_x = next_boundary(unit_direction.x, origin.x, grid_origin_.x, column);
  double next_y = next_boundary(unit_direction.y, origin.y, grid_origin_.y, row);
  const double step_x = unit_direction.x == 0.0 ? kInfinity : kBinSize / std::fabs(unit_direction.x);
  const double step_y = unit_direction.y == 0.0 ? kInfinity : kBinSize / std::fabs(unit_direction.y);
  constexpr double kWalkSlack = 1e-9;
  std::optional<RayHit> first;
  double limit = max_range;
  for (;;) {
    cast_candidates(origin, unit_direction, ray, bin_shapes(static_cast<std::size_t>(row * columns_ + column)), limit,
                    first);
    const double exit = std::min(next_x, next_y);
    if ((first && first->distance < exit - kWalkSlack) || exit > leave) break;
    if (next_x < next_y) {
      column += unit_direction.x > 0.0 ? 1 : -1;
      next_x += step_x;
    } else {
      row += unit_direction.y > 0.0 ? 1 : -1;
      next_y += step_y;
    }
    if (column < 0 || column >= columns_ || row < 0 || row >= rows_) break;
  }
  return first;
}

}  // namespace mcswarm
