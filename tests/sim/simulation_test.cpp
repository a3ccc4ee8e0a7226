// Tests of sim/simulation.cpp: the tick order, whole-run determinism and invariants of whole runs.
#include "mcswarm/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mcswarm {
namespace {

SimulationSettings short_run(CohesionPolicy policy, double k, std::uint64_t seed, int seconds) {
  SimulationSettings settings;
  settings.cohesion = policy;
  settings.link = LinkModel{PaperLinkModel::with_k(k)};
  settings.seed = seed;
  settings.duration = seconds_to_ticks(seconds);
  return settings;
}

TEST(Simulation, ClockStartsAtOneAndSamplesAtWholeSeconds) {
  Simulation simulation(short_run(NoCohesion{}, 0.25, 1, 3));
  EXPECT_EQ(simulation.now(), Tick(0));
  simulation.step();
  EXPECT_EQ(simulation.now(), Tick(1));
  simulation.run_until(Tick(99));
  EXPECT_TRUE(simulation.series().empty());
  simulation.step();  // t = 100: the first sample, taken before the control steps of tick 100
  ASSERT_EQ(simulation.series().size(), 1u);
  EXPECT_DOUBLE_EQ(simulation.series()[0].time_s, 1.0);
  simulation.run();
  EXPECT_EQ(simulation.now(), Tick(300));
  ASSERT_EQ(simulation.series().size(), 3u);
  EXPECT_DOUBLE_EQ(simulation.series()[2].time_s, 3.0);
}

TEST(Simulation, RobotsStartAtTheArenaStartPoses) {
  const Simulation simulation(short_run(NoCohesion{}, 0.25, 1, 1));
  const auto& arena = simulation.spec().arena;
  ASSERT_EQ(simulation.state().bodies.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(simulation.state().bodies[i].pose.position, arena.robots[i].position);
  }
}

TEST(Simulation, OnlyTheSlotOwnerTransmits) {
  Simulation simulation(short_run(NoCohesion{}, 0.25, 1, 1));
  for (int t = 1; t <= 30; ++t) {
    simulation.step();
    const auto& outgoing = simulation.state().outgoing;
    for (std::size_t i = 0; i < outgoing.size(); ++i) {
      // Node i owns slot i: it sends (a payload or a no-op) exactly in ticks with (t - 1) mod 10 == i.
      EXPECT_EQ(outgoing[i].has_value(), static_cast<std::size_t>((t - 1) % 10) == i) << "t=" << t << " node " << i;
    }
  }
}

std::string series_bytes(const std::vector<SecondSample>& series) {
  std::string bytes;
  for (const auto& sample : series) bytes += metric_csv_fields(sample) + "\n";
  return bytes;
}

TEST(Simulation, SameSettingsSameBytes) {
  Simulation a(short_run(MixedCriticalityCohesion{}, 1.0, 3, 120));
  Simulation b(short_run(MixedCriticalityCohesion{}, 1.0, 3, 120));
  a.run();
  b.run();
  EXPECT_EQ(series_bytes(a.series()), series_bytes(b.series()));
  for (std::size_t i = 0; i < a.state().bodies.size(); ++i) {
    EXPECT_EQ(a.state().bodies[i].pose.position, b.state().bodies[i].pose.position);
    EXPECT_EQ(a.state().bodies[i].pose.yaw, b.state().bodies[i].pose.yaw);
  }
}

TEST(Simulation, DifferentSeedsDiffer) {
  Simulation a(short_run(NoCohesion{}, 0.25, 1, 60));
  Simulation b(short_run(NoCohesion{}, 0.25, 2, 60));
  a.run();
  b.run();
  EXPECT_NE(series_bytes(a.series()), series_bytes(b.series()));
}

// Laws over whole runs of every policy: poses stay finite and inside the walls, coverage never
// decreases, fractions stay in [0, 1], counters never decrease.
class WholeRunInvariants : public ::testing::TestWithParam<int> {};

TEST_P(WholeRunInvariants, HoldEveryTick) {
  const CohesionPolicy policy = kCohesionPolicies[static_cast<std::size_t>(GetParam())].policy;
  Simulation simulation(short_run(policy, 0.5, 11, 1200));
  const double limit = simulation.spec().arena.half_extent;
  std::size_t checked = 0;
  while (simulation.now() < Tick(120000)) {
    simulation.step();
    for (const auto& body : simulation.state().bodies) {
      ASSERT_TRUE(std::isfinite(body.pose.position.x) && std::isfinite(body.pose.position.y) &&
                  std::isfinite(body.pose.yaw));
      ASSERT_LT(std::fabs(body.pose.position.x), limit) << "t=" << simulation.now().count();
      ASSERT_LT(std::fabs(body.pose.position.y), limit) << "t=" << simulation.now().count();
    }
    const auto& series = simulation.series();
    if (series.size() > checked) {
      const SecondSample& s = series.back();
      ASSERT_GE(s.coverage, 0.0);
      ASSERT_LE(s.coverage, 1.0);
      ASSERT_GE(s.coverage_union, 0.0);
      ASSERT_LE(s.coverage_union, 1.0);
      ASSERT_GE(s.hi_fraction, 0.0);
      ASSERT_LE(s.hi_fraction, 1.0);
      if (series.size() > 1) {
        const SecondSample& before = series[series.size() - 2];
        ASSERT_GE(s.coverage, before.coverage) << "coverage decreased at " << s.time_s << " s";
        ASSERT_GE(s.messages_sent, before.messages_sent);
        ASSERT_GE(s.messages_confirmed, before.messages_confirmed);
        ASSERT_GE(s.messages_expired, before.messages_expired);
      }
      checked = series.size();
    }
  }
  ASSERT_EQ(simulation.series().size(), 1200u);
  // The swarm explores: well past the start cells after 20 minutes.
  EXPECT_GT(simulation.series().back().coverage, 0.2);
}

INSTANTIATE_TEST_SUITE_P(EveryPolicy, WholeRunInvariants, ::testing::Range(0, static_cast<int>(kCohesionPolicies.size())),
                         [](const auto& param_info) { return std::string(kCohesionPolicies[static_cast<std::size_t>(param_info.param)].name); });

}  // namespace
}  // namespace mcswarm
