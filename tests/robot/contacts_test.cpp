// Tests of robot/contacts.hpp: the single-contact impulse laws with hand-computed values, and
// scripted scenarios through advance_bodies (walls, boxes, cylinders, robot against robot) checked
// against the reference figures of section 4.1.
#include "mcswarm/robot/contacts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "test_arena.hpp"

namespace mcswarm {
namespace {

using testing::at_rest;
using testing::straight;
using testing::walled_arena;

using testing::kPi;
using testing::kRadius;
constexpr double kEastFace = 2.995;  // inner face of the east wall

/// Drives `bodies` with fixed commands; `check` runs after every tick.
template <class Check>
void drive(const StaticScene& scene, std::vector<BodyState>& bodies, const std::vector<WheelCommand>& commands,
           int ticks, Check check) {
  const PiPuckSpec spec;
  for (int t = 0; t < ticks; ++t) {
    advance_bodies(spec, scene, bodies, commands);
    check(t);
  }
}

double steady_sliding_speed(double phi) { return 0.1 * (std::sin(phi) - 0.07 * std::cos(phi)); }

// --- the impulse laws --------------------------------------------------------------------------

TEST(StaticContactLaw, RemovesInwardSpeedAndAppliesCoulombFriction) {
  // Wall normal +y (the body is above the surface). Velocity (0.05, -0.02): inward speed 0.02 is
  // removed; friction takes 0.07 * 0.02 = 0.0014 off the tangential 0.05, leaving (0.0486, 0).
  BodyState body = at_rest({0, 0});
  body.velocity = {0.05, -0.02};
  const Vec2 change = static_contact_velocity_change(body, {0, 1}, kRadius, 0.07);
  EXPECT_NEAR(change.x, -0.0014, 1e-17);
  EXPECT_NEAR(change.y, 0.02, 1e-17);
}

TEST(StaticContactLaw, FrictionNeverReversesTheSlip) {
  // Tangential 0.001 < 0.07 * 0.1 = 0.007: the slip stops, it does not turn round.
  BodyState body = at_rest({0, 0});
  body.velocity = {0.001, -0.1};
  const Vec2 change = static_contact_velocity_change(body, {0, 1}, kRadius, 0.07);
  EXPECT_NEAR(body.velocity.x + change.x, 0.0, 1e-18);
  EXPECT_NEAR(body.velocity.y + change.y, 0.0, 1e-18);
}

TEST(StaticContactLaw, LeavingOrRestingBodiesAreUntouched) {
  BodyState body = at_rest({0, 0});
  body.velocity = {0.05, 0.02};
  EXPECT_EQ(static_contact_velocity_change(body, {0, 1}, kRadius, 0.07), Vec2{});
  body.velocity = {0.05, 0.0};
  EXPECT_EQ(static_contact_velocity_change(body, {0, 1}, kRadius, 0.07), Vec2{});
}

TEST(StaticContactLaw, TurningBodySlipsAtItsRim) {
  // Normal +y: the contact point is at (0, -r) from the centre, and turning at omega moves it at
  // omega z x (0, -r) = (r omega, 0). Moving straight in at 0.01 m/s with omega = 1 rad/s, the slip
  // is 0.0362 m/s along +x; friction takes 0.07 * 0.01 = 0.0007 m/s off it.
  BodyState body = at_rest({0, 0});
  body.velocity = {0.0, -0.01};
  body.angular_velocity = 1.0;
  const Vec2 change = static_contact_velocity_change(body, {0, 1}, kRadius, 0.07);
  EXPECT_NEAR(change.x, -0.0007, 1e-17);
  EXPECT_NEAR(change.y, 0.01, 1e-17);
}

TEST(RobotContactLaw, InelasticWithFriction) {
  // a moves at (0.1, 0.01) into a standing b along +x. Normal: the approach 0.1 is shared, each
  // body changes by 0.05. Tangential slip 0.01: cancelling it takes 0.005 from each body, within
  // 0.49 * 0.05 = 0.0245, so it is cancelled: a ends at (0.05, 0.005), b at (0.05, 0.005).
  BodyState a = at_rest({0, 0});
  BodyState b = at_rest({2 * kRadius, 0});
  a.velocity = {0.1, 0.01};
  const Vec2 change = robot_contact_velocity_change(a, b, {1, 0}, kRadius, 0.49);
  EXPECT_NEAR(change.x, -0.05, 1e-17);
  EXPECT_NEAR(change.y, -0.005, 1e-17);
  // Swapping the roles gives the opposite change.
  const Vec2 reverse = robot_contact_velocity_change(b, a, {-1, 0}, kRadius, 0.49);
  EXPECT_EQ(reverse, -change);
  // Separating robots are untouched.
  a.velocity = {-0.1, 0.01};
  EXPECT_EQ(robot_contact_velocity_change(a, b, {1, 0}, kRadius, 0.49), Vec2{});
}

TEST(RobotContactLaw, FrictionIsLimitedByTheNormalImpulse) {
  // Approach 0.01 (each changes by 0.005), slip 0.1: friction at most 0.49 * 0.005 = 0.00245 each.
  BodyState a = at_rest({0, 0});
  BodyState b = at_rest({2 * kRadius, 0});
  a.velocity = {0.01, 0.1};
  const Vec2 change = robot_contact_velocity_change(a, b, {1, 0}, kRadius, 0.49);
  EXPECT_NEAR(change.x, -0.005, 1e-17);
  EXPECT_NEAR(change.y, -0.00245, 1e-17);
}

// --- robot against walls and obstacles ---------------------------------------------------------

TEST(WallContact, DrivingStraightIntoAWallForTenSeconds) {
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({2.9, 0.0})};
  drive(scene, bodies, {straight(0.1)}, 1000, [&](int) {
    // Never inside the wall (only rounding), at every tick.
    ASSERT_LE(bodies[0].pose.position.x + kRadius, kEastFace + 1e-12);
  });
  // Pressed against it: within 1 mm (in fact touching), not moving, heading and y unchanged.
  EXPECT_LT(kEastFace - (bodies[0].pose.position.x + kRadius), 1e-3);
  EXPECT_NEAR(bodies[0].pose.position.x, kEastFace - kRadius, 1e-12);
  EXPECT_DOUBLE_EQ(bodies[0].pose.position.y, 0.0);
  EXPECT_DOUBLE_EQ(bodies[0].pose.yaw, 0.0);
  EXPECT_LE(bodies[0].velocity.x, 1e-15);
}

TEST(WallContact, SlidesAlongAWallAtTheReferenceSpeed) {
  // phi = angle between the heading and the inward normal (+x for the east wall). Steady sliding
  // speed |V| (sin phi - 0.07 cos phi): 45 degrees -> 0.1 * (0.707107 - 0.049497) = 0.0657609 m/s.
  EXPECT_NEAR(steady_sliding_speed(kPi / 4), 0.0657609, 1e-7);
  const StaticScene scene(walled_arena());
  for (const double phi_deg : {10.0, 30.0, 45.0, 60.0, 75.0}) {
    const double phi = degrees_to_radians(phi_deg);
    // Start 5 mm from touching so that contact comes within a second.
    std::vector<BodyState> bodies{at_rest({kEastFace - kRadius - 0.005, -1.0}, phi)};
    drive(scene, bodies, {straight(0.1)}, 300, [&](int) {
      ASSERT_LE(bodies[0].pose.position.x + kRadius, kEastFace + 1e-12);
    });
    const BodyState& b = bodies[0];
    EXPECT_NEAR(b.pose.position.x, kEastFace - kRadius, 1e-12) << phi_deg;
    EXPECT_NEAR(b.velocity.y, steady_sliding_speed(phi), 1e-9) << phi_deg;
    EXPECT_NEAR(b.velocity.x, 0.0, 1e-15) << phi_deg;
    EXPECT_DOUBLE_EQ(b.pose.yaw, phi) << phi_deg;  // the heading is not changed by sliding
  }
}

TEST(WallContact, SticksWithinFourDegreesOfStraightIn) {
  // atan(0.07) = 4.004 degrees: at 3.5 degrees sin - 0.07 cos < 0, the robot stays put.
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({kEastFace - kRadius - 0.002, 0.5}, degrees_to_radians(3.5))};
  drive(scene, bodies, {straight(0.1)}, 100, [](int) {});
  const double y = bodies[0].pose.position.y;
  drive(scene, bodies, {straight(0.1)}, 500, [](int) {});
  EXPECT_DOUBLE_EQ(bodies[0].pose.position.y, y);
  EXPECT_NEAR(bodies[0].pose.position.x, kEastFace - kRadius, 1e-12);
}

