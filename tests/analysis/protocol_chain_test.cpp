// Tests of analysis/protocol_chain (and the network layer that builds its node models): closed
// forms by hand (one pair of nodes, perfect links, every link at one p), that the steady state is
// a probability distribution, that the chain agrees with a Monte Carlo of the same rules
// (analysis/monte_carlo) on configurations that exercise every rule, and that the no-backlog
// approximation is exact in light traffic.
//
// Tolerances of the Monte Carlo comparisons: the Monte Carlo is run as kBatches independent
// batches (distinct random streams); for each compared number the batch means give a standard
// error, and the chain must lie within 5 standard errors (plus 1e-9 for numbers that are exactly
// 0 in both). With a normal approximation of the batch mean, a correct chain fails one given
// comparison with probability about 6e-7; there are a few hundred comparisons, so a false alarm
// has a probability below 1e-3 for a random seed, and the seeds are fixed, so the test is
// deterministic.
#include "mcswarm/analysis/protocol_chain.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/analysis/monte_carlo.hpp"
#include "mcswarm/analysis/network_analysis.hpp"

namespace mcswarm::analysis {
namespace {

double power(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

// Node i at (i * spacing, 0), as experiment/radio_experiment's line_layout (not linked here).
std::vector<Vec2> line(std::size_t nodes, double spacing) {
  std::vector<Vec2> p(nodes);
  for (std::size_t i = 0; i < nodes; ++i) p[i] = {spacing * static_cast<double>(i), 0.0};
  return p;
}

DeliveryMatrix uniform(std::size_t nodes, double pdr) {
  DeliveryMatrix m(nodes);
  for (std::size_t s = 0; s < nodes; ++s) {
    for (std::size_t r = 0; r < nodes; ++r) {
      if (r != s) m.set(s, r, pdr);
    }
  }
  return m;
}

BufferSettings buffer(const char* name, Criticality crit, std::optional<Ticks> ttl, std::uint32_t acks) {
  return {.name = name, .criticality = crit, .ttl = ttl, .target_acks = acks};
}

NetworkModel paper_line(double k, double spacing) {
  NetworkModel model;
  model.pdr = DeliveryMatrix::from_positions(line(10, spacing), PaperLinkModel::with_k(k));
  model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(100)}, BufferTraffic{.saturated = false, .period = Ticks(100)}};
  return model;
}

double outcome_total(const BufferStatistics& b) {
  double total = b.expired + b.flushed + b.refused;
  for (const double p : b.latency) total += p;
  return total;
}

TEST(ProtocolChain, OnePairLatencyIsTheWaitPlusAGeometricNumberOfRounds) {
  // Two nodes, one HI buffer without TTL needing the one peer's ack, a message every 1000 ticks
  // (500 rounds): backlog needs ~500 failures in a row, so latency = wait + 2 T with
  // T ~ Geometric(q), q = p^2. The switch to HI comes at the evaluation of the 11th failed
  // transmission (11 > 5 + 11/2), and the node stays in HI for the T - 11 transmissions after it:
  // E[HI rounds per message] = sum_{m >= 12} P(T >= m) = (1 - q)^11 / q.
  const double p = 0.7;
  const double q = p * p;
  NetworkModel model;
  model.pdr = uniform(2, p);
  model.mac.buffers = {buffer("only", Criticality::kHi, std::nullopt, 1)};
  model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(1000)}};
  for (std::size_t j = 0; j < 2; ++j) {
    const ChainResult r = solve_steady_state(model.node(j));
    ASSERT_TRUE(r.converged) << r.failure;
    // Node 0 queues at ticks 1 + 1000 m, its own slots; node 1 at 501 + 1000 m, one tick before its own.
    const std::int64_t wait = j == 0 ? 2 : 1;
    const BufferStatistics& b = r.statistics.buffers[0];
    for (int rounds = 1; rounds <= 40; ++rounds) {
      EXPECT_NEAR(b.latency[static_cast<std::size_t>(wait + 2 * rounds)], power(1.0 - q, rounds - 1) * q, 1e-13) << rounds;
    }
    EXPECT_NEAR(outcome_total(b), 1.0, 1e-12);
    EXPECT_NEAR(b.confirmed, 1.0, 1e-12);
    EXPECT_NEAR(r.statistics.hi_fraction, power(1.0 - q, 11) / q / 500.0, 1e-15);
    EXPECT_NEAR(r.statistics.switches_to_hi_per_round, power(1.0 - q, 11) / 500.0, 1e-15);
    EXPECT_NEAR(r.statistics.failed_per_round, (1.0 / q - 1.0) / 500.0, 1e-13);
  }
}

