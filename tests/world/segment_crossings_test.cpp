// Tests of StaticScene::segment_crossings (world/raycast.hpp): which walls and obstacles the
// straight line between two points meets, for the radio's obstacle attenuation; hand-built scenes
// with rotated boxes and cylinders, touching and near misses, and agreement with a sampled check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {
namespace {

// A 6 x 6 m arena's four boundary walls plus the given obstacles.
Arena arena_with(std::vector<Obstacle> obstacles) {
  Arena arena;
  arena.walls = {Box{"wall-east", {3.0, 0.0}, {0.01, 6.0}, 0}, Box{"wall-west", {-3.0, 0.0}, {0.01, 6.0}, 0},
                 Box{"wall-north", {0.0, 3.0}, {6.0, 0.01}, 0}, Box{"wall-south", {0.0, -3.0}, {6.0, 0.01}, 0}};
  arena.obstacles = std::move(obstacles);
  return arena;
}

TEST(SegmentCrossings, CountsObstaclesOnTheLineAndWallsSeparately) {
  // A box of 0.4 x 0.4 m at (1, 0) and a cylinder of radius 0.2 m at (-1, 0).
  const StaticScene scene(arena_with({Box{"box", {1.0, 0.0}, {0.4, 0.4}, 0}, Cylinder{"cyl", {-1.0, 0.0}, 0.2}}));
  EXPECT_EQ(scene.wall_count(), 4u);
  EXPECT_EQ(scene.segment_crossings({-2.0, 0.0}, {2.0, 0.0}), (SegmentCrossings{.walls = 0, .obstacles = 2}));
  EXPECT_EQ(scene.segment_crossings({0.0, 0.0}, {2.0, 0.0}), (SegmentCrossings{.walls = 0, .obstacles = 1}));
  EXPECT_EQ(scene.segment_crossings({0.0, 1.0}, {2.0, 1.0}), SegmentCrossings{});  // passes above both
  // Out through the east wall (x = 3 +- 0.005): one wall and the box.
  EXPECT_EQ(scene.segment_crossings({0.0, 0.0}, {3.5, 0.0}), (SegmentCrossings{.walls = 1, .obstacles = 1}));
  // Corner to corner outside the arena crosses two walls.
  EXPECT_EQ(scene.segment_crossings({-3.5, 2.0}, {2.0, 3.5}).walls, 2u);
}

TEST(SegmentCrossings, TouchingCountsAndANearMissDoesNot) {
  // The cylinder's top is at y = 0.2: a horizontal line at y = 0.2 touches it, at 0.2 + 1e-9 misses.
  // The box's top face is y = 0.2 as well (x in [0.8, 1.2]).
  const StaticScene scene(arena_with({Box{"box", {1.0, 0.0}, {0.4, 0.4}, 0}, Cylinder{"cyl", {-1.0, 0.0}, 0.2}}));
  EXPECT_EQ(scene.segment_crossings({-2.0, 0.2}, {2.0, 0.2}).obstacles, 2u);
  EXPECT_EQ(scene.segment_crossings({-2.0, 0.2 + 1e-9}, {2.0, 0.2 + 1e-9}).obstacles, 0u);
  // A segment that ends just before the box (x = 0.8) does not meet it; one that ends on it does.
  EXPECT_EQ(scene.segment_crossings({0.0, 0.0}, {0.8 - 1e-9, 0.0}).obstacles, 0u);
  EXPECT_EQ(scene.segment_crossings({0.0, 0.0}, {0.8, 0.0}).obstacles, 1u);
}

TEST(SegmentCrossings, ARotatedBoxIsTestedInItsOwnFrame) {
  // A 2 x 0.1 m box at the origin turned by 45 degrees: a thin diagonal bar from about (-0.71,
  // -0.71) to (0.71, 0.71). The other diagonal crosses it; a line along the bar's side beyond its
  // end does not; its bounding square ([-0.74, 0.74]^2) is not enough to count.
  const StaticScene scene(arena_with({Box{"bar", {0.0, 0.0}, {2.0, 0.1}, 45}}));
  EXPECT_EQ(scene.segment_crossings({-0.5, 0.5}, {0.5, -0.5}).obstacles, 1u);
  EXPECT_EQ(scene.segment_crossings({0.6, -0.6}, {0.7, -0.5}).obstacles, 0u);   // inside the bounding square only
  EXPECT_EQ(scene.segment_crossings({0.9, 0.9}, {1.5, 1.5}).obstacles, 0u);     // beyond the bar's end
}

TEST(SegmentCrossings, AgreesWithDenseSamplingOnRandomSegments) {
  // A segment meets a shape iff one of its points is inside or on it. Sampling 4001 points along
  // it finds every meeting except those shorter than a sampling step, which the margin excludes.
  const StaticScene scene(arena_with({Box{"b0", {1.0, 1.0}, {0.5, 0.3}, 30}, Box{"b1", {-1.2, 0.4}, {0.3, 0.8}, -70},
                                      Cylinder{"c0", {0.0, -1.0}, 0.3}, Cylinder{"c1", {-1.5, -1.8}, 0.15}}));
  RandomStream random(stream_key(5, StreamKind::kNodePlacement, 7));
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 a{random.uniform(-2.9, 2.9), random.uniform(-2.9, 2.9)};
    const Vec2 b{random.uniform(-2.9, 2.9), random.uniform(-2.9, 2.9)};
    std::uint32_t sampled = 0;
    bool ambiguous = false;
    for (std::size_t i = scene.wall_count(); i < scene.shapes().size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 4000; ++k) {
        const Vec2 point = a + (b - a) * (k / 4000.0);
        nearest = std::min(nearest, surface_distance(scene.shapes()[i], point).distance);
      }
      if (std::fabs(nearest) < 2e-3) ambiguous = true;  // grazing: decided by less than the sampling step
      if (nearest <= 0.0) ++sampled;
    }
    if (ambiguous) continue;
    ++checked;
    EXPECT_EQ(scene.segment_crossings(a, b).obstacles, sampled) << a.x << "," << a.y << " -> " << b.x << "," << b.y;
  }
  EXPECT_GT(checked, 1500);
}

}  // namespace
}  // namespace mcswarm
