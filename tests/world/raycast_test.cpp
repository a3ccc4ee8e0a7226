// Tests of world/raycast.hpp: ray casts against each primitive with hand-computed distances, the
// signed surface distance, and StaticScene's broadphase against brute force.
#include "mcswarm/world/raycast.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr double kPi = std::numbers::pi;

StaticShape box_shape(Vec2 centre, Vec2 size, int yaw_deg = 0) {
  return StaticShape::from(Box{"b", centre, size, yaw_deg});
}

Vec2 unit(double x, double y) {
  const double n = std::hypot(x, y);
  return {x / n, y / n};
}

// --- boxes -------------------------------------------------------------------------------------

TEST(RaycastBox, AxisAlignedFace) {
  // Box centred (2, 0), 1 x 0.5: its -x face is x = 2 - 0.5 = 1.5. From the origin along +x: 1.5.
  const StaticShape b = box_shape({2, 0}, {1, 0.5});
  EXPECT_DOUBLE_EQ(cast_ray({0, 0}, {1, 0}, 10.0, b).value(), 1.5);
  // From (2, -1) along +y: the -y face is y = -0.25, so 0.75.
  EXPECT_DOUBLE_EQ(cast_ray({2, -1}, {0, 1}, 10.0, b).value(), 0.75);
}

TEST(RaycastBox, MaxRangeCutOffIsInclusive) {
  const StaticShape b = box_shape({2, 0}, {1, 0.5});
  EXPECT_FALSE(cast_ray({0, 0.1}, {1, 0}, 1.0, b));              // the face is 1.5 away
  EXPECT_DOUBLE_EQ(cast_ray({0, 0.1}, {1, 0}, 1.5, b).value(), 1.5);  // exactly at the limit: a hit
}

TEST(RaycastBox, MissesParallelAndBehind) {
  const StaticShape b = box_shape({2, 0}, {1, 0.5});
  EXPECT_FALSE(cast_ray({0, 0.3}, {1, 0}, 10.0, b));   // |y| = 0.3 > 0.25: passes above
  EXPECT_FALSE(cast_ray({0, 0}, {-1, 0}, 10.0, b));    // points away
  EXPECT_FALSE(cast_ray({0, 0}, unit(1, 1), 10.0, b)); // reaches y = 0.25 at x = 0.25 < 1.5
}

TEST(RaycastBox, GrazingFaceAndCornerAreHits) {
  const StaticShape b = box_shape({2, 0}, {1, 0.5});
  // Along the line of the top face y = 0.25: touches it from x = 1.5 on.
  EXPECT_DOUBLE_EQ(cast_ray({0, 0.25}, {1, 0}, 10.0, b).value(), 1.5);
  // From (1, -0.25) at 45 degrees: passes (1.5, 0.25), the top-left corner, and nothing else;
  // the distance is 0.5 * sqrt(2) = 0.70710678.
  EXPECT_NEAR(cast_ray({1, -0.25}, unit(1, 1), 10.0, b).value(), 0.5 * std::sqrt(2.0), 1e-15);
}

TEST(RaycastBox, YawedThirtyDegrees) {
  // Box centred at the origin, 2 x 1 (half sizes 1, 0.5), yaw 30 degrees. A point (x, 0) has box
  // coordinates (x cos30, -x sin30), so it is inside while |x| <= 1 / cos30 = 1.1547 and
  // |x| <= 0.5 / sin30 = 1: a ray from (-3, 0) along +x enters at x = -1, through the box's +y face.
  const StaticShape b = box_shape({0, 0}, {2, 1}, 30);
  EXPECT_NEAR(cast_ray({-3, 0}, {1, 0}, 10.0, b).value(), 2.0, 1e-12);
  // A point (0, y) has box coordinates (y sin30, y cos30): inside while |y| <= 0.5 / cos30 = 0.57735.
  // From (0, -3) along +y: 3 - 0.57735027 = 2.42264973.
  EXPECT_NEAR(cast_ray({0, -3}, {0, 1}, 10.0, b).value(), 3.0 - 0.5 / std::cos(kPi / 6), 1e-12);
  // Along the box's own x axis from 3 m out: the -x face is 1 from the centre, so 2.
  EXPECT_NEAR(cast_ray({-3 * std::cos(kPi / 6), -3 * std::sin(kPi / 6)}, unit(std::cos(kPi / 6), std::sin(kPi / 6)),
                       10.0, b)
                  .value(),
              2.0, 1e-12);
}