TEST(ProtocolChain, PerfectLinksConfirmEveryMessageOneRoundAfterItsFirstSlot) {
  // Node j queues both buffers at 1 + 10 j + 100 m and first sends at 11 j + 1 (j >= 1: a wait of
  // j ticks) or 11 (node 0: 10 ticks). Position goes first, coverage one round later.
  NetworkModel model = paper_line(0.25, 0.5);
  model.pdr = uniform(10, 1.0);
  const NetworkAnalysis a = analyse_network(model);
  for (std::size_t j = 0; j < 10; ++j) {
    const std::size_t wait = j == 0 ? 10 : j;
    const NodeStatistics& s = a.nodes[j].statistics;
    EXPECT_EQ(a.nodes[j].method, SolutionMethod::kExact);
    ASSERT_EQ(s.buffers[0].latency.size(), wait + 11);
    EXPECT_NEAR(s.buffers[0].latency[wait + 10], 1.0, 1e-15);
    EXPECT_NEAR(s.buffers[1].latency[wait + 20], 1.0, 1e-15);
    EXPECT_EQ(s.hi_fraction, 0.0);
    EXPECT_NEAR(s.idle_fraction, 0.8, 1e-15);
  }
  EXPECT_NEAR(a.buffers[0].mean_latency, 15.5, 1e-12);
  EXPECT_EQ(a.buffers[0].p50, 15);
  EXPECT_EQ(a.buffers[0].p999, 20);
  EXPECT_EQ(a.hi_fraction, 0.0);
}

TEST(ProtocolChain, EveryLinkAtOnePGivesTheSingleAttemptAndGeometricCounts) {
  // All links at p: the first transmission is confirmed with probability (p^2)^9 and the number
  // of transmissions is the maximum of 9 geometric counts. One message per 10000 ticks: no backlog.
  const double p = 0.95;
  NetworkModel model;
  model.pdr = uniform(10, p);
  model.mac.buffers = {buffer("position", Criticality::kHi, Ticks(80), 9)};
  model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(10000)}};
  const ChainResult r = solve_steady_state(model.node(3));  // queues at 1 + 3000 + 10000 m, waits 3 ticks
  ASSERT_TRUE(r.converged) << r.failure;
  const BufferStatistics& b = r.statistics.buffers[0];
  EXPECT_NEAR(b.latency[13], power(p * p, 9), 1e-14);
  for (int rounds = 1; rounds <= 7; ++rounds) {
    const double all_in = [&](int n) { return power(1.0 - power(1.0 - p * p, n), 9); }(rounds);
    const double all_in_before = rounds == 1 ? 0.0 : power(1.0 - power(1.0 - p * p, rounds - 1), 9);
    EXPECT_NEAR(b.latency[static_cast<std::size_t>(3 + 10 * rounds)], all_in - all_in_before, 1e-14) << rounds;
  }
  EXPECT_NEAR(outcome_total(b), 1.0, 1e-12);
}