TEST(BoxContact, StraightIntoAFaceStaysStuck) {
  // Box 0.4 x 0.4 at the origin: its -x face is x = -0.2; the robot stops with its centre at -0.2362.
  const StaticScene scene(walled_arena({Box{"box", {0, 0}, {0.4, 0.4}, 0}}));
  std::vector<BodyState> bodies{at_rest({-0.5, 0.05})};
  drive(scene, bodies, {straight(0.1)}, 500, [&](int) { ASSERT_LE(bodies[0].pose.position.x, -0.2362 + 1e-12); });
  EXPECT_NEAR(bodies[0].pose.position.x, -0.2362, 1e-12);
  EXPECT_DOUBLE_EQ(bodies[0].pose.position.y, 0.05);
}

TEST(BoxContact, YawedBoxFaceStraightAndSliding) {
  // Box 0.4 x 0.4 yawed 30 degrees at the origin; its local +x face has outward normal
  // n = (cos30, sin30) and lies 0.2 from the centre.
  const StaticScene scene(walled_arena({Box{"box", {0, 0}, {0.4, 0.4}, 30}}));
  const StaticShape& box = scene.shapes()[4];
  const Vec2 n = unit_vector(kPi / 6);
  const Vec2 start = n * 0.25;  // 0.05 from the face, 0.0138 from touching
  {
    // Heading -n: straight in. It stops touching the face (surface distance = radius).
    std::vector<BodyState> bodies{at_rest(start, kPi / 6 + kPi)};
    drive(scene, bodies, {straight(0.1)}, 300, [&](int) {
      ASSERT_GE(surface_distance(box, bodies[0].pose.position).distance, kRadius - 1e-12);
    });
    EXPECT_NEAR(surface_distance(box, bodies[0].pose.position).distance, kRadius, 1e-12);
    EXPECT_NEAR(cross(n, bodies[0].pose.position), 0.0, 1e-12);  // still on the centre line
  }
  {
    // Heading 40 degrees off -n: slides along the face at 0.1 (sin40 - 0.07 cos40) = 0.0589158 m/s.
    const double phi = degrees_to_radians(40.0);
    std::vector<BodyState> bodies{at_rest(start, kPi / 6 + kPi - phi)};
    drive(scene, bodies, {straight(0.1)}, 60, [&](int) {
      ASSERT_GE(surface_distance(box, bodies[0].pose.position).distance, kRadius - 1e-12);
    });
    const Vec2 v = bodies[0].velocity;
    EXPECT_NEAR(dot(v, n), 0.0, 1e-12);
    EXPECT_NEAR(norm(v), steady_sliding_speed(phi), 1e-6);
  }
}