TEST(RaycastBox, StartingInsideOrOnTheSurfaceIsNoHit) {
  const StaticShape b = box_shape({2, 0}, {1, 0.5});
  EXPECT_FALSE(cast_ray({2, 0}, {1, 0}, 10.0, b));
  EXPECT_FALSE(cast_ray({1.5, 0}, {1, 0}, 10.0, b));   // on the -x face, heading in
  EXPECT_FALSE(cast_ray({1.5, 0}, {-1, 0}, 10.0, b));  // on the -x face, heading out
}

// --- circles -----------------------------------------------------------------------------------

TEST(RaycastCircle, CylinderStraightAndOffset) {
  const StaticShape cyl = StaticShape::from(Cylinder{"c", {0, 1}, 0.25});
  // Straight at the centre: 1 - 0.25 = 0.75.
  EXPECT_DOUBLE_EQ(cast_ray({0, 0}, {0, 1}, 10.0, cyl).value(), 0.75);
  // 0.15 off the centre line: y = 1 - sqrt(0.25^2 - 0.15^2) = 1 - sqrt(0.04) = 0.8.
  EXPECT_NEAR(cast_ray({0.15, 0}, {0, 1}, 10.0, cyl).value(), 0.8, 1e-15);
}

TEST(RaycastCircle, RobotBody) {
  // A body of radius 0.0362 centred 0.1 ahead: 0.1 - 0.0362 = 0.0638.
  EXPECT_NEAR(cast_ray({0, 0}, {1, 0}, 0.1, Circle{{0.1, 0}, 0.0362}).value(), 0.0638, 1e-15);
  // Cut off by the range.
  EXPECT_FALSE(cast_ray({0, 0}, {1, 0}, 0.06, Circle{{0.1, 0}, 0.0362}));
}

TEST(RaycastCircle, MissBehindAndInside) {
  const Circle c{{0, 1}, 0.25};
  EXPECT_FALSE(cast_ray({0, 0}, {1, 0}, 10.0, c));   // passes 1 m from the centre
  EXPECT_FALSE(cast_ray({0, 0}, {0, -1}, 10.0, c));  // points away
  // A ray from inside the circle (like a rangefinder inside its own body) hits nothing.
  EXPECT_FALSE(cast_ray({0, 1.1}, {0, 1}, 10.0, c));
  EXPECT_FALSE(cast_ray({0, 1.1}, {0, -1}, 10.0, c));
  EXPECT_FALSE(cast_ray({0, 0.75}, {0, 1}, 10.0, c));  // on the surface
}

TEST(RaycastCircle, TangentIsAHit) {
  // From (0, 1) along +x past a unit circle at (2, 0): m = (-2, 1), b = -2, c = 5 - 1 = 4,
  // discriminant b^2 - c = 0, so it touches at t = -b = 2.
  EXPECT_DOUBLE_EQ(cast_ray({0, 1}, {1, 0}, 10.0, Circle{{2, 0}, 1.0}).value(), 2.0);
}

// --- surface distance --------------------------------------------------------------------------