TEST(ProtocolChain, TheSteadyStateIsADistribution) {
  const NetworkAnalysis a = analyse_network(paper_line(0.25, 0.4));
  for (const NodeAnalysis& node : a.nodes) {
    ASSERT_EQ(node.method, SolutionMethod::kExact) << node.note;
    EXPECT_LT(node.chain.truncated_per_round, 1e-11);
    for (const BufferStatistics& b : node.statistics.buffers) EXPECT_NEAR(outcome_total(b), 1.0, 1e-8);
    EXPECT_GE(node.statistics.hi_fraction, 0.0);
    EXPECT_LE(node.statistics.hi_fraction + node.statistics.idle_fraction, 1.0 + 1e-12);
  }
  for (const BufferAnalysis& b : a.buffers) {
    double total = b.expired + b.flushed + b.refused + b.unbounded;
    for (const double p : b.latency) total += p;
    EXPECT_NEAR(total, 1.0, 1e-8);
  }
}

// The Monte Carlo in kBatches independent batches: per-batch statistics, to compare the chain
// with batch standard errors.
constexpr int kBatches = 12;

struct Comparison {
  std::vector<NodeStatistics> batches;
  explicit Comparison(const NodeModel& model, std::int64_t rounds) {
    for (int i = 0; i < kBatches; ++i) {
      batches.push_back(simulate_node(model, {.rounds = rounds, .warmup_rounds = 2000, .seed = 77, .stream_index = static_cast<std::uint64_t>(i)}));
    }
  }
  // |exact - mean| against 5 standard errors of the batch means of `of`.
  template <class F>
  void expect_matches(double exact, F&& of, const std::string& what) const {
    double sum = 0.0, squares = 0.0;
    for (const NodeStatistics& s : batches) {
      const double x = of(s);
      sum += x;
      squares += x * x;
    }
    const double mean = sum / kBatches;
    const double variance = (squares - kBatches * mean * mean) / (kBatches - 1);
    const double se = std::sqrt(variance > 0.0 ? variance / kBatches : 0.0);
    EXPECT_LE(std::abs(exact - mean), 5.0 * se + 1e-9) << what << ": chain " << exact << ", Monte Carlo " << mean << " +- " << se;
  }
};

double cdf(const std::vector<double>& pmf, std::size_t l) {
  double c = 0.0;
  for (std::size_t i = 0; i <= l && i < pmf.size(); ++i) c += pmf[i];
  return c;
}

void expect_chain_matches_monte_carlo(const NodeModel& model, std::int64_t rounds) {
  const ChainResult chain = solve_steady_state(model);
  ASSERT_TRUE(chain.converged) << chain.failure;
  const NodeStatistics& x = chain.statistics;
  const Comparison mc(model, rounds);
  mc.expect_matches(x.hi_fraction, [](const NodeStatistics& s) { return s.hi_fraction; }, "HI fraction");
  mc.expect_matches(x.switches_to_hi_per_round, [](const NodeStatistics& s) { return s.switches_to_hi_per_round; }, "switches");
  mc.expect_matches(x.idle_fraction, [](const NodeStatistics& s) { return s.idle_fraction; }, "idle");
  mc.expect_matches(x.failed_per_round, [](const NodeStatistics& s) { return s.failed_per_round; }, "failed");
  for (std::size_t b = 0; b < model.buffers.size(); ++b) {
    const BufferStatistics& e = x.buffers[b];
    const std::string name = model.buffers[b].name;
    mc.expect_matches(e.confirmed_per_round, [b](const NodeStatistics& s) { return s.buffers[b].confirmed_per_round; }, name + " confirmed/round");
    mc.expect_matches(e.expired_per_round, [b](const NodeStatistics& s) { return s.buffers[b].expired_per_round; }, name + " expired/round");
    if (e.saturated) continue;
    mc.expect_matches(e.flushed, [b](const NodeStatistics& s) { return s.buffers[b].flushed; }, name + " flushed");
    mc.expect_matches(e.refused, [b](const NodeStatistics& s) { return s.buffers[b].refused; }, name + " refused");
    for (std::size_t l = 0; l < e.latency.size(); ++l) {
      mc.expect_matches(cdf(e.latency, l), [b, l](const NodeStatistics& s) { return cdf(s.buffers[b].latency, l); },
                        name + " latency CDF at " + std::to_string(l));
    }
  }
}

