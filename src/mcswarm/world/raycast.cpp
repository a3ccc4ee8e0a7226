#include "mcswarm/world/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

/// `a` turned a quarter turn counter-clockwise: the box's own y axis when `a` is its x axis.
constexpr Vec2 perpendicular(Vec2 a) { return {-a.y, a.x}; }

/// A world vector in the box's own frame.
Vec2 to_box_frame(const StaticShape& box, Vec2 world) {
  return {dot(world, box.axis), dot(world, perpendicular(box.axis))};
}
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

std::optional<double> cast_ray_box(Vec2 origin, Vec2 unit_direction, double max_range, const StaticShape& box) {
  const Vec2 p = to_box_frame(box, origin - box.centre);
  const Vec2 u = to_box_frame(box, unit_direction);
  const Vec2 h = box.half_size;
  if (std::fabs(p.x) <= h.x && std::fabs(p.y) <= h.y) return std::nullopt;  // starts inside or on it

  // Slab test: the ray is inside the box while it is inside both slabs |x| <= hx and |y| <= hy.
  double enter = -std::numeric_limits<double>::infinity();
  double leave = std::numeric_limits<double>::infinity();
  const double ps[2] = {p.x, p.y};
  const double us[2] = {u.x, u.y};
  const double hs[2] = {h.x, h.y};
  for (int axis = 0; axis < 2; ++axis) {
    if (us[axis] == 0.0) {
      if (std::fabs(ps[axis]) > hs[axis]) return std::nullopt;  // parallel to the slab, outside it
      continue;
    }
    double t1 = (-hs[axis] - ps[axis]) / us[axis];
    double t2 = (hs[axis] - ps[axis]) / us[axis];
    if (t1 > t2) std::swap(t1, t2);
    enter = std::max(enter, t1);
    leave = std::min(leave, t2);
  }
  // The origin is outside, so the entry point is ahead of it exactly when the ray meets the box at
  // all ahead of it (enter >= 0).
  if (enter > leave || enter < 0.0 || enter > max_range) return std::nullopt;
  return enter;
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

SurfaceDistance surface_distance(const StaticShape& shape, Vec2 point) {
  if (shape.kind == ShapeKind::kCircle) {
    const Vec2 offset = point - shape.centre;
    const double length = std::sqrt(squared_norm(offset));  // hypot is slow, and lengths here are small
    const Vec2 normal = length > 0.0 ? offset * (1.0 / length) : Vec2{1.0, 0.0};
    return {length - shape.radius, normal};
  }
  const Vec2 p = to_box_frame(shape, point - shape.centre);
  const double qx = std::fabs(p.x) - shape.half_size.x;  // > 0: beyond the +-x faces
  const double qy = std::fabs(p.y) - shape.half_size.y;
  if (qx > 0.0 || qy > 0.0) {
    // Outside: the closest point is on a face or, in a corner region, the corner itself.
    const Vec2 beyond{side_of(p.x) * std::max(qx, 0.0), side_of(p.y) * std::max(qy, 0.0)};
    const double length = std::sqrt(squared_norm(beyond));
    return {length, from_box_frame(shape, beyond * (1.0 / length))};
  }
  // Inside (or on the surface): the nearest face is the one with the larger (less negative) q.
  if (qx > qy) return {qx, from_box_frame(shape, {side_of(p.x), 0.0})};
  return {qy, from_box_frame(shape, {0.0, side_of(p.y)})};
}

std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range, const Circle& circle) {
  // Points on the ray: m + t d with m = origin - centre; they are on the circle where
  // t^2 + 2 b t + c = 0 with b = m.d, c = |m|^2 - r^2 (|d| = 1).
  const Vec2 m = origin - circle.centre;
  const double c = squared_norm(m) - circle.radius * circle.radius;
  if (c <= 0.0) return std::nullopt;  // starts inside or on the circle
  const double b = dot(m, unit_direction);
  if (b >= 0.0) return std::nullopt;  // outside and not heading towards the centre
  const double discriminant = b * b - c;
  if (discriminant < 0.0) return std::nullopt;  // passes by
  const double t = -b - std::sqrt(discriminant);
  if (t > max_range) return std::nullopt;
  return t;
}

std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range, const StaticShape& shape) {
  if (shape.kind == ShapeKind::kCircle)
    return cast_ray(origin, unit_direction, max_range, Circle{shape.centre, shape.radius});
  return cast_ray_box(origin, unit_direction, max_range, shape);
}