TEST(SurfaceDistance, BoxFaceCornerAndInside) {
  const StaticShape b = box_shape({2, 0}, {1, 0.5});  // x in [1.5, 2.5], y in [-0.25, 0.25]
  const SurfaceDistance face = surface_distance(b, {1.0, 0.1});
  EXPECT_DOUBLE_EQ(face.distance, 0.5);
  EXPECT_DOUBLE_EQ(face.normal.x, -1.0);
  EXPECT_DOUBLE_EQ(face.normal.y, 0.0);
  // Corner (2.5, 0.25); the point (2.8, 0.65) is (0.3, 0.4) from it: distance 0.5, normal (0.6, 0.8).
  const SurfaceDistance corner = surface_distance(b, {2.8, 0.65});
  EXPECT_NEAR(corner.distance, 0.5, 1e-15);
  EXPECT_NEAR(corner.normal.x, 0.6, 1e-15);
  EXPECT_NEAR(corner.normal.y, 0.8, 1e-15);
  // Inside, 0.05 below the top face and 0.4 from the nearest x face: the top face is nearest.
  const SurfaceDistance inside = surface_distance(b, {2.1, 0.2});
  EXPECT_NEAR(inside.distance, -0.05, 1e-15);
  EXPECT_DOUBLE_EQ(inside.normal.y, 1.0);
}

TEST(SurfaceDistance, YawedBoxAndCircle) {
  // 30-degree box, half sizes (1, 0.5): 0.2 beyond its +x face along its own axis.
  const StaticShape b = box_shape({0, 0}, {2, 1}, 30);
  const Vec2 axis{std::cos(kPi / 6), std::sin(kPi / 6)};
  const SurfaceDistance d = surface_distance(b, axis * 1.2);
  EXPECT_NEAR(d.distance, 0.2, 1e-15);
  EXPECT_NEAR(d.normal.x, axis.x, 1e-15);
  EXPECT_NEAR(d.normal.y, axis.y, 1e-15);
  const StaticShape cyl = StaticShape::from(Cylinder{"c", {1, 1}, 0.5});
  const SurfaceDistance c = surface_distance(cyl, {1, 3});
  EXPECT_DOUBLE_EQ(c.distance, 1.5);
  EXPECT_DOUBLE_EQ(c.normal.y, 1.0);
}

TEST(StaticShape, RejectsBadSizes) {
  EXPECT_THROW((void)StaticShape::from(Box{"bad", {0, 0}, {0.0, 1.0}, 0}), Error);
  EXPECT_THROW((void)StaticShape::from(Cylinder{"bad", {0, 0}, -0.1}), Error);
}

// --- StaticScene -------------------------------------------------------------------------------

/// The reference's walls (section 6) plus obstacles of every kind, some yawed.
Arena test_arena() {
  Arena arena;
  arena.walls = {Box{"wall-n", {0, 3}, {6, 0.01}, 0}, Box{"wall-s", {0, -3}, {6, 0.01}, 0},
                 Box{"wall-e", {3, 0}, {0.01, 6}, 0}, Box{"wall-w", {-3, 0}, {0.01, 6}, 0}};
  arena.obstacles = {Box{"box-l-0", {-1.59, -0.70}, {0.4, 0.4}, 256}, Box{"box-l-1", {1.2, 1.4}, {0.4, 0.4}, 30},
                     Box{"box-s-0", {0.1, -1.9}, {0.2, 0.2}, 0},      Box{"box-s-1", {-0.4, 0.6}, {0.2, 0.2}, 77},
                     Cylinder{"cyl-l-0", {1.8, -1.2}, 0.2},           Cylinder{"cyl-s-0", {-2.0, 1.9}, 0.1},
                     Cylinder{"cyl-s-1", {0.5, 0.3}, 0.1}};
  return arena;
}

std::vector<std::size_t> members(NearShapes near) { return {near.begin(), near.end()}; }

std::vector<std::size_t> brute_force_near(const StaticScene& scene, Vec2 point, double radius) {
  std::vector<std::size_t> near;
  for (std::size_t k = 0; k < scene.shapes().size(); ++k)
    if (surface_distance(scene.shapes()[k], point).distance <= radius) near.push_back(k);
  return near;
}