TEST(ProtocolChain, MatchesTheMonteCarloOnThePapersBuffersWithFrequentSwitches) {
  // Line of 10 at k = 1/4, 0.45 m apart: node 1 switches to HI often and expires positions.
  const NetworkModel network = paper_line(0.25, 0.45);
  expect_chain_matches_monte_carlo(network.node(1), 40000);
}

TEST(ProtocolChain, MatchesTheMonteCarloAtANodeCloseToOverload) {
  // Line of 10 at k = 1/8, 1.5 m: the middle nodes need 0.986 transmissions per round, are in HI
  // 80% of the time and their coverage messages wait 335 ticks on average, behind the backlog of
  // the ones before them. Where the validation grid's coverage KS distance was furthest beyond
  // the independent-message tolerance (docs/analysis.md, section 8), the chain is still the law
  // of the rules. Long batches, since the backlog is correlated over thousands of rounds.
  const NetworkModel network = paper_line(0.125, 1.5);
  expect_chain_matches_monte_carlo(network.node(4), 1000000);
}

TEST(ProtocolChain, MatchesTheMonteCarloWithLoBuffersSomeAcksAndExpiryAlways) {
  // Five nodes, uneven links; an alarm buffer (HI, TTL, 3 of 4 acks), a chat buffer (LO, flushed
  // and refused in HI, 2 acks) and a log buffer (LO, all acks); TTLs enforced in LO too.
  NetworkModel network;
  network.pdr = DeliveryMatrix::from_positions(std::vector<Vec2>{{0, 0}, {1.0, 0.2}, {2.1, 0}, {0.4, 1.3}, {2.5, 1.6}},
                                               PaperLinkModel::with_k(0.8));
  network.mac.buffers = {buffer("alarm", Criticality::kHi, Ticks(30), 3), buffer("chat", Criticality::kLo, Ticks(60), 2),
                         buffer("log", Criticality::kLo, std::nullopt, 4)};
  network.mac.expiry = ExpiryPolicy::kAlways;
  network.mac.threshold_a = 2.0;
  network.mac.threshold_b = 0.25;
  network.traffic = {BufferTraffic{.saturated = false, .period = Ticks(45)}, BufferTraffic{.saturated = false, .period = Ticks(20)},
                     BufferTraffic{.saturated = false, .period = Ticks(60)}};
  expect_chain_matches_monte_carlo(network.node(2), 40000);
}

TEST(ProtocolChain, MatchesTheMonteCarloWithASaturatedLoBuffer) {
  // A LO buffer that always has a message starves the HI buffer below it until failures switch
  // the node to HI; the HI buffer then gets the slots until an idle slot returns the node to LO.
  NetworkModel network;
  network.pdr = uniform(4, 0.7);
  network.mac.buffers = {buffer("bulk", Criticality::kLo, std::nullopt, 3), buffer("alarm", Criticality::kHi, Ticks(50), 3)};
  network.traffic = {BufferTraffic{.saturated = true, .period = Ticks(1)}, BufferTraffic{.saturated = false, .period = Ticks(36)}};
  expect_chain_matches_monte_carlo(network.node(0), 40000);
}

