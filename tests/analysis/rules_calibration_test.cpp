// Tests of analysis/rules_calibration and of the Monte Carlo's run mode it is built on
// (monte_carlo.hpp, simulate_node_run).
//
// The test that would have caught the validation grid's false alarms (docs/analysis.md, section
// 8): at a node close to overload, fresh replicates of the comparison design under exactly the
// analysed rules -- a simulator that is right by construction -- exceed the independent-message
// KS tolerance 1.9495 / sqrt(n) far more often than the 0.1% it promises, and stay within the
// calibrated tolerance taken from other replicates.
//
// Tolerances: with 100 calibration replicates the calibrated tolerance is their largest KS, which
// a fresh replicate of the same law exceeds with probability 1/101; 5 or more of 100 fresh ones
// would have probability 0.003, so the test allows 4. The independent-message tolerance must be
// exceeded by at least 30 of 100 (about 90 were when this was written; 30 is impossible for a
// tolerance that holds at 99.9%). The replicates are not a scaled Kolmogorov law either: the
// independent-message tolerance for their effective sample (fitted to their median) is
// exceeded by at least 5 of 100 (13 were). Seeds are fixed, so the test is deterministic.
#include "mcswarm/analysis/rules_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcswarm/analysis/monte_carlo.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/analysis/network_analysis.hpp"

namespace mcswarm::analysis {
namespace {

// Two nodes at PDR p, the paper's buffers needing the one peer's ack, one message per buffer
// every 20 ticks: with a table of 2 slots that is the paper's load per round (one message per
// buffer every 10 own slots). At p = 0.465 a message needs 1 / p^2 = 4.6 transmissions and the node
// needs 0.93 transmissions per round.
NetworkModel near_overload_pair(double p = 0.465) {
  NetworkModel model;
  model.pdr = DeliveryMatrix(2);
  model.pdr.set(0, 1, p);
  model.pdr.set(1, 0, p);
  for (BufferSettings& b : model.mac.buffers) b.target_acks = 1;
  model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(20)}, BufferTraffic{.saturated = false, .period = Ticks(20)}};
  return model;
}

// 12000 own slots, as 1200 s of the paper's table; the first 5% and the last 90 ticks left out.
CalibrationDesign design(std::size_t replicates, std::uint64_t seed) {
  return {.end_tick = 24000, .first_tick = 1201, .last_tick = 24000 - 90, .runs = 5, .replicates = replicates, .seed = seed};
}

const std::vector<std::int64_t> kDeadlines = {80, std::int64_t{1} << 40};