std::optional<RayHit> brute_force_cast(const StaticScene& scene, Vec2 origin, Vec2 direction, double max_range) {
  std::optional<RayHit> best;
  for (std::size_t i = 0; i < scene.shapes().size(); ++i)
    if (const auto t = cast_ray(origin, direction, max_range, scene.shapes()[i]); t && (!best || *t < best->distance))
      best = RayHit{*t, i};
  return best;
}

TEST(StaticScene, ShapeOrderIsWallsThenObstacles) {
  const StaticScene scene(test_arena());
  ASSERT_EQ(scene.shapes().size(), 11U);
  EXPECT_EQ(scene.shapes()[2].kind, ShapeKind::kBox);     // wall-e
  EXPECT_DOUBLE_EQ(scene.shapes()[2].centre.x, 3.0);
  EXPECT_EQ(scene.shapes()[8].kind, ShapeKind::kCircle);  // cyl-l-0
  EXPECT_DOUBLE_EQ(scene.shapes()[8].radius, 0.2);
}

TEST(StaticScene, CastRayAgainstTheEastWall) {
  const StaticScene scene(test_arena());
  // From (2, 0) along +x: the east wall's inner face is x = 3 - 0.005 = 2.995.
  const auto hit = scene.cast_ray({2, 0}, {1, 0}, 5.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 0.995, 1e-15);
  EXPECT_EQ(hit->shape, 2U);
  EXPECT_FALSE(scene.cast_ray({2, 0}, {1, 0}, 0.9));
}

TEST(StaticScene, BroadphaseNeverMissesAHit) {
  const StaticScene scene(test_arena());
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 99));
  int hits = 0;
  for (int i = 0; i < 40000; ++i) {
    // Half long rays from anywhere (also outside the walls), half rangefinder-length rays.
    const Vec2 origin{random.uniform(-3.3, 3.3), random.uniform(-3.3, 3.3)};
    const Vec2 direction = unit_vector(random.uniform(-kPi, kPi));
    const double range = i % 2 == 0 ? random.uniform(0.0, 9.0) : random.uniform(0.0, 0.15);
    const auto expected = brute_force_cast(scene, origin, direction, range);
    const auto got = scene.cast_ray(origin, direction, range);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << i;
    if (expected) {
      ++hits;
      EXPECT_EQ(expected->distance, got->distance);
      EXPECT_EQ(expected->shape, got->shape);
    }
  }
  EXPECT_GT(hits, 10000);  // the sample really exercises hits
}

TEST(StaticScene, ShapesNearMatchesBruteForce) {
  const StaticScene scene(test_arena());
  RandomStream random(stream_key(2, StreamKind::kNodePlacement, 99));
  int non_empty = 0;
  for (int i = 0; i < 40000; ++i) {
    const Vec2 p{random.uniform(-3.3, 3.3), random.uniform(-3.3, 3.3)};
    const double radius = random.uniform(0.0, StaticScene::kMaxNearRadius);
    const std::vector<std::size_t> expected = brute_force_near(scene, p, radius);
    ASSERT_EQ(members(scene.shapes_near(p, radius)), expected) << "query " << i;
    non_empty += expected.empty() ? 0 : 1;
  }
  EXPECT_GT(non_empty, 4000);  // the sample really exercises shapes near
}

TEST(StaticScene, OpenSpaceHasNoNearShapes) {
  const StaticScene scene(test_arena());
  EXPECT_TRUE(scene.shapes_near({0.0, 0.0}, 0.14).empty());
  // 0.1 from the north wall's inner face (y = 2.995).
  EXPECT_EQ(members(scene.shapes_near({0.0, 2.895}, 0.1 + 1e-9)), std::vector<std::size_t>{0});
}

TEST(StaticScene, EmptyArena) {
  const StaticScene scene{Arena{}};
  EXPECT_TRUE(scene.shapes().empty());
  EXPECT_TRUE(scene.shapes_near({0, 0}, StaticScene::kMaxNearRadius).empty());
  EXPECT_FALSE(scene.cast_ray({0, 0}, {1, 0}, 10.0));
}

