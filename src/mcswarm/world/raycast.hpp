// Exact ray casts and proximity queries against the arena's static shapes.
//
// The rangefinders and the contact solver both ask geometric questions about the arena many times
// per tick: "how far along this ray is the first surface?" and "which walls or obstacles are near
// this robot?". Everything here is exact plane geometry on two primitives, oriented boxes (walls and
// box obstacles, with yaw) and circles (cylinders and robot bodies); there is no tolerance and no
// tessellation.
//
// Ray casts follow one convention, the one of the chipmunk segment queries the reference simulator
// uses: a shape is hit only where the ray *enters* it. A ray whose origin lies inside a shape, or on
// its boundary, does not hit that shape at all (it does not report the point where it leaves). This
// is what makes a robot's own body invisible to its rangefinders, whose origins lie inside the body;
// the rangefinder code also leaves its own body out explicitly. Shapes are closed: a ray that only
// grazes a shape (tangent to a circle, through a box corner, along a box face) hits it at the point
// of contact. A hit exactly at `max_range` counts as a hit.
//
// `StaticScene` is the arena prepared once for these queries: each wall and obstacle becomes a
// `StaticShape` with its axis (cos yaw, sin yaw) and half sizes precomputed, and a uniform grid of
// 0.25 m bins lists, per bin and in increasing index, the shapes whose bounding rectangles come
// within 0.15 m of the bin. A query of radius up to 0.15 m (all the robots' queries per tick) then
// reads the one bin its point falls in, and runs the exact test on that bin's shapes only; its
// answer (`NearShapes`) is a 64-bit mask over the bin's list, so it costs no allocation. The scene
// has no limit on the number of shapes (arenas grow with the swarm); only one bin may list at most
// 64 (64 shapes within a 0.55 m square, far more than a robot could move between). A ray over the
// whole scene walks the bins along its path, nearest first, and stops once a hit is nearer than
// the next bin. Two shortcuts make the common answers cheaper still, and never change one (each
// only skips exact tests that would come out negative):
//  * a finer grid of 0.05 m cells holds, per cell, a lower bound on the distance from any point
//    of the cell to any surface (the `clearance`); a proximity query whose radius is below it is
//    answered "nothing" with one load, which is most queries of robots away from walls;
//  * a candidate whose bounding rectangle is out of reach of the query (or of the ray) is dropped
//    with four comparisons before the exact test; walls are their own bounding rectangles.
// Shape indices are stable and documented: the arena's walls first, in order, then its obstacles
// in generation order.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

/// A circle: a cylinder seen from above, or a robot body.
struct Circle {
  Vec2 centre;          ///< m
  double radius = 0.0;  ///< m
};

enum class ShapeKind : std::uint8_t { kBox, kCircle };

/// A wall or obstacle prepared for geometric queries.
struct StaticShape {
  ShapeKind kind = ShapeKind::kCircle;
  Vec2 centre;           ///< m
  Vec2 axis{1.0, 0.0};   ///< box: unit vector along the box's own x axis, (cos yaw, sin yaw)
  Vec2 half_size;        ///< box: half side lengths along the box's own axes, m
  double radius = 0.0;   ///< circle: radius, m

  /// A box from the arena description; fails (mcswarm::Error) unless both sides are positive.
  static StaticShape from(const Box& box);
  /// A circle from the arena description; fails (mcswarm::Error) unless the radius is positive.
  static StaticShape from(const Cylinder& cylinder);
};

/// Where a point lies relative to a shape's surface.
struct SurfaceDistance {
  double distance = 0.0;  ///< signed distance to the surface, m: positive outside, negative inside
  Vec2 normal;            ///< unit outward normal of the surface at its point closest to the point
};

/// The signed distance from `point` to the surface of `shape` and the outward normal there. Outside
/// a box's corner region the normal points from the corner to the point; inside a box it is the
/// normal of the nearest face. At a circle's exact centre the normal is taken as +x.
[[nodiscard]] SurfaceDistance surface_distance(const StaticShape& shape, Vec2 point);

