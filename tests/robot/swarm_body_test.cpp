// Tests of robot/swarm_body.hpp: the tick as a whole. The motion law and contacts have their own
// tests (motion_test.cpp, contacts_test.cpp); here: independence of robot order, the broadphase
// never missing a contact, and the command cap.
#include "mcswarm/robot/swarm_body.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <numbers>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "test_arena.hpp"

namespace mcswarm {
namespace {

using testing::at_rest;
using testing::straight;
using testing::walled_arena;

using testing::kPi;
using testing::kRadius;

TEST(AdvanceBodies, TwoRobotResultsDoNotDependOnTheirOrder) {
  // A shove, off-centre so that normal and friction both act, with the robots in either order.
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  std::vector<BodyState> forward{at_rest({0.0, 0.0}), at_rest({0.15, 0.02}, 1.0)};
  std::vector<WheelCommand> forward_commands{straight(0.1), {0.03, -0.02}};
  std::vector<BodyState> reverse{forward[1], forward[0]};
  std::vector<WheelCommand> reverse_commands{forward_commands[1], forward_commands[0]};
  for (int t = 0; t < 400; ++t) {
    advance_bodies(spec, scene, forward, forward_commands);
    advance_bodies(spec, scene, reverse, reverse_commands);
    for (std::size_t i = 0; i < 2; ++i) {
      const BodyState& a = forward[i];
      const BodyState& b = reverse[1 - i];
      ASSERT_EQ(a.pose.position, b.pose.position) << "tick " << t;
      ASSERT_EQ(a.pose.yaw, b.pose.yaw);
      ASSERT_EQ(a.velocity, b.velocity);
    }
  }
  EXPECT_LT(distance(forward[0].pose.position, forward[1].pose.position), 2 * kRadius + 1e-6);  // they met
}

TEST(AdvanceBodies, CrowdResultsDoNotDependOnOrderBeyondRounding) {
  // Several simultaneous contacts per body: the sums of pair corrections are added in a different
  // order, so results agree to rounding, not bit for bit.
  const StaticScene scene(walled_arena({Cylinder{"cyl", {0.0, -0.3}, 0.1}}));
  const PiPuckSpec spec;
  std::vector<BodyState> bodies;
  std::vector<WheelCommand> commands;
  RandomStream random(stream_key(3, StreamKind::kController, 1));
  for (int i = 0; i < 8; ++i) {
    bodies.push_back(at_rest({-0.15 + 0.075 * (i % 4), 0.075 * (i / 4)}, random.uniform(-kPi, kPi)));
    commands.push_back({random.uniform(-0.1, 0.1), random.uniform(-0.1, 0.1)});
  }
  std::vector<std::size_t> order{5, 2, 7, 0, 3, 6, 1, 4};
  std::vector<BodyState> permuted;
  std::vector<WheelCommand> permuted_commands;
  for (const std::size_t i : order) {
    permuted.push_back(bodies[i]);
    permuted_commands.push_back(commands[i]);
  }
  for (int t = 0; t < 300; ++t) {
    advance_bodies(spec, scene, bodies, commands);
    advance_bodies(spec, scene, permuted, permuted_commands);
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_NEAR(distance(permuted[k].pose.position, bodies[order[k]].pose.position), 0.0, 1e-12);
    EXPECT_NEAR(norm(permuted[k].velocity - bodies[order[k]].velocity), 0.0, 1e-12);
  }
}

TEST(AdvanceBodies, FastBodiesStillMeetTheWall) {
  // The broadphase reach follows the fastest body: at 1 m/s (10x any command) a body 5 mm from the
  // wall is still stopped by it within the tick.
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  std::vector<BodyState> bodies{at_rest({2.995 - kRadius - 0.005, 0.0})};
  bodies[0].velocity = {1.0, 0.0};
  const std::vector<WheelCommand> commands{straight(0.1)};
  advance_bodies(spec, scene, bodies, commands);
  EXPECT_NEAR(bodies[0].pose.position.x, 2.995 - kRadius, 1e-12);
  EXPECT_LE(bodies[0].velocity.x, 0.0);
}

TEST(AdvanceBodies, ManyTicksOfFreeMotionMatchTheClosedForm) {
  // In open space after acceleration: 1 mm per tick exactly, for every robot.
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  std::vector<BodyState> bodies;
  for (int i = 0; i < 10; ++i) bodies.push_back(at_rest({-1.0 + 0.2 * i, 0.0}, 0.1 * i));
  const std::vector<WheelCommand> commands(10, straight(0.1));
  for (int t = 0; t < 103; ++t) advance_bodies(spec, scene, bodies, commands);
  // 1.565 mm in the first three ticks, then 100 ticks of 1 mm.
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(distance(bodies[i].pose.position, {-1.0 + 0.2 * i, 0.0}), 0.101565, 1e-12) << i;
}

/// The bits of a double, so that comparisons tell -0 from +0.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(AdvanceBodies, FreeMotionIsTheSubStepOrderBitForBit) {
  // Without possible contacts advance_bodies runs each body's sub-steps in one go, and stops
  // evaluating a body's servos once they leave its velocities unchanged; the result must be that of
  // the documented order (all bodies integrate, then all servos, per sub-step), bit for bit (signed
  // zeros included). 10 bodies take the small-swarm path (no broadphase grid), 30 the general one
  // (the grid finds that none can touch anything). A command is held
  // for 1-4 ticks, so that servos settle within ticks as well as saturate; a sixth of the commands
  // stop the body (zero speed: targets of signed zeros).
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  for (const int count : {10, 30}) {
    RandomStream random(stream_key(21, StreamKind::kNodePlacement, static_cast<std::uint64_t>(count)));
    std::vector<BodyState> bodies;
    std::vector<WheelCommand> commands(static_cast<std::size_t>(count));
    std::vector<int> held_for(static_cast<std::size_t>(count), 0);
    for (int i = 0; i < count; ++i) {
      // Rows of five, 0.8 m apart: in 2 s at most 0.1 m/s nobody comes near anybody or a wall.
      const Vec2 p{-1.6 + 0.8 * (i % 5) + random.uniform(-0.1, 0.1), -2.0 + 0.8 * (i / 5) + random.uniform(-0.1, 0.1)};
      bodies.push_back({Pose{p, random.uniform(-kPi, kPi)}, {random.uniform(-0.07, 0.07), random.uniform(-0.07, 0.07)},
                        random.uniform(-3.0, 3.0)});
    }
    std::vector<BodyState> expected = bodies;
    const Substep substep = substep_of(spec);
    int settled_ticks = 0;  // body-ticks whose servos ended the tick settled (the shortcut's case)
    for (int t = 0; t < 200; ++t) {
      for (std::size_t i = 0; i < commands.size(); ++i) {
        if (held_for[i]-- > 0) continue;
        held_for[i] = static_cast<int>(random.uniform(0.0, 4.0));
        const double left = random.uniform(-0.1, 0.1);
        const double kind = random.uniform(0.0, 6.0);
        commands[i] = kind < 1.0 ? WheelCommand{0.0, 0.0}
                                 : (kind < 3.0 ? WheelCommand{left, -left} : WheelCommand{left, random.uniform(-0.1, 0.1)});
      }
      std::vector<MotionTargets> targets;
      for (int i = 0; i < count; ++i) targets.push_back(motion_targets(spec, expected[i].pose.yaw, commands[i]));
      for (int s = 0; s < spec.physics_substeps; ++s) {
        for (BodyState& body : expected) integrate_pose(body, substep);
        for (int i = 0; i < count; ++i) apply_servos(expected[i], targets[i], substep);
      }
      for (int i = 0; i < count; ++i) {
        BodyState next = expected[i];
        apply_servos(next, targets[i], substep);
        if (bits(next.velocity.x) == bits(expected[i].velocity.x) && bits(next.velocity.y) == bits(expected[i].velocity.y) &&
            bits(next.angular_velocity) == bits(expected[i].angular_velocity))
          ++settled_ticks;
      }
      advance_bodies(spec, scene, bodies, commands);
      for (int i = 0; i < count; ++i) {
        const BodyState& got = bodies[i];
        const BodyState& want = expected[i];
        ASSERT_EQ(bits(got.pose.position.x), bits(want.pose.position.x)) << count << " bodies, tick " << t << " body " << i;
        ASSERT_EQ(bits(got.pose.position.y), bits(want.pose.position.y)) << count << " bodies, tick " << t << " body " << i;
        ASSERT_EQ(bits(got.pose.yaw), bits(want.pose.yaw)) << count << " bodies, tick " << t << " body " << i;
        ASSERT_EQ(bits(got.velocity.x), bits(want.velocity.x)) << count << " bodies, tick " << t << " body " << i;
        ASSERT_EQ(bits(got.velocity.y), bits(want.velocity.y)) << count << " bodies, tick " << t << " body " << i;
        ASSERT_EQ(bits(got.angular_velocity), bits(want.angular_velocity)) << count << " bodies, tick " << t << " body " << i;
      }
    }
    // Both cases occur often: servos still working at the end of a tick, and settled ones.
    EXPECT_GT(settled_ticks, 200 * count / 10) << count << " bodies";
    EXPECT_LT(settled_ticks, 200 * count * 9 / 10) << count << " bodies";
  }
}

TEST(AdvanceBodiesDeathTest, CommandBeyondTheCapIsABug) {
  const StaticScene scene(walled_arena());
  const PiPuckSpec spec;
  std::vector<BodyState> bodies{at_rest({0, 0})};
  const std::vector<WheelCommand> commands{{0.1000001, 0.0}};
  EXPECT_DEATH(advance_bodies(spec, scene, bodies, commands), "max_wheel_speed");
}

}  // namespace
}  // namespace mcswarm