TEST(StaticScene, CandidateCastsMatchBruteForceAlsoWhenGrazing) {
  // The candidate cast skips shapes whose bounding rectangle the ray's misses. Rays that end on a
  // face, run along one, or stop just short of one must give exactly the brute-force answer.
  const StaticScene scene(test_arena());
  std::vector<std::size_t> all(scene.shapes().size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  struct Ray {
    Vec2 origin, direction;
    double range;
  };
  std::vector<Ray> rays = {
      {{2.9, 0.0}, {1, 0}, 0.095},                      // ends exactly on the east wall's face x = 2.995
      {{2.9, 0.0}, {1, 0}, std::nextafter(0.095, 0.0)},  // stops just short of it
      {{0.0, 2.995}, {1, 0}, 0.1},                      // along the north wall's face
      {{0.0, 2.995 - 1e-12}, {1, 0}, 0.1},              // just below that face
      {{0.1, -2.1}, {0, 1}, 0.1},                       // ends exactly on box-s-0's face y = -2.0
      {{0.1, -2.1}, {0, 1}, std::nextafter(0.1, 0.0)},  // stops just short of it
      {{0.0, -2.1}, {0, 1}, 0.2},                       // along box-s-0's side x = 0
      {{1.6, -1.5}, {0, 1}, 0.3},                       // grazes cyl-l-0 at (1.6, -1.2), at the limit
      {{1.6 - 1e-12, -1.5}, {0, 1}, 0.3},               // passes just beside it
  };
  RandomStream random(stream_key(3, StreamKind::kNodePlacement, 99));
  for (int i = 0; i < 40000; ++i)
    rays.push_back({{random.uniform(-3.1, 3.1), random.uniform(-3.1, 3.1)}, unit_vector(random.uniform(-kPi, kPi)),
                    random.uniform(0.0, 0.15)});
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    const auto expected = brute_force_cast(scene, r.origin, r.direction, r.range);
    const auto got = scene.cast_ray(r.origin, r.direction, r.range, all);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << i;
    if (expected) {
      EXPECT_EQ(expected->distance, got->distance) << "ray " << i;
      EXPECT_EQ(expected->shape, got->shape) << "ray " << i;
    }
  }
}

TEST(StaticScene, ClearanceIsALowerBoundOnTheDistanceToEverySurface) {
  // The clearance may be pessimistic, never optimistic: at no point is a surface nearer than it,
  // also outside the walls and inside obstacles (where it is negative). It stays below the bin
  // margin, and away from every shape it is close to that margin.
  const StaticScene scene(test_arena());
  RandomStream random(stream_key(4, StreamKind::kNodePlacement, 99));
  for (int i = 0; i < 100000; ++i) {
    const Vec2 p{random.uniform(-3.5, 3.5), random.uniform(-3.5, 3.5)};
    double nearest = std::numeric_limits<double>::infinity();
    for (const StaticShape& shape : scene.shapes()) nearest = std::min(nearest, surface_distance(shape, p).distance);
    const double clearance = scene.clearance(p);
    ASSERT_LE(clearance, nearest) << p.x << ", " << p.y;
    ASSERT_LT(clearance, StaticScene::kBinMargin);
    // The bound is at most a cell diagonal (0.0707 m) pessimistic: half of it from the point to its
    // cell's centre, half subtracted there. And it is capped at the margin.
    ASSERT_GE(clearance, std::min(nearest, StaticScene::kBinMargin) - 0.0708) << p.x << ", " << p.y;
  }
  EXPECT_GT(scene.clearance({0.0, 0.0}), 0.14);  // open space
}

TEST(StaticScene, ClearanceOfAnEmptySceneIsInfinite) {
  const StaticScene scene{Arena{}};
  EXPECT_EQ(scene.clearance({0.0, 0.0}), std::numeric_limits<double>::infinity());
}

