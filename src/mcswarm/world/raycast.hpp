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
// 0.25 m bins records, as one 64-bit word per bin, which shapes' bounding rectangles come within
// 0.15 m of the bin. A query of radius up to 0.15 m (all the robots' queries per tick) then reads
// the one word of the bin its point falls in, and runs the exact test on the candidates only, so a
// robot in open space costs one word load. Shape indices are stable and documented: the arena's
// walls first, in order, then its obstacles in generation order.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <span>
#include <vector>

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
/// if that is at most `max_range`. `unit_direction` must have length 1.
[[nodiscard]] std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                             const Circle& circle);
/// The same for a static shape.
[[nodiscard]] std::optional<double> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                             const StaticShape& shape);

/// A set of small indices (0..63) in one machine word: candidate shapes of a query, or neighbouring
/// robots. Iterating visits the members in increasing order.
class SmallIndexSet {
 public:
  static constexpr std::size_t kCapacity = 64;

  constexpr SmallIndexSet() = default;
  constexpr explicit SmallIndexSet(std::uint64_t bits) : bits_(bits) {}

  [[nodiscard]] constexpr bool empty() const { return bits_ == 0; }
  [[nodiscard]] constexpr std::size_t size() const { return static_cast<std::size_t>(std::popcount(bits_)); }
  [[nodiscard]] constexpr bool contains(std::size_t index) const {
    return index < kCapacity && ((bits_ >> index) & 1U) != 0;
  }
  constexpr void insert(std::size_t index) { bits_ |= std::uint64_t{1} << index; }
  [[nodiscard]] constexpr std::uint64_t bits() const { return bits_; }

  friend constexpr SmallIndexSet operator|(SmallIndexSet a, SmallIndexSet b) { return SmallIndexSet(a.bits_ | b.bits_); }
  friend constexpr bool operator==(SmallIndexSet, SmallIndexSet) = default;

  /// Visits the members in increasing order.
  class Iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = std::size_t;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = std::size_t;

    constexpr Iterator() = default;
    constexpr explicit Iterator(std::uint64_t rest) : rest_(rest) {}
    constexpr std::size_t operator*() const { return static_cast<std::size_t>(std::countr_zero(rest_)); }
    constexpr Iterator& operator++() {
      rest_ &= rest_ - 1;  // clear the lowest member
      return *this;
    }
    constexpr Iterator operator++(int) {
      Iterator before = *this;
      ++*this;
      return before;
    }
    friend constexpr bool operator==(Iterator, Iterator) = default;

   private:
    std::uint64_t rest_ = 0;
  };
  [[nodiscard]] constexpr Iterator begin() const { return Iterator(bits_); }
  [[nodiscard]] constexpr Iterator end() const { return Iterator(0); }

 private:
  std::uint64_t bits_ = 0;
};

/// The first static shape a ray enters.
struct RayHit {
  double distance = 0.0;  ///< m along the ray
  std::size_t shape = 0;  ///< index into StaticScene::shapes()
};

/// The arena's walls and obstacles, prepared once for ray casts and proximity queries.
class StaticScene {
 public:
  /// At most this many walls plus obstacles (the reference arenas have at most 4 + 17).
  static constexpr std::size_t kMaxShapes = SmallIndexSet::kCapacity;
  /// Side of a broadphase bin, m.
  static constexpr double kBinSize = 0.25;
  /// A bin lists every shape whose bounding rectangle comes within this distance of it, m, so that
  /// a query of this radius (less 1 nm, for rounding) or less needs one bin.
  static constexpr double kBinMargin = 0.15;

  /// Fails (mcswarm::Error) if the arena has more than kMaxShapes shapes or a shape with a
  /// non-positive or non-finite size.
  explicit StaticScene(const Arena& arena);

  /// Walls first (in the arena's order), then obstacles (in generation order).
  [[nodiscard]] std::span<const StaticShape> shapes() const { return shapes_; }

  /// The shapes whose surface comes within `radius` of `point` (exact, not a bounding test).
  [[nodiscard]] SmallIndexSet shapes_near(Vec2 point, double radius) const;

  /// The first shape the ray enters within `max_range`, over the whole scene.
  [[nodiscard]] std::optional<RayHit> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range) const;
  /// The same over `candidates` only (e.g. the result of one `shapes_near` reused for several rays).
  [[nodiscard]] std::optional<RayHit> cast_ray(Vec2 origin, Vec2 unit_direction, double max_range,
                                               SmallIndexSet candidates) const;

 private:
  /// Inclusive ranges of bin columns and rows.
  struct BinSpan {
    std::ptrdiff_t column_lo, column_hi, row_lo, row_hi;
  };
  /// The bin column (or row) of a coordinate, clamped to the grid's `count` columns (or rows).
  [[nodiscard]] static std::ptrdiff_t bin_index(double coordinate, double origin, std::ptrdiff_t count);
  /// The bins overlapping the rectangle [lo, hi], clamped to the grid (the grid must not be empty).
  [[nodiscard]] BinSpan bin_span(Vec2 lo, Vec2 hi) const;
  /// Every shape whose bounding rectangle overlaps the rectangle [lo, hi], and possibly a few more.
  [[nodiscard]] SmallIndexSet binned(Vec2 lo, Vec2 hi) const;

  std::vector<StaticShape> shapes_;
  Vec2 grid_origin_;          ///< lower-left corner of bin (0, 0), m
  std::ptrdiff_t columns_ = 0;///< bins along x
  std::ptrdiff_t rows_ = 0;   ///< bins along y
  std::vector<SmallIndexSet> bins_;  ///< row-major, rows_ * columns_
};

}  // namespace mcswarm