TEST(NullDistribution, ReadsQuantilesAndTailsOffTheSortedValues) {
  const NullDistribution d{.values = {1.0, 2.0, 3.0, 4.0}};
  EXPECT_DOUBLE_EQ(d.mean(), 2.5);
  EXPECT_DOUBLE_EQ(d.standard_deviation(), std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(d.quantile(0.5), 2.0);   // order ceil(2) = 2
  EXPECT_DOUBLE_EQ(d.quantile(0.51), 3.0);  // order ceil(2.04) = 3
  EXPECT_DOUBLE_EQ(d.quantile(0.0), 1.0);
  EXPECT_DOUBLE_EQ(d.quantile(1.0), 4.0);
  EXPECT_DOUBLE_EQ(d.fraction_at_least(3.0), 0.5);
  EXPECT_DOUBLE_EQ(d.fraction_at_least(4.5), 0.0);
  EXPECT_THROW((void)d.quantile(1.5), Error);
  EXPECT_THROW((void)NullDistribution{}.quantile(0.5), Error);
}

TEST(NullDistribution, EffectiveMessagesInvertTheKolmogorovMedian) {
  // n independent messages have a median KS distance of about 0.8276 / sqrt(n).
  const NullDistribution d{.values = {0.001, kKolmogorovMedian / 100.0, 0.5}};
  EXPECT_NEAR(effective_messages(d), 10000.0, 1e-6);
  EXPECT_TRUE(std::isinf(effective_messages(NullDistribution{.values = {0.0, 0.0, 0.1}})));
  EXPECT_DOUBLE_EQ(calibrated_ks_tolerance(d), 0.5);  // fewer than 1000 replicates: the largest
}

TEST(MonteCarloRun, RecordsWhatTheLongRunCountsWithTheSameDraws) {
  // The same loop and the same stream: the run's confirmed latencies and HI ticks are the long
  // run's histogram and HI rounds times L, message for message.
  const NetworkModel model = near_overload_pair();
  const NodeModel node = model.node(1);
  const std::int64_t rounds = 3000;
  const NodeStatistics rates = simulate_node(node, {.rounds = rounds, .warmup_rounds = 0, .seed = 7, .stream_index = 3});
  const std::int64_t length = static_cast<std::int64_t>(node.table_length);
  const std::int64_t end = node.own_slot_tick(rounds - 1) + length - 1;
  std::vector<ObservedMessage> messages;
  const NodeRun run = simulate_node_run(node, {.node = 1, .end_tick = end, .hi_from_tick = 1, .seed = 7, .stream_index = 3}, messages);

  EXPECT_EQ(run.hi_ticks, std::llround(rates.hi_fraction * static_cast<double>(rounds)) * length);
  for (std::size_t b = 0; b < 2; ++b) {
    std::vector<double> latency;
    std::uint64_t queued = 0;
    for (const ObservedMessage& m : messages) {
      EXPECT_EQ(m.sender, 1u);
      if (m.buffer != b) continue;
      ++queued;
      EXPECT_LE(m.queued, end);
      if (!m.confirmed) continue;
      const auto l = static_cast<std::size_t>(*m.confirmed - m.queued);
      if (latency.size() <= l) latency.resize(l + 1, 0.0);
      latency[l] += 1.0;
    }
    EXPECT_EQ(queued, run.queued[b]);
    EXPECT_EQ(run.refused[b], 0u);  // both buffers are HI
    const double offered = rates.buffers[b].offered_per_round * static_cast<double>(rounds);
    std::vector<double> expected = rates.buffers[b].latency;
    for (double& x : expected) x = std::round(x * offered);
    ASSERT_EQ(latency.size(), expected.size()) << b;
    for (std::size_t l = 0; l < latency.size(); ++l) EXPECT_EQ(latency[l], expected[l]) << "buffer " << b << ", latency " << l;
  }
  EXPECT_THROW((void)simulate_node_run(node, {.node = 1, .end_tick = 0}, messages), Error);
}

TEST(RulesCalibration, IsDeterministic) {
  const NetworkModel model = near_overload_pair(0.6);
  const NetworkAnalysis analysis = analyse_network(model);
  const Calibration a = calibrate_comparison(model, analysis, design(3, 5), kDeadlines);
  const Calibration b = calibrate_comparison(model, analysis, design(3, 5), kDeadlines);
  EXPECT_EQ(a.ks[1].values, b.ks[1].values);
  EXPECT_EQ(a.hi_fraction.values, b.hi_fraction.values);
  EXPECT_THROW((void)calibrate_comparison(model, analysis, {.end_tick = 100, .first_tick = 50, .last_tick = 200}, kDeadlines), Error);
}

TEST(RulesCalibration, CorrelatedMessagesNeedTheCalibratedToleranceNotTheIndependentOne) {
  const NetworkModel model = near_overload_pair();
  const NetworkAnalysis analysis = analyse_network(model);
  ASSERT_TRUE(analysis.exact);
  ASSERT_GT(analysis.nodes[0].load, 0.9);
  ASSERT_FALSE(analysis.nodes[0].backlogged[1]);

  const Calibration calibration = calibrate_comparison(model, analysis, design(100, 1), kDeadlines);
  const Calibration fresh = calibrate_comparison(model, analysis, design(100, 2), kDeadlines);
  const std::size_t coverage = 1;
  // The messages one replicate compares (both nodes, 5 runs): the independent-message tolerance.
  std::vector<Observation> one(1);
  simulate_rules_run(model, design(1, 2), 0, one[0]);
  const std::size_t messages = compare_runs(analysis, one, kDeadlines).pooled.buffers[coverage].compared * 5;
  const double independent = ks_tolerance(messages);
  const double calibrated = calibrated_ks_tolerance(calibration.ks[coverage]);
  EXPECT_LT(effective_messages(calibration.ks[coverage]), 0.5 * static_cast<double>(messages));

  const double scaled_kolmogorov = ks_tolerance(static_cast<std::size_t>(effective_messages(calibration.ks[coverage])));

  std::size_t beyond_independent = 0, beyond_calibrated = 0, beyond_scaled = 0;
  for (const double ks : fresh.ks[coverage].values) {
    beyond_independent += ks > independent ? 1 : 0;
    beyond_calibrated += ks > calibrated ? 1 : 0;
    beyond_scaled += ks > scaled_kolmogorov ? 1 : 0;
  }
  EXPECT_GE(beyond_independent, 30u) << "independent-message tolerance " << independent << " for " << messages << " messages";
  EXPECT_LE(beyond_calibrated, 4u) << "calibrated tolerance " << calibrated;
  EXPECT_GE(beyond_scaled, 5u) << "scaled Kolmogorov tolerance " << scaled_kolmogorov;
  // The replicates' HI fraction is centred on the analysis (up to the warm-up's bias, which is
  // what the replicates are for): within 3 of their standard deviations.
  EXPECT_LE(std::abs(fresh.hi_fraction.mean() - analysis.hi_fraction), 3.0 * fresh.hi_fraction.standard_deviation());
}

}  // namespace
}  // namespace mcswarm::analysis
