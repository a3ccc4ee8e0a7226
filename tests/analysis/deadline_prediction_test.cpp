// Tests of analysis/deadline_prediction (the closed form for the predictive cohesion policy) and
// analysis/boundary_search: values by hand, the waits, degenerate cases, agreement with the exact
// chain within the one effect it leaves out (backlog behind the previous position message), and
// a boundary found by bisection having the threshold as its miss probability.
#include "mcswarm/analysis/deadline_prediction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/analysis/boundary_search.hpp"
#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/core/error.hpp"
#include "../test_support.hpp"

namespace mcswarm::analysis {
namespace {

double power(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

std::vector<Vec2> line(std::size_t nodes, double spacing) {
  std::vector<Vec2> p(nodes);
  for (std::size_t i = 0; i < nodes; ++i) p[i] = {spacing * static_cast<double>(i), 0.0};
  return p;
}

TEST(DeadlinePrediction, ByHand) {
  // Nine peers inside d0 (PDR 0.95): 7 transmissions fit into 80 ticks whatever the wait.
  const std::vector<double> near(9, 0.3);
  const double q = 0.95 * 0.95;
  // (The test's 1 - (1 - x)^9 loses about 1e-16 / 7.6e-7 of relative precision; the closed form
  // does not cancel. Hence relative tolerances of 1e-8.)
  const double expected = 1.0 - power(1.0 - power(1.0 - q, 7), 9);
  EXPECT_NEAR(predicted_deadline_miss(near, PaperLinkModel::with_k(0.25)) / expected, 1.0, 1e-8);
  EXPECT_NEAR(expected, 9 * power(0.0975, 7), 1e-12);  // about 7.6e-7
  // A deadline of 85: waits 1..5 leave 8 transmissions, waits 6..10 leave 7.
  const std::vector<double> qs(9, q);
  const double eight = 1.0 - power(1.0 - power(1.0 - q, 8), 9);
  EXPECT_NEAR(deadline_miss(qs, {.deadline = Ticks(85)}) / ((5 * eight + 5 * expected) / 10), 1.0, 1e-8);
  EXPECT_NEAR(deadline_miss_after_wait(qs, {.deadline = Ticks(85)}, 5) / eight, 1.0, 1e-8);
  EXPECT_EQ(deadline_miss(qs, {.deadline = Ticks(85)}),
            (5 * deadline_miss_after_wait(qs, {.deadline = Ticks(85)}, 1) + 5 * deadline_miss_after_wait(qs, {}, 1)) / 10);
  // A deadline shorter than a round cannot be met; too few peers never confirm.
  EXPECT_EQ(deadline_miss(qs, {.deadline = Ticks(9)}), 1.0);
  EXPECT_EQ(predicted_deadline_miss(std::vector<double>(8, 0.1), PerfectLink{}), 1.0);
  EXPECT_EQ(predicted_deadline_miss(std::vector<double>(9, 0.1), PerfectLink{}), 0.0);
}

TEST(DeadlinePrediction, GrowsWithDistance) {
  double previous = 0.0;
  for (double d = 0.5; d < 6.0; d += 0.25) {
    std::vector<double> distances = {0.3, 0.6, 1.0, 1.2, 1.5, 2.0, 2.2, 2.8, d};
    const double miss = predicted_deadline_miss(distances, PaperLinkModel::with_k(0.5));
    EXPECT_GT(miss, previous) << d;
    previous = miss;
  }
}

TEST(DeadlinePrediction, IsTheExactChainUpToBacklog) {
  // Each node's own wait: the exact chain's position miss probability at the deadline is at least
  // the closed form and exceeds it only when a position message finds its predecessor still
  // queued, which needs the predecessor to have taken more than 9 transmissions: P(T > 9).
  for (const double k : {0.25, 0.5}) {
    NetworkModel model;
    model.pdr = DeliveryMatrix::from_positions(line(10, 0.3), PaperLinkModel::with_k(k));
    model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(100)}, BufferTraffic{.saturated = false, .period = Ticks(100)}};
    const NetworkAnalysis exact = analyse_network(model);
    for (std::size_t j = 0; j < 10; ++j) {
      const NodeModel node = model.node(j);
      const std::vector<double> q = node.ack_probabilities();
      const std::int64_t wait = j == 0 ? 10 : static_cast<std::int64_t>(j);
      const double closed = deadline_miss_after_wait(q, {}, wait);
      const double chain = exact.nodes[j].statistics.buffers[0].miss_probability(80);
      const double backlog = AttemptDistribution(q, 9).survival(9);
      EXPECT_GE(chain, closed - 1e-12) << k << " " << j;
      EXPECT_LE(chain, closed + 1.5 * backlog + 1e-12) << k << " " << j << ": backlog " << backlog;
    }
  }
}

TEST(BoundarySearch, FindsTheThreshold) {
  const Boundary b = find_boundary([](double x) { return x * x; }, 0.1, 2.0, 0.25, 1e-6);
  EXPECT_NEAR(b.meets, 0.5, 1e-6);
  EXPECT_LE(b.miss_at_meets, 0.25);
  EXPECT_GT(b.miss_at_misses, 0.25);
  EXPECT_LE(b.misses - b.meets, 1e-6 * b.misses);
  using mcswarm::testing::failure_of;
  EXPECT_EQ(failure_of([] { find_boundary([](double x) { return x; }, 0.5, 1.0, 0.1); }),
            "the miss probability is already 0.5 > 0.1 at 0.5: nothing meets the threshold");
  EXPECT_EQ(failure_of([] { find_boundary([](double x) { return x; }, 0.0, 0.05, 0.1); }),
            "the miss probability is only 0.05 <= 0.1 at 0.05: the threshold is met throughout");
}

TEST(BoundarySearch, TheWidestLineThatMeetsADeadlineHasTheThresholdAsItsMissProbability) {
  // The worst node's position miss probability (80 ticks) as the spacing of a 10-node line grows.
  const auto worst_miss = [](double spacing) {
    NetworkModel model;
    model.pdr = DeliveryMatrix::from_positions(line(10, spacing), PaperLinkModel::with_k(0.5));
    model.traffic = {BufferTraffic{.saturated = false, .period = Ticks(100)}, BufferTraffic{.saturated = false, .period = Ticks(100)}};
    const std::vector<double> miss = analyse_network(model).node_miss_probabilities(0, 80);
    return *std::max_element(miss.begin(), miss.end());
  };
  const double threshold = 1e-3;
  const Boundary b = find_boundary(worst_miss, 0.05, 0.3, threshold, 1e-5);
  EXPECT_LE(b.miss_at_meets, threshold);
  EXPECT_GT(b.miss_at_misses, threshold);
  EXPECT_NEAR(b.miss_at_meets / threshold, 1.0, 1e-3);  // continuous: at the threshold
  EXPECT_GT(b.meets, 0.05);
  EXPECT_LT(b.meets, 0.3);
}

}  // namespace
}  // namespace mcswarm::analysis
