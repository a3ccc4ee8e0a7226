// A swarm of 200 robots in an arena scaled to it at the paper's density (scaled_for_swarm) runs
// with the invariants of whole runs: no NaN pose, every robot inside the walls, coverage never
// decreasing, and no two robots overlapping by more than the contact tolerance (1 mm: overlaps never
// grow beyond what one sub-step of motion creates, robot/contacts.hpp). The radio is the paper's
// (link model and mixed-criticality MAC, acknowledgement bit-fields of 200 nodes), the policy mixed,
// as in configs/swarm-1000.toml.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

constexpr int kRobots = 200;
constexpr double kContactTolerance = 1e-3;  // m

SimulationSettings large_swarm(int seconds) {
  SimulationSettings settings;
  settings.arena = scaled_for_swarm(ArenaGeneratorSettings{}, kRobots);
  settings.seed = 3;
  settings.duration = seconds_to_ticks(seconds);
  return settings;
}

/// The largest overlap of two robot bodies, m (0 if none overlap), over all pairs.
double worst_robot_overlap(const std::vector<BodyState>& bodies, double body_radius) {
  double worst = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < bodies.size(); ++j) {
      const double distance = std::sqrt(squared_norm(bodies[j].pose.position - bodies[i].pose.position));
      worst = std::max(worst, 2.0 * body_radius - distance);
    }
  }
  return worst;
}

TEST(LargeSwarm, TwoHundredRobotsKeepTheInvariantsOfAWholeRun) {
  constexpr int kSeconds = 60;
  Simulation simulation(large_swarm(kSeconds));
  ASSERT_EQ(simulation.state().bodies.size(), static_cast<std::size_t>(kRobots));
  const double limit = simulation.spec().arena.half_extent;
  const double body_radius = simulation.spec().settings.robot.body_radius;
  std::size_t checked = 0;
  double worst_overlap = 0.0;
  while (simulation.now() < Tick(kSeconds * kTicksPerSecond)) {
    simulation.step();
    for (const BodyState& body : simulation.state().bodies) {
      ASSERT_TRUE(std::isfinite(body.pose.position.x) && std::isfinite(body.pose.position.y) &&
                  std::isfinite(body.pose.yaw))
          << "t=" << simulation.now().count();
      ASSERT_LT(std::fabs(body.pose.position.x), limit) << "t=" << simulation.now().count();
      ASSERT_LT(std::fabs(body.pose.position.y), limit) << "t=" << simulation.now().count();
    }
    if (simulation.now().count() % 10 == 0) {
      worst_overlap = std::max(worst_overlap, worst_robot_overlap(simulation.state().bodies, body_radius));
      ASSERT_LT(worst_overlap, kContactTolerance) << "t=" << simulation.now().count();
    }
    const auto& series = simulation.series();
    if (series.size() > checked) {
      const SecondSample& sample = series.back();
      ASSERT_GE(sample.coverage, 0.0);
      ASSERT_LE(sample.coverage, 1.0);
      if (series.size() > 1) {
        ASSERT_GE(sample.coverage, series[series.size() - 2].coverage) << sample.time_s << " s";
      }
      checked = series.size();
    }
  }
  ASSERT_EQ(simulation.series().size(), static_cast<std::size_t>(kSeconds));
  // The swarm moves and explores, and talks.
  EXPECT_GT(simulation.series().back().coverage, simulation.series().front().coverage);
  EXPECT_GT(simulation.series().back().messages_sent, 0u);
  EXPECT_GT(simulation.series().back().messages_confirmed, 0u);
}

}  // namespace
}  // namespace mcswarm