TEST(CylinderContact, OffCentreSlidesRoundCentredSticks) {
  // Cylinder r = 0.1 at the origin; contact distance 0.1 + 0.0362 = 0.1362.
  const StaticScene scene(walled_arena({Cylinder{"cyl", {0, 0}, 0.1}}));
  {
    std::vector<BodyState> bodies{at_rest({-0.5, 0.02})};
    drive(scene, bodies, {straight(0.1)}, 1500, [&](int) {
      ASSERT_GE(norm(bodies[0].pose.position), 0.1362 - 1e-12);
    });
    EXPECT_GT(bodies[0].pose.position.x, 0.5);  // it got round and drove on
    EXPECT_GT(bodies[0].pose.position.y, 0.1);
    EXPECT_DOUBLE_EQ(bodies[0].pose.yaw, 0.0);
  }
  {
    std::vector<BodyState> bodies{at_rest({-0.5, 0.0})};
    drive(scene, bodies, {straight(0.1)}, 1500, [](int) {});
    EXPECT_NEAR(bodies[0].pose.position.x, -0.1362, 1e-12);
    EXPECT_DOUBLE_EQ(bodies[0].pose.position.y, 0.0);
  }
}

TEST(BoxContact, CornerDeflectsTheRobot) {
  // Driving at the corner (-0.2, 0.2) of an axis-aligned box, 1 cm above it: slides off over the top.
  const StaticScene scene(walled_arena({Box{"box", {0, 0}, {0.4, 0.4}, 0}}));
  const StaticShape& box = scene.shapes()[4];
  std::vector<BodyState> bodies{at_rest({-0.6, 0.21})};
  drive(scene, bodies, {straight(0.1)}, 1000, [&](int) {
    ASSERT_GE(surface_distance(box, bodies[0].pose.position).distance, kRadius - 1e-12);
  });
  EXPECT_GT(bodies[0].pose.position.x, 0.3);
  EXPECT_GE(bodies[0].pose.position.y, 0.2 + kRadius - 1e-12);
}