/// Distance along the ray `origin + t * unit_direction` (t >= 0) to where it first enters `circle`,
/// if that is at most `max_range`. `unit_direction` must have length 1. (Inline: the rangefinders
/// cast every ray at every robot within reach.)
[[nodiscard]] inline std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                                    const Circle& circle) {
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
namespace detail {

/// `a` turned a quarter turn counter-clockwise: the box's own y axis when `a` is its x axis.
constexpr Vec2 perpendicular(Vec2 a) { return {-a.y, a.x}; }

/// A world vector in the box's own frame.
constexpr Vec2 to_box_frame(const StaticShape& box, Vec2 world) {
  return {dot(world, box.axis), dot(world, perpendicular(box.axis))};
}

/// cast_ray for a box.
inline std::optional<double> cast_ray_box(Vec2 origin, Vec2 unit_direction, double max_range, const StaticShape& box) {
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

}  // namespace detail

/// The same for a static shape. (Inline, as the circle's: a call boundary here cost more than the
/// cast, the arguments and the result making round trips through memory.)
[[nodiscard]] inline std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                                    const StaticShape& shape) {
  if (shape.kind == ShapeKind::kCircle)
    return cast_ray(origin, unit_direction, max_range, Circle{shape.centre, shape.radius});
  return detail::cast_ray_box(origin, unit_direction, max_range, shape);
}

/// The first static shape a ray enters.
struct RayHit {
  double distance = 0.0;  ///< m along the ray
  std::size_t shape = 0;  ///< index into StaticScene::shapes()
};

/// The shapes a proximity query found: a subset of one broadphase bin's list of shape indices, as
/// a mask over that list (bit k: the bin's k-th shape). Iterating visits the shape indices in
/// increasing order. It points into the scene it came from, which must outlive it.
class NearShapes {
 public:
  constexpr NearShapes() = default;
  constexpr NearShapes(const std::uint32_t* bin, std::uint64_t mask) : bin_(bin), mask_(mask) {}

  [[nodiscard]] constexpr bool empty() const { return mask_ == 0; }
  [[nodiscard]] constexpr std::size_t size() const { return static_cast<std::size_t>(std::popcount(mask_)); }

  /// Visits the shape indices in increasing order.
  class Iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = std::size_t;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = std::size_t;

    constexpr Iterator() = default;
    constexpr Iterator(const std::uint32_t* bin, std::uint64_t rest) : bin_(bin), rest_(rest) {}
    constexpr std::size_t operator*() const { return bin_[std::countr_zero(rest_)]; }
    constexpr Iterator& operator++() {
      rest_ &= rest_ - 1;  // clear the lowest member
      return *this;
    }
    constexpr Iterator operator++(int) {
      Iterator before = *this;
      ++*this;
      return before;
    }
    friend constexpr bool operator==(Iterator a, Iterator b) { return a.rest_ == b.rest_; }

   private:
    const std::uint32_t* bin_ = nullptr;
    std::uint64_t rest_ = 0;
  };
  [[nodiscard]] constexpr Iterator begin() const { return {bin_, mask_}; }
  [[nodiscard]] constexpr Iterator end() const { return {bin_, 0}; }

 private:
  const std::uint32_t* bin_ = nullptr;
  std::uint64_t mask_ = 0;
};

/// How many walls and obstacles a straight segment meets (see StaticScene::segment_crossings).
struct SegmentCrossings {
  std::uint32_t walls = 0;
  std::uint32_t obstacles = 0;
  friend constexpr bool operator==(SegmentCrossings, SegmentCrossings) = default;
};

/// The arena's walls and obstacles, prepared once for ray casts and proximity queries.
class StaticScene {
 public:
  /// Side of a broadphase bin, m.
  static constexpr double kBinSize = 0.25;
  /// A bin lists every shape whose bounding rectangle comes within this distance of it, m, so that
  /// a query of this radius (less 1 nm, for rounding) or less needs one bin.
  static constexpr double kBinMargin = 0.15;
  /// The largest radius `shapes_near` answers, m: the margin less 1 nm, so that rounding in centres
  /// and extents can never lose a shape on a bin edge.
  static constexpr double kMaxNearRadius = kBinMargin - 1e-9;
  /// At most this many shapes may come within kBinMargin of one bin (NearShapes is one word).
  static constexpr std::size_t kMaxShapesPerBin = 64;
  /// Clearance cells per bin side (a clearance cell is kBinSize / 5 = 0.05 m wide).
  static constexpr int kClearanceCellsPerBin = 5;