TEST(ProtocolChain, TheNoBacklogApproximationIsExactInLightTraffic) {
  // k = 1/8, 0.25 m apart: every link above 0.94. Both buffers queue together every 10 rounds;
  // the group's busy period takes T_position + T_coverage rounds and is followed by an idle slot
  // (which resets mode and counters) unless it takes 10 rounds or more. The exact chain and the
  // approximation therefore evolve identically except after such a group, and each latency
  // probability, as well as the HI fraction, differs by at most the probability that a group is
  // affected: P(T1 + T2 >= 10) for the group before, plus the same again for a disturbance that
  // carries over (a geometric series whose ratio is that same tiny probability); 2.5 times the
  // first covers both.
  const NetworkModel network = paper_line(0.125, 0.25);
  for (const std::size_t j : {0u, 4u}) {
    const NodeModel node = network.node(j);
    const AttemptDistribution t(node.ack_probabilities(), 9);
    double short_enough = 0.0;
    for (std::uint32_t a = 1; a < 10; ++a) {
      for (std::uint32_t b = 1; a + b < 10; ++b) short_enough += t.probability(a) * t.probability(b);
    }
    const double bound = 2.5 * (1.0 - short_enough);
    ASSERT_LT(bound, 1e-3);
    const ChainResult exact = solve_steady_state(node);
    const ChainResult approx = solve_isolated_groups(node);
    ASSERT_TRUE(exact.converged && approx.converged);
    for (std::size_t b = 0; b < 2; ++b) {
      const auto& e = exact.statistics.buffers[b].latency;
      const auto& a = approx.statistics.buffers[b].latency;
      for (std::size_t l = 0; l < std::max(e.size(), a.size()); ++l) {
        EXPECT_NEAR(l < e.size() ? e[l] : 0.0, l < a.size() ? a[l] : 0.0, bound) << b << " " << l;
      }
    }
    EXPECT_NEAR(exact.statistics.hi_fraction, approx.statistics.hi_fraction, bound);
    EXPECT_GT(exact.statistics.buffers[0].latency[j == 0 ? 20 : 14], 0.25);  // not vacuous: (p^2)^9 > 0.3 in one round
  }
}

TEST(ProtocolChain, AnOverloadedBufferIsSolvedAsBacklogged) {
  // Four nodes; node 0 hears and is heard by everyone with PDR 0.3, the others hear each other
  // with 0.95. Messages need 2 of the 3 peers: at node 0 (q = 0.09 for every peer) that takes
  // E[T] = 3 / (1 - 0.91^2) - 2 / (1 - 0.91^3) = 9.3 transmissions. One coverage and one position
  // message every 10 rounds need at least 0.93 + 0.1 transmissions per round even in HI, so
  // coverage has no steady state at node 0; positions still do. The other nodes are light.
  NetworkModel network;
  network.pdr = uniform(4, 0.95);
  for (std::size_t i = 1; i < 4; ++i) {
    network.pdr.set(0, i, 0.3);
    network.pdr.set(i, 0, 0.3);
  }
  network.mac.buffers = {buffer("position", Criticality::kHi, Ticks(80), 2), buffer("coverage", Criticality::kHi, std::nullopt, 2)};
  network.traffic = {BufferTraffic{.saturated = false, .period = Ticks(40)}, BufferTraffic{.saturated = false, .period = Ticks(40)}};
  const NetworkAnalysis a = analyse_network(network);
  EXPECT_EQ(a.nodes[0].method, SolutionMethod::kExactBacklogged) << a.nodes[0].note;
  EXPECT_FALSE(a.nodes[0].backlogged[0]);
  EXPECT_TRUE(a.nodes[0].backlogged[1]);
  EXPECT_NEAR(a.nodes[0].statistics.hi_fraction, 1.0, 1e-9);
  EXPECT_GT(a.nodes[0].statistics.buffers[0].expired, 0.01);
  for (std::size_t j = 1; j < 4; ++j) EXPECT_EQ(a.nodes[j].method, SolutionMethod::kExact);
  EXPECT_NEAR(a.buffers[1].unbounded, 0.25, 1e-12);  // node 0's quarter of the coverage messages
  EXPECT_EQ(a.buffers[0].unbounded, 0.0);
}

}  // namespace
}  // namespace mcswarm::analysis
