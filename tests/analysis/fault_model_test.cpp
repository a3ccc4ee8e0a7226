// Tests of analysis/fault_model, fault_injector and fault_scenario: the failure budget and the
// response-time bound by hand, the largest tolerable F, and the bound against the MAC itself
// (radio/mixed_criticality_mac, driven slot by slot): the worst-case injector reaches the bound
// exactly, random admissible fault patterns and other queueing phases never exceed it, and the
// switch analysis predicts exactly when the MAC switches to HI.
#include "mcswarm/analysis/fault_model.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "mcswarm/analysis/fault_injector.hpp"
#include "mcswarm/analysis/fault_scenario.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm::analysis {
namespace {

BoundSettings paper_bounds(Ticks period = Ticks(100)) {
  return {.nodes = 10, .table_length = 10, .buffers = paper_buffers(), .periods = {period, period}, .wait = Ticks(10)};
}

TEST(FaultModel, FailureBudgetPerBlockOfOwnSlots) {
  EXPECT_EQ(own_slots_per_window(100, 10), 10);
  EXPECT_EQ(own_slots_per_window(101, 10), 11);
  EXPECT_EQ(own_slots_per_window(10, 10), 1);
  EXPECT_EQ(own_slots_per_window(11, 10), 2);
  EXPECT_EQ(own_slots_per_window(1, 10), 1);
  const FaultModel three{.failures = 3, .window = 100};
  const std::int64_t expected[] = {0, 1, 2, 3, 3, 3, 3, 3, 3, 3, 3, 4, 5, 6, 6};
  for (std::int64_t n = 0; n < 15; ++n) EXPECT_EQ(max_failed_transmissions(three, 10, 1, n), expected[n]) << n;
  EXPECT_EQ(max_failed_transmissions(three, 10, 1, 25), 9);
  EXPECT_EQ(max_failed_transmissions({.failures = 7, .window = 100}, 10, 2, 25), 9);  // 3 per block at 2 each
  EXPECT_EQ(max_failed_transmissions({.failures = 10, .window = 100}, 10, 1, 25), 25);  // every one
}

TEST(FaultModel, PaperBuffersByHand) {
  // Queued in an own slot after the node sent (wait 10): position goes out 10 ticks later and is
  // confirmed a round after its successful transmission; coverage follows it.
  const BoundSettings s = paper_bounds();
  const ResponseBound pos0 = worst_case_response(s, 0, Criticality::kHi, {.failures = 0, .window = 100});
  EXPECT_TRUE(pos0.bounded);
  EXPECT_EQ(pos0.response, Ticks(20));
  EXPECT_EQ(worst_case_response(s, 1, Criticality::kHi, {.failures = 0, .window = 100}).response, Ticks(30));
  // 3 failures per 100 slots: the first 3 transmissions fail.
  EXPECT_EQ(worst_case_response(s, 0, Criticality::kHi, {.failures = 3, .window = 100}).response, Ticks(50));
  EXPECT_EQ(worst_case_response(s, 1, Criticality::kLo, {.failures = 3, .window = 100}).response, Ticks(60));
  // 6 failures: position confirmed exactly at its TTL of 80; 7: at 90, too late.
  const ResponseBound pos6 = worst_case_response(s, 0, Criticality::kHi, {.failures = 6, .window = 100});
  EXPECT_EQ(pos6.response, Ticks(80));
  EXPECT_TRUE(pos6.meets_ttl);
  const ResponseBound pos7 = worst_case_response(s, 0, Criticality::kHi, {.failures = 7, .window = 100});
  EXPECT_EQ(pos7.response, Ticks(90));
  EXPECT_FALSE(pos7.meets_ttl);
  EXPECT_EQ(largest_tolerable_failures(s, 0, Criticality::kHi, 100), 6u);
  // Coverage: 7 failures per 10 own slots leave 3 for 2 messages; 8 leave 2, and the busy period
  // never ends.
  EXPECT_EQ(worst_case_response(s, 1, Criticality::kHi, {.failures = 7, .window = 100}).response, Ticks(100));
  EXPECT_FALSE(worst_case_response(s, 1, Criticality::kHi, {.failures = 8, .window = 100}).bounded);
  EXPECT_EQ(largest_tolerable_failures(s, 1, Criticality::kHi, 100), 7u);
  // Needing 8 of 9 peers, a failure costs 2 receptions.
  BoundSettings eight = s;
  for (BufferSettings& b : eight.buffers) b.target_acks = 8;
  EXPECT_EQ(worst_case_response(eight, 0, Criticality::kHi, {.failures = 7, .window = 100}).response, Ticks(50));
  EXPECT_EQ(worst_case_response(eight, 0, Criticality::kHi, {.failures = 7, .window = 100}).cost, 2u);
}

TEST(FaultModel, LoBuffersDoNotInterfereInHi) {
  BoundSettings s = paper_bounds();
  s.buffers = {{.name = "chat", .criticality = Criticality::kLo, .ttl = std::nullopt, .target_acks = 9},
               {.name = "alarm", .criticality = Criticality::kHi, .ttl = Ticks(80), .target_acks = 9}};
  const FaultModel f{.failures = 2, .window = 100};
  EXPECT_EQ(worst_case_response(s, 1, Criticality::kLo, f).response, Ticks(50));  // behind chat
  EXPECT_EQ(worst_case_response(s, 1, Criticality::kHi, f).response, Ticks(40));  // chat is gone
}

// The scripted MAC network with the worst-case injector against node `victim`, which queues in
// every buffer at `release` (one of its own slots, after it sent: wait L) and periodically after.
ScenarioOutcome injected(const MixedCriticalitySettings& mac, std::vector<Ticks> periods, const FaultModel& model,
                         std::size_t victim = 3) {
  const Tick release(static_cast<std::int64_t>(victim) + 1 + 10);
  const WorstCaseFaultInjector injector({.nodes = 10, .table_length = 10, .victim = NodeId(static_cast<std::uint16_t>(victim)),
                                         .first_own_slot = release + Ticks(10), .model = model, .target_acks = 9});
  return run_scenario({.nodes = 10, .mac = mac, .victim = NodeId(static_cast<std::uint16_t>(victim)), .periods = periods,
                       .release = release, .end = release + Ticks(3000), .window = model.window},
                      [&](Tick t, NodeId s, NodeId r) { return injector.delivered(t, s, r); });
}

TEST(FaultModel, TheInjectorReachesTheBoundOnTheMac) {
  const BoundSettings s = paper_bounds();
  int compared = 0;
  for (const std::int64_t window : {100, 60, 150}) {
    for (std::uint32_t f = 0; f <= 8; ++f) {
      const FaultModel model{.failures = f, .window = window};
      const ScenarioOutcome run = injected({}, s.periods, model);
      EXPECT_LE(run.failed_receptions_per_window, f) << "admissible pattern";
      for (std::size_t b = 0; b < 2; ++b) {
        const ResponseBound bound = worst_case_response(s, b, Criticality::kHi, model);
        if (!bound.bounded) continue;
        // With hi-only expiry in LO a late position is confirmed late, so the bound is reached
        // even when it exceeds the TTL (as long as the victim stays in LO).
        if (run.switches_to_hi > 0 && !bound.meets_ttl) continue;
        ASSERT_TRUE(run.worst_response(b).has_value()) << f << " " << b;
        EXPECT_EQ(*run.worst_response(b), bound.response) << "F " << f << " W " << window << " buffer " << b;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 40);
}

TEST(FaultModel, APositionBeyondItsTtlExpiresWhenTtlsAlwaysApply) {
  MixedCriticalitySettings mac;
  mac.expiry = ExpiryPolicy::kAlways;
  const ScenarioOutcome run = injected(mac, {Ticks(100), Ticks(100)}, {.failures = 7, .window = 100});
  EXPECT_GT(run.counters[0].expired, 0u);
  EXPECT_EQ(run.counters[0].confirmed, 0u);  // every position needs 8 transmissions: 90 ticks
  const ScenarioOutcome within = injected(mac, {Ticks(100), Ticks(100)}, {.failures = 6, .window = 100});
  EXPECT_EQ(within.counters[0].expired, 0u);
  EXPECT_EQ(*within.worst_response(0), Ticks(80));
}

TEST(FaultModel, RandomAdmissiblePatternsAndPhasesNeverExceedTheBound) {
  // Faults in random own slots of the victim (at most A in any c consecutive), each dropping the
  // frame at random peers (the cost of a failure or more), messages queued with every wait 1..L.
  const BoundSettings s = paper_bounds();
  RandomStream random(2024, StreamKind::kAnalysisMonteCarlo, 99);
  for (int trial = 0; trial < 60; ++trial) {
    const auto f = static_cast<std::uint32_t>(random.below(8));
    const std::int64_t window = 50 + static_cast<std::int64_t>(random.below(100));
    const FaultModel model{.failures = f, .window = window};
    const std::int64_t block = own_slots_per_window(window, 10);
    const std::size_t victim = random.below(10);
    const Tick release(20 + static_cast<std::int64_t>(random.below(10)));
    // Fault decisions per own slot of the victim, drawn in order under the sliding constraint.
    std::vector<std::set<std::size_t>> blocked;
    for (int m = 0; m < 400; ++m) {
      std::int64_t recent = 0;  // receptions failed in the c - 1 own slots before this one
      for (std::int64_t i = std::max<std::int64_t>(0, m - block + 1); i < m; ++i) recent += static_cast<std::int64_t>(blocked[i].size());
      std::set<std::size_t> peers;
      if (random.bernoulli(0.6)) {
        const std::size_t wanted = 1 + random.below(2);
        while (peers.size() < wanted) {
          const std::size_t p = random.below(10);
          if (p != victim) peers.insert(p);
        }
      }
      if (recent + static_cast<std::int64_t>(peers.size()) > static_cast<std::int64_t>(f)) peers.clear();  // stay admissible
      blocked.push_back(peers);
    }
    const auto own = static_cast<std::int64_t>(victim) + 1;  // first own slot tick
    const ReceptionRule rule = [&](Tick t, NodeId sender, NodeId receiver) {
      if (sender.index() != victim) return true;
      const std::int64_t m = (t.count() - own) / 10;
      return m >= static_cast<std::int64_t>(blocked.size()) || blocked[m].count(receiver.index()) == 0;
    };
    const ScenarioOutcome run = run_scenario({.nodes = 10, .mac = {}, .victim = NodeId(static_cast<std::uint16_t>(victim)),
                                              .periods = s.periods, .release = release, .end = Tick(3500), .window = window},
                                             rule);
    ASSERT_LE(run.failed_receptions_per_window, f);
    for (std::size_t b = 0; b < 2; ++b) {
      const ResponseBound bound = worst_case_response(s, b, Criticality::kHi, model);
      if (!bound.bounded || !run.worst_response(b)) continue;
      EXPECT_LE(*run.worst_response(b), bound.response) << "trial " << trial << " F " << f << " W " << window;
    }
  }
}

TEST(FaultModel, TheSwitchAnalysisPredictsTheMacsSwitch) {
  // One message per buffer every 2 rounds keeps the node busy; F failures per 30 slots (3 own
  // slots): with 2 of every 3 failing, failed = 20 > 5 + 29/2 first at the evaluation of the
  // 29th transmission.
  const BoundSettings heavy = paper_bounds(Ticks(20));
  EXPECT_EQ(earliest_switch(heavy, {.failures = 2, .window = 30}, 5.0, 0.5), 29);
  EXPECT_EQ(earliest_switch(heavy, {.failures = 1, .window = 30}, 5.0, 0.5), std::nullopt);
  const ScenarioOutcome run = injected({}, heavy.periods, {.failures = 2, .window = 30});
  ASSERT_TRUE(run.first_hi_tick.has_value());
  EXPECT_EQ(*run.first_hi_tick, Tick(14 + 10 + 29 * 10));  // own slot 30 of the busy period
  // For every F up to "all fail", the MAC switches exactly when the analysis says it can.
  for (const BoundSettings& s : {paper_bounds(), heavy}) {
    for (std::uint32_t f = 0; f <= 10; ++f) {
      const FaultModel model{.failures = f, .window = 100};
      const bool predicted = earliest_switch(s, model, 5.0, 0.5).has_value();
      EXPECT_EQ(injected({}, s.periods, model).switches_to_hi > 0, predicted) << "F " << f << " period " << s.periods[0].count();
    }
  }
  EXPECT_EQ(largest_failures_without_switch(paper_bounds(), 100, 5.0, 0.5), 7u);
}

}  // namespace
}  // namespace mcswarm::analysis