  /// Fails (mcswarm::Error) on a shape with a non-positive or non-finite size, or if more than
  /// kMaxShapesPerBin shapes come within kBinMargin of one bin.
  explicit StaticScene(const Arena& arena);

  /// Walls first (in the arena's order), then obstacles (in generation order).
  [[nodiscard]] std::span<const StaticShape> shapes() const { return shapes_; }
  /// The number of walls: shapes()[0, wall_count()) are the walls, the rest the obstacles.
  [[nodiscard]] std::size_t wall_count() const { return wall_count_; }

  /// The walls and the obstacles that the closed segment from `from` to `to` meets (passes through
  /// or touches), each counted once: what lies on the straight line between two robots, for a radio
  /// link's obstacle attenuation. Exact; every shape is tested (after a bounding-rectangle check).
  [[nodiscard]] SegmentCrossings segment_crossings(Vec2 from, Vec2 to) const;

  /// The shapes whose surface comes within `radius` (at most kMaxNearRadius) of `point` (exact,
  /// not a bounding test). Inline, so that the usual answer (nothing, from the clearance) costs the
  /// caller no call.
  [[nodiscard]] NearShapes shapes_near(Vec2 point, double radius) const {
    MCSWARM_ASSERT(std::isfinite(point.x) && std::isfinite(point.y) && radius >= 0.0 && radius <= kMaxNearRadius,
                   "proximity query needs a finite point and a radius within the bin margin");
    if (radius < clearance(point)) return {};
    return shapes_near_exact(point, radius);
  }
  /// A lower bound, m, on the distance from `point` (finite) to the surface of every shape, less
  /// than kBinMargin (or infinite in a scene without shapes); it is not the distance itself. A
  /// `shapes_near` query of a smaller radius finds nothing, and a `cast_ray` from `point` reaches
  /// nothing within it.
  [[nodiscard]] double clearance(Vec2 point) const {
    const std::ptrdiff_t row = cell_index(point.y, grid_origin_.y, kClearanceCellsPerMetre, clearance_rows_);
    const std::ptrdiff_t column = cell_index(point.x, grid_origin_.x, kClearanceCellsPerMetre, clearance_columns_);
    return clearance_[static_cast<std::size_t>(row * clearance_columns_ + column)];
  }