TEST(WallContact, SpinningAgainstAWallIsNotBlocked) {
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({kEastFace - kRadius, 0.0})};
  drive(scene, bodies, {{-0.1, 0.1}}, 10, [](int) {});
  EXPECT_NEAR(bodies[0].angular_velocity, 0.2 / 0.0565, 1e-12);
  EXPECT_NEAR(bodies[0].pose.position.x, kEastFace - kRadius, 1e-12);
}

// --- robot against robot -----------------------------------------------------------------------

TEST(RobotContact, DrivingRobotShovesAStandingOneAtHalfSpeed) {
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.2, 0.0})};
  drive(scene, bodies, {straight(0.1), straight(0.0)}, 400, [&](int) {
    ASSERT_GE(distance(bodies[0].pose.position, bodies[1].pose.position), 2 * kRadius - 1e-3);
  });
  // Contact after about (0.2 - 0.0724) / 0.1 s = 128 ticks; then both move at 0.05 m/s.
  EXPECT_NEAR(bodies[0].velocity.x, 0.05, 1e-12);
  EXPECT_NEAR(bodies[1].velocity.x, 0.05, 1e-12);
  const double x = bodies[1].pose.position.x;
  drive(scene, bodies, {straight(0.1), straight(0.0)}, 100, [](int) {});
  EXPECT_NEAR(bodies[1].pose.position.x - x, 0.05, 1e-9);  // 1 s at 0.05 m/s
  EXPECT_NEAR(distance(bodies[0].pose.position, bodies[1].pose.position), 2 * kRadius, 1e-9);
}

TEST(RobotContact, HeadOnRobotsStop) {
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({0.0, 0.0}, 0.0), at_rest({0.3, 0.0}, kPi)};
  const std::vector<WheelCommand> commands{straight(0.1), straight(0.1)};
  drive(scene, bodies, commands, 300, [](int) {});
  const Vec2 a = bodies[0].pose.position;
  const Vec2 b = bodies[1].pose.position;
  EXPECT_NEAR(distance(a, b), 2 * kRadius, 1e-6);
  drive(scene, bodies, commands, 300, [](int) {});
  EXPECT_NEAR(distance(a, bodies[0].pose.position), 0.0, 1e-12);
  EXPECT_NEAR(distance(b, bodies[1].pose.position), 0.0, 1e-12);
  EXPECT_NEAR(norm(bodies[0].velocity), 0.0, 1e-12);
}

TEST(RobotContact, OffCentreShovePushesBelowTwentyFiveDegreesSlidesOffAboveThirty) {
  // Section 4.1: with mu = 0.49 a pushing robot slides off a standing one only when hitting it
  // more than about 25-30 degrees off-centre. The contact angle at impact is asin(offset / 0.0724).
  const StaticScene scene(walled_arena());
  for (const double angle_deg : {10.0, 20.0, 35.0, 45.0}) {
    const double offset = 2 * kRadius * std::sin(degrees_to_radians(angle_deg));
    std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.2, offset})};
    drive(scene, bodies, {straight(0.1), straight(0.0)}, 600, [](int) {});
    const bool still_pushing = distance(bodies[0].pose.position, bodies[1].pose.position) < 2 * kRadius + 1e-6;
    EXPECT_EQ(still_pushing, angle_deg < 25.0) << angle_deg;
    EXPECT_NEAR(bodies[1].velocity.x, still_pushing ? 0.05 : 0.0, 1e-6) << angle_deg;
  }
}