StaticScene::StaticScene(const Arena& arena) {
  const std::size_t count = arena.walls.size() + arena.obstacles.size();
  if (count > kMaxShapes)
    fail("arena has {} walls and obstacles; at most {} are supported", count, kMaxShapes);
  shapes_.reserve(count);
  for (const Box& wall : arena.walls) shapes_.push_back(StaticShape::from(wall));
  for (const Obstacle& obstacle : arena.obstacles)
    shapes_.push_back(std::visit([](const auto& o) { return StaticShape::from(o); }, obstacle));
  if (shapes_.empty()) return;

  // The grid covers the union of the shapes' bounding rectangles grown by the margin; every bin
  // lists the shapes whose grown rectangle overlaps it.
  const Vec2 margin{kBinMargin, kBinMargin};
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -lo;
  for (const StaticShape& shape : shapes_) {
    const Vec2 e = bounding_half_extent(shape) + margin;
    lo = {std::min(lo.x, shape.centre.x - e.x), std::min(lo.y, shape.centre.y - e.y)};
    hi = {std::max(hi.x, shape.centre.x + e.x), std::max(hi.y, shape.centre.y + e.y)};
  }
  grid_origin_ = lo;
  columns_ = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(std::ceil((hi.x - lo.x) / kBinSize)));
  rows_ = std::max<std::ptrdiff_t>(1, static_cast<std::ptrdiff_t>(std::ceil((hi.y - lo.y) / kBinSize)));
  bins_.assign(static_cast<std::size_t>(columns_ * rows_), SmallIndexSet{});
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const Vec2 e = bounding_half_extent(shapes_[i]) + margin;
    const BinSpan span = bin_span(shapes_[i].centre - e, shapes_[i].centre + e);
    for (std::ptrdiff_t r = span.row_lo; r <= span.row_hi; ++r)
      for (std::ptrdiff_t k = span.column_lo; k <= span.column_hi; ++k)
        bins_[static_cast<std::size_t>(r * columns_ + k)].insert(i);
  }
}

std::ptrdiff_t StaticScene::bin_index(double coordinate, double origin, std::ptrdiff_t count) {
  // Clamped into the grid first, so truncation is floor (and cheaper); clamping is monotonic, so a
  // point lying in two rectangles falls in a bin of both spans.
  return static_cast<std::ptrdiff_t>(
      std::clamp((coordinate - origin) * (1.0 / kBinSize), 0.0, static_cast<double>(count - 1)));
}

StaticScene::BinSpan StaticScene::bin_span(Vec2 lo, Vec2 hi) const {
  return {bin_index(lo.x, grid_origin_.x, columns_), bin_index(hi.x, grid_origin_.x, columns_),
          bin_index(lo.y, grid_origin_.y, rows_), bin_index(hi.y, grid_origin_.y, rows_)};
}

SmallIndexSet StaticScene::binned(Vec2 lo, Vec2 hi) const {
  if (bins_.empty()) return {};
  // Bins list the shapes within kBinMargin of them, so the rectangle may shrink by the margin on
  // every side (to its centre at most): a shape overlapping [lo, hi] comes within the margin of
  // the point of the shrunk rectangle nearest to it. Queries of radius up to the margin shrink to a
  // point, i.e. one bin. The shrink stays 1 nm short of the margin so that rounding in the centre
  // and the extents can never lose a shape on a bin edge.
  constexpr double kShrink = kBinMargin - 1e-9;
  const Vec2 centre = (lo + hi) * 0.5;
  const Vec2 shrunk{std::max(0.5 * (hi.x - lo.x) - kShrink, 0.0), std::max(0.5 * (hi.y - lo.y) - kShrink, 0.0)};
  if (shrunk == Vec2{})
    return bins_[static_cast<std::size_t>(bin_index(centre.y, grid_origin_.y, rows_) * columns_ +
                                          bin_index(centre.x, grid_origin_.x, columns_))];
  const BinSpan span = bin_span(centre - shrunk, centre + shrunk);
  SmallIndexSet found;
  for (std::ptrdiff_t r = span.row_lo; r <= span.row_hi; ++r)
    for (std::ptrdiff_t k = span.column_lo; k <= span.column_hi; ++k)
      found = found | bins_[static_cast<std::size_t>(r * columns_ + k)];
  return found;
}

SmallIndexSet StaticScene::shapes_near(Vec2 point, double radius) const {
  MCSWARM_ASSERT(std::isfinite(point.x) && std::isfinite(point.y) && radius >= 0.0 && std::isfinite(radius),
                 "proximity query needs a finite point and radius");
  SmallIndexSet near;
  for (const std::size_t i : binned(point - Vec2{radius, radius}, point + Vec2{radius, radius}))
    if (surface_distance(shapes_[i], point).distance <= radius) near.insert(i);
  return near;
}

std::optional<RayHit> StaticScene::cast_ray(Vec2 origin, Vec2 unit_direction, double max_range) const {
  MCSWARM_ASSERT(std::isfinite(origin.x) && std::isfinite(origin.y) && max_range >= 0.0 && std::isfinite(max_range),
                 "ray cast needs a finite origin and range");
  const Vec2 end = origin + unit_direction * max_range;
  const Vec2 lo{std::min(origin.x, end.x), std::min(origin.y, end.y)};
  const Vec2 hi{std::max(origin.x, end.x), std::max(origin.y, end.y)};
  return cast_ray(origin, unit_direction, max_range, binned(lo, hi));
}

std::optional<RayHit> StaticScene::cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                            SmallIndexSet candidates) const {
  std::optional<RayHit> first;
  double limit = max_range;
  for (const std::size_t i : candidates) {
    MCSWARM_ASSERT(i < shapes_.size(), "candidate shape index out of range");
    // Shrinking the limit keeps the nearest hit; on an exact tie the lower index stays.
    if (const auto t = mcswarm::cast_ray(origin, unit_direction, limit, shapes_[i]); t && (!first || *t < first->distance)) {
      first = RayHit{*t, i};
      limit = *t;
    }
  }
  return first;
}

}  // namespace mcswarm