/// A 60 x 60 m arena (the size of a 1000-robot swarm at the paper's density) with 1200 obstacles of
/// every kind on a jittered lattice, some of them touching.
Arena large_arena() {
  Arena arena;
  arena.half_extent = 30.0;
  arena.walls = {Box{"wall-n", {0, 30}, {60, 0.01}, 0}, Box{"wall-s", {0, -30}, {60, 0.01}, 0},
                 Box{"wall-e", {30, 0}, {0.01, 60}, 0}, Box{"wall-w", {-30, 0}, {0.01, 60}, 0}};
  RandomStream random(stream_key(5, StreamKind::kNodePlacement, 99));
  for (int i = 0; i < 1200; ++i) {
    const Vec2 centre{-29.0 + 1.7 * (i % 35) + random.uniform(-0.6, 0.6), -29.0 + 1.7 * (i / 35) + random.uniform(-0.6, 0.6)};
    if (i % 3 == 0)
      arena.obstacles.emplace_back(Cylinder{"c", centre, random.uniform(0.05, 0.3)});
    else
      arena.obstacles.emplace_back(Box{"b", centre, {random.uniform(0.1, 0.5), random.uniform(0.1, 0.5)},
                                       static_cast<int>(random.below(360))});
  }
  return arena;
}

TEST(StaticScene, ALargeSceneMatchesBruteForce) {
  // Any number of shapes: proximity queries, rangefinder rays and rays across the whole arena (the
  // walk over the bins) give exactly the brute-force answers, ties to the lowest index included.
  const StaticScene scene(large_arena());
  ASSERT_EQ(scene.shapes().size(), 1204U);
  RandomStream random(stream_key(6, StreamKind::kNodePlacement, 99));
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 p{random.uniform(-31.0, 31.0), random.uniform(-31.0, 31.0)};
    const double radius = random.uniform(0.0, StaticScene::kMaxNearRadius);
    ASSERT_EQ(members(scene.shapes_near(p, radius)), brute_force_near(scene, p, radius)) << "query " << i;
    const Vec2 direction = unit_vector(random.uniform(-kPi, kPi));
    const double range = i % 2 == 0 ? random.uniform(0.0, 90.0) : random.uniform(0.0, 0.15);
    const auto expected = brute_force_cast(scene, p, direction, range);
    const auto got = scene.cast_ray(p, direction, range);
    ASSERT_EQ(expected.has_value(), got.has_value()) << "ray " << i;
    if (expected) {
      ++hits;
      EXPECT_EQ(expected->distance, got->distance) << "ray " << i;
      EXPECT_EQ(expected->shape, got->shape) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 1500);
}

TEST(StaticScene, AxisAlignedRaysAlongBinEdgesFindTheFirstHit) {
  // Rays along the grid lines and through bin corners, where the walk steps in x and y at once.
  const StaticScene scene(large_arena());
  for (int i = -100; i <= 100; ++i) {
    const double c = 0.25 * i;
    for (const auto& [origin, direction] : {std::pair{Vec2{-31.0, c}, Vec2{1, 0}}, std::pair{Vec2{c, 31.0}, Vec2{0, -1}},
                                            std::pair{Vec2{c, c}, unit(1, 1)}, std::pair{Vec2{c, -c}, unit(-1, 1)}}) {
      const auto expected = brute_force_cast(scene, origin, direction, 100.0);
      const auto got = scene.cast_ray(origin, direction, 100.0);
      ASSERT_EQ(expected.has_value(), got.has_value()) << c;
      if (expected) {
        EXPECT_EQ(expected->distance, got->distance) << c;
        EXPECT_EQ(expected->shape, got->shape) << c;
      }
    }
  }
}

TEST(StaticScene, RejectsTooManyShapesNearOneBin) {
  Arena arena;
  for (int i = 0; i < 65; ++i) arena.obstacles.emplace_back(Cylinder{"c", {0.001 * i, 0}, 0.01});
  EXPECT_THROW(StaticScene{arena}, Error);
  arena.obstacles.pop_back();
  EXPECT_NO_THROW(StaticScene{arena});
}

}  // namespace
}  // namespace mcswarm