TEST(RobotContact, ARobotHittingASpinningOneSlidesRoundIt) {
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({0.0, 0.0}), at_rest({0.2, 0.0})};
  drive(scene, bodies, {straight(0.1), {-0.1, 0.1}}, 600, [&](int) {
    ASSERT_GE(distance(bodies[0].pose.position, bodies[1].pose.position), 2 * kRadius - 1e-3);
  });
  // The spinning robot's rim drags the other sideways until it passes: it ends beyond it, driving
  // at full speed, and the spinning robot has been pushed only a little.
  EXPECT_GT(bodies[0].pose.position.x, bodies[1].pose.position.x + 0.2);
  EXPECT_NEAR(bodies[0].velocity.x, 0.1, 1e-12);
  EXPECT_LT(distance(bodies[1].pose.position, {0.2, 0.0}), 0.1);
}

TEST(RobotContact, PushedIntoAWallNeitherOverlapsMuchNorEntersTheWall) {
  // a pushes b against the east wall: b is pinned, a presses on it.
  const StaticScene scene(walled_arena());
  std::vector<BodyState> bodies{at_rest({2.7, 0.0}), at_rest({2.85, 0.0})};
  drive(scene, bodies, {straight(0.1), straight(0.0)}, 1000, [&](int) {
    ASSERT_LE(bodies[1].pose.position.x + kRadius, kEastFace + 1e-12);
    ASSERT_GE(distance(bodies[0].pose.position, bodies[1].pose.position), 2 * kRadius - 1e-3);
  });
  EXPECT_NEAR(bodies[1].pose.position.x, kEastFace - kRadius, 1e-12);
  EXPECT_LT(norm(bodies[0].velocity), 0.01);
}

TEST(RobotContact, CrowdNeverOverlapsMoreThanOneMillimetre) {
  // Ten robots packed 8 cm apart between a box and a cylinder, driving with random commands that
  // change every half second, for 30 s.
  const StaticScene scene(walled_arena({Box{"box", {0.0, 0.35}, {0.4, 0.2}, 20}, Cylinder{"cyl", {0.0, -0.35}, 0.1}}));
  std::vector<BodyState> bodies;
  for (int i = 0; i < 10; ++i)
    bodies.push_back(at_rest({-0.2 + 0.08 * (i % 5), -0.04 + 0.08 * (i / 5)}, 0.7 * i));
  std::vector<WheelCommand> commands(10);
  RandomStream random(stream_key(7, StreamKind::kController, 0));
  const PiPuckSpec spec;
  double worst_robot_overlap = 0.0;
  double worst_static_penetration = 0.0;
  for (int t = 0; t < 3000; ++t) {
    if (t % 50 == 0)
      for (WheelCommand& c : commands) c = {random.uniform(-0.1, 0.1), random.uniform(-0.1, 0.1)};
    advance_bodies(spec, scene, bodies, commands);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      for (std::size_t j = i + 1; j < bodies.size(); ++j)
        worst_robot_overlap = std::max(worst_robot_overlap,
                                       2 * kRadius - distance(bodies[i].pose.position, bodies[j].pose.position));
      for (const StaticShape& shape : scene.shapes())
        worst_static_penetration = std::max(worst_static_penetration,
                                            kRadius - surface_distance(shape, bodies[i].pose.position).distance);
    }
  }
  EXPECT_LT(worst_robot_overlap, 1e-3);
  EXPECT_LT(worst_static_penetration, 1e-3);
  EXPECT_GT(worst_robot_overlap, 0.0);  // the robots really did collide
}

}  // namespace
}  // namespace mcswarm
