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

/// The largest rectangle half size (or query radius) that one bin answers: the bin margin, less 1 nm
/// so that rounding in centres and extents can never lose a shape on a bin edge.
constexpr double kSingleBinRadius = StaticScene::kBinMargin - 1e-9;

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
  if (count > kMaxShapes)
    fail("arena has {} walls and obstacles; at most {} are supported", count, kMaxShapes);
  shapes_.reserve(count);
  for (const Box& wall : arena.walls) shapes_.push_back(StaticShape::from(wall));
  wall_count_ = arena.walls.size();
  for (const Obstacle& obstacle : arena.obstacles)
    shapes_.push_back(std::visit([](const auto& o) { return StaticShape::from(o); }, obstacle));
  bounds_.reserve(count);
  for (const StaticShape& shape : shapes_) {
    const Vec2 e = bounding_half_extent(shape);
    bounds_.push_back({shape.centre - e, shape.centre + e});
  }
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
  clearance_.assign(static_cast<std::size_t>(clearance_columns_ * clearance_rows_), kSingleBinRadius);
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const Vec2 lo_corner = bounds_[i].lo - margin;
    const Vec2 hi_corner = bounds_[i].hi + margin;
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

SmallIndexSet StaticScene::binned(Vec2 lo, Vec2 hi) const {
  if (bins_.empty()) return {};
  // Bins list the shapes within kBinMargin of them, so the rectangle may shrink by the margin on
  // every side (to its centre at most): a shape overlapping [lo, hi] comes within the margin of
  // the point of the shrunk rectangle nearest to it. Queries of radius up to the margin shrink to a
  // point, i.e. one bin.
  const Vec2 centre = (lo + hi) * 0.5;
  const Vec2 shrunk{std::max(0.5 * (hi.x - lo.x) - kSingleBinRadius, 0.0),
                    std::max(0.5 * (hi.y - lo.y) - kSingleBinRadius, 0.0)};
  if (shrunk == Vec2{}) return bin_at(centre);
  const BinSpan span = bin_span(centre - shrunk, centre + shrunk);
  SmallIndexSet found;
  for (std::ptrdiff_t r = span.row_lo; r <= span.row_hi; ++r)
    for (std::ptrdiff_t k = span.column_lo; k <= span.column_hi; ++k)
      found = found | bins_[static_cast<std::size_t>(r * columns_ + k)];
  return found;
}

SmallIndexSet StaticScene::bin_at(Vec2 point) const {
  return bins_[static_cast<std::size_t>(bin_index(point.y, grid_origin_.y, rows_) * columns_ +
                                        bin_index(point.x, grid_origin_.x, columns_))];
}

SmallIndexSet StaticScene::shapes_near_exact(Vec2 point, double radius) const {
  MCSWARM_ASSERT(!bins_.empty(), "a scene without shapes has infinite clearance");
  const Bounds query{point - Vec2{radius, radius}, point + Vec2{radius, radius}};
  // The robots' queries need only the bin of the point itself (binned() would shrink their square
  // to its centre, which may round to the other side of a bin edge; either bin lists every shape
  // within the margin of the point).
  const SmallIndexSet candidates = radius <= kSingleBinRadius ? bin_at(point) : binned(query.lo, query.hi);
  SmallIndexSet near;
  for (const std::size_t i : candidates)
    if (!apart(i, query) && signed_distance(shapes_[i], point) <= radius) near.insert(i);
  return near;
}

std::optional<RayHit> StaticScene::cast_ray(Vec2 origin, Vec2 unit_direction, double max_range) const {
  MCSWARM_ASSERT(std::isfinite(origin.x) && std::isfinite(origin.y) && max_range >= 0.0 && std::isfinite(max_range),
                 "ray cast needs a finite origin and range");
  const Bounds ray = ray_bounds(origin, unit_direction, max_range);
  return cast_ray(origin, unit_direction, max_range, binned(ray.lo, ray.hi));
}

}  // namespace mcswarm