  /// The first shape the ray enters within `max_range`, over the whole scene (on an exact tie, the
  /// lowest index).
  [[nodiscard]] std::optional<RayHit> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range) const;
  /// The same over `candidates` only (shape indices, e.g. the result of one `shapes_near` reused for
  /// several rays). Inline, so that a ray that misses every candidate's bounding rectangle costs
  /// the caller no call.
  template <class ShapeIndices>
  [[nodiscard]] std::optional<RayHit> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                               const ShapeIndices& candidates) const {
    std::optional<RayHit> first;
    double limit = max_range;
    cast_candidates(origin, unit_direction, ray_bounds(origin, unit_direction, max_range), candidates, limit, first);
    return first;
  }

 private:
  static constexpr double kClearanceCellsPerMetre = kClearanceCellsPerBin / kBinSize;

  /// Inclusive ranges of bin columns and rows.
  struct BinSpan {
    std::ptrdiff_t column_lo, column_hi, row_lo, row_hi;
  };
  /// An axis-aligned rectangle, m.
  struct Bounds {
    Vec2 lo, hi;
  };
  /// How far apart, m, a shape's bounding rectangle and a query's rectangle must be before the
  /// query skips the exact test. The exact tests round to about 1e-15 m in an arena a few metres
  /// wide, so a shape this far out of reach can never be found by them.
  static constexpr double kBoundsSlack = 1e-9;

  /// The bounding rectangle of the ray segment from `origin` to `origin + max_range * unit_direction`.
  [[nodiscard]] static Bounds ray_bounds(Vec2 origin, Vec2 unit_direction, double max_range) {
    const Vec2 end = origin + unit_direction * max_range;
    return {{std::min(origin.x, end.x), std::min(origin.y, end.y)}, {std::max(origin.x, end.x), std::max(origin.y, end.y)}};
  }
  /// Whether `query` and the bounding rectangle of shape `i` are more than kBoundsSlack apart, so
  /// that no exact test can find the shape within `query`.
  [[nodiscard]] bool apart(std::size_t i, const Bounds& query) const {
    const Bounds& b = reach_bounds_[i];
    return query.lo.x > b.hi.x || query.hi.x < b.lo.x || query.lo.y > b.hi.y || query.hi.y < b.lo.y;
  }
  /// Casts the ray (whose bounding rectangle is `ray`) at `candidates`, keeping in `first` the
  /// nearest hit within `limit` so far (on an exact tie the lower index, in whatever order the
  /// candidates come) and shrinking `limit` to it.
  template <class ShapeIndices>
  void cast_candidates(Vec2 origin, Vec2 unit_direction, const Bounds& ray, const ShapeIndices& candidates,
                       double& limit, std::optional<RayHit>& first) const {
    // A shape whose bounding rectangle is apart from the ray's cannot be hit: no exact cast needed.
    for (const std::size_t i : candidates) {
      MCSWARM_ASSERT(i < shapes_.size(), "candidate shape index out of range");
      if (apart(i, ray)) continue;
      const auto t = mcswarm::cast_ray(origin, unit_direction, limit, shapes_[i]);
      if (t && (!first || *t < first->distance || (*t == first->distance && i < first->shape))) {
        first = RayHit{*t, i};
        limit = *t;
      }
    }
  }
  /// The shape indices bin `bin` lists (row-major bin index).
  [[nodiscard]] std::span<const std::uint32_t> bin_shapes(std::size_t bin) const {
    return std::span(bin_shapes_).subspan(bin_starts_[bin], bin_starts_[bin + 1] - bin_starts_[bin]);
  }
  /// The row-major index of the one bin containing `point` (clamped to the grid); the grid must not
  /// be empty.
  [[nodiscard]] std::size_t bin_at(Vec2 point) const;
  /// shapes_near after the clearance test.
  [[nodiscard]] NearShapes shapes_near_exact(Vec2 point, double radius) const;
  /// The column (or row) of a coordinate in a grid of cells `1 / cells_per_metre` wide starting at
  /// `origin`, clamped to the grid's `count` columns (or rows).
  [[nodiscard]] static std::ptrdiff_t cell_index(double coordinate, double origin, double cells_per_metre,
                                                 std::ptrdiff_t count) {
    // Clamped into the grid first, so truncation is floor (and cheaper); clamping is monotonic, so
    // a point lying in two rectangles falls in a cell of both spans.
    return static_cast<std::ptrdiff_t>(
        std::clamp((coordinate - origin) * cells_per_metre, 0.0, static_cast<double>(count - 1)));
  }
  /// The bin column (or row) of a coordinate, clamped to the grid's `count` columns (or rows).
  [[nodiscard]] static std::ptrdiff_t bin_index(double coordinate, double origin, std::ptrdiff_t count);
  /// The bins overlapping the rectangle [lo, hi], clamped to the grid (the grid must not be empty).
  [[nodiscard]] BinSpan bin_span(Vec2 lo, Vec2 hi) const;

  std::vector<StaticShape> shapes_;
  std::size_t wall_count_ = 0;  ///< shapes_[0, wall_count_) are walls
  std::vector<Bounds> reach_bounds_;  ///< per shape: its bounding rectangle grown by kBoundsSlack on every side
  Vec2 grid_origin_;          ///< lower-left corner of bin (0, 0), m
  std::ptrdiff_t columns_ = 0;///< bins along x
  std::ptrdiff_t rows_ = 0;   ///< bins along y
  /// Row-major bins: bin b lists bin_shapes_[bin_starts_[b] .. bin_starts_[b + 1]), in increasing
  /// shape index (rows_ * columns_ + 1 entries; empty in a scene without shapes).
  std::vector<std::uint32_t> bin_starts_;
  std::vector<std::uint32_t> bin_shapes_;
  /// Row-major clearance cells over the bins' area, kClearanceCellsPerBin^2 per bin (see
  /// clearance()); one infinite cell in a scene without shapes.
  std::vector<double> clearance_{std::numeric_limits<double>::infinity()};
  std::ptrdiff_t clearance_columns_ = 1;
  std::ptrdiff_t clearance_rows_ = 1;
};

}  // namespace mcswarm
