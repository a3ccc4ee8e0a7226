// Tests of analysis/attempt_distribution: the closed forms checked by hand (one pair of nodes,
// perfect links, every link at one p: the (p^2)^9 single-attempt confirmation and the geometric
// attempt counts), K-of-M cases against brute-force enumeration (counted from either side) and
// against a binomial tail at the largest network's peer count, and the moments.
#include "mcswarm/analysis/attempt_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "../test_support.hpp"

namespace mcswarm::analysis {
namespace {

double power(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; ++i) r *= x;
  return r;
}

TEST(AttemptDistribution, OnePairIsGeometric) {
  // Two nodes: one peer, acks need both directions, q = p^2; T ~ Geometric(q).
  const double p = 0.8;
  const double q = p * p;
  const AttemptDistribution t({q}, 1);
  for (int r = 0; r < 30; ++r) EXPECT_NEAR(t.survival(r), power(1.0 - q, r), 1e-15) << r;
  for (int r = 1; r < 30; ++r) EXPECT_NEAR(t.probability(r), power(1.0 - q, r - 1) * q, 1e-15) << r;
  for (int r = 0; r < 30; ++r) EXPECT_NEAR(t.hazard(r), q, 1e-12) << r;
  EXPECT_NEAR(t.mean(), 1.0 / q, 1e-12);
}

TEST(AttemptDistribution, PerfectLinksConfirmInOneTransmission) {
  const AttemptDistribution t(std::vector<double>(9, 1.0), 9);
  EXPECT_EQ(t.probability(1), 1.0);
  EXPECT_EQ(t.survival(1), 0.0);
  EXPECT_EQ(t.hazard(0), 1.0);
  EXPECT_EQ(t.mean(), 1.0);
}

TEST(AttemptDistribution, EveryLinkAtOnePMatchesTheSpecsFigures) {
  // Reference behaviour 3.6: at p = 0.95 one transmission collects all 9 acks with probability
  // (p^2)^9 = 0.397; all acks are in after r rounds with probability (1 - (1 - p^2)^r)^9 =
  // 0.397, 0.918, 0.992, 0.9992 for r = 1..4; about 1.69 transmissions per message.
  const double p = 0.95;
  const double q = p * p;
  const AttemptDistribution t(std::vector<double>(9, q), 9);
  EXPECT_NEAR(t.probability(1), power(q, 9), 1e-15);
  EXPECT_NEAR(t.probability(1), 0.397, 5e-4);
  const double expected[] = {0.397, 0.918, 0.992, 0.9992};
  for (int r = 1; r <= 4; ++r) {
    const double all_in = power(1.0 - power(1.0 - q, r), 9);  // max of 9 geometric attempt counts <= r
    EXPECT_NEAR(1.0 - t.survival(r), all_in, 1e-14) << r;
    EXPECT_NEAR(all_in, expected[r - 1], r == 4 ? 5e-5 : 5e-4) << r;
  }
  EXPECT_NEAR(t.mean(), 1.69, 0.005);
  double mean = 0.0;
  for (int r = 1; r < 200; ++r) mean += r * t.probability(r);
  EXPECT_NEAR(mean, t.mean(), 1e-12);
}

TEST(AttemptDistribution, SomeOfThePeersAgainstEnumeration) {
  // 4 peers with different q, 2 acks needed: P(T > r) by summing over the 16 sets of peers that
  // have acked after r transmissions.
  const std::vector<double> q = {0.9, 0.5, 0.3, 0.05};
  const AttemptDistribution t(q, 2);
  for (int r = 0; r <= 12; ++r) {
    double unconfirmed = 0.0;
    for (unsigned set = 0; set < 16; ++set) {
      double p = 1.0;
      int acked = 0;
      for (int i = 0; i < 4; ++i) {
        const double not_yet = power(1.0 - q[i], r);
        const bool in = ((set >> i) & 1u) != 0;
        p *= in ? 1.0 - not_yet : not_yet;
        acked += in ? 1 : 0;
      }
      if (acked < 2) unconfirmed += p;
    }
    EXPECT_NEAR(t.survival(r), unconfirmed, 1e-15) << r;
    EXPECT_NEAR(unconfirmed_after(q, 2, static_cast<std::uint32_t>(r)), unconfirmed, 1e-15) << r;
  }
  double total = 0.0;
  for (std::uint32_t r = 1; r < t.tabulated(); ++r) total += t.probability(r);
  EXPECT_NEAR(total, 1.0, 1e-14);
}

/// P(T > r) by summing over every set of peers that may have acked after r transmissions.
double unconfirmed_by_enumeration(const std::vector<double>& q, std::uint32_t target_acks, int r) {
  double unconfirmed = 0.0;
  for (unsigned set = 0; set < (1u << q.size()); ++set) {
    double p = 1.0;
    std::uint32_t acked = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double not_yet = power(1.0 - q[i], r);
      const bool in = ((set >> i) & 1u) != 0;
      p *= in ? 1.0 - not_yet : not_yet;
      acked += in ? 1 : 0;
    }
    if (acked < target_acks) unconfirmed += p;
  }
  return unconfirmed;
}

TEST(AttemptDistribution, EitherSideOfTheCountAgreesWithEnumeration) {
  // 14 peers: 4 of them needed counts the acked peers (up to 3), 12 of them the un-acked (up to 2).
  std::vector<double> q;
  for (int i = 0; i < 14; ++i) q.push_back(0.05 + 0.06 * i);
  for (const std::uint32_t target : {1u, 4u, 7u, 8u, 12u, 14u}) {
    const AttemptDistribution t(q, target);
    for (int r = 0; r <= 10; ++r) {
      const double exact = unconfirmed_by_enumeration(q, target, r);
      EXPECT_NEAR(t.survival(r), exact, 1e-14) << target << " " << r;
      EXPECT_NEAR(unconfirmed_after(q, target, static_cast<std::uint32_t>(r)), exact, 1e-14) << target << " " << r;
    }
  }
}

TEST(AttemptDistribution, NineOfTheLargestNetworksPeers) {
  // kMaxPeers peers alike: after r transmissions each has acked with a = 1 - (1 - q)^r, and the
  // message is unconfirmed while fewer than 9 have: a binomial tail, summed here term by term.
  const std::size_t peers = kMaxPeers;
  const double q = 0.002;  // peers far away: few acks per transmission
  const AttemptDistribution t(std::vector<double>(peers, q), 9);
  for (const int r : {1, 2, 5, 10}) {
    const long double a = 1.0L - std::pow(1.0L - q, r);
    long double term = std::pow(1.0L - a, static_cast<long double>(peers));  // j = 0
    long double tail = 0.0L;
    for (int j = 0; j < 9; ++j) {
      tail += term;
      term *= static_cast<long double>(peers - j) / (j + 1) * a / (1.0L - a);
    }
    EXPECT_NEAR(t.survival(r) / static_cast<double>(tail), 1.0, 1e-12) << r;
    EXPECT_EQ(unconfirmed_after(std::vector<double>(peers, q), 9, static_cast<std::uint32_t>(r)), t.survival(r)) << r;
  }
}

TEST(AttemptDistribution, SmallTailsKeepTheirRelativePrecision) {
  // Deep in the tail P(T > r) ~ 9 (1 - q)^r; computed as 1 - (1 - x)^9 it would be lost.
  const double q = 0.9;
  const AttemptDistribution t(std::vector<double>(9, q), 9);
  const double x = power(1.0 - q, 12);  // 1e-12
  const double exact = 9 * x - 36 * x * x;  // 1 - (1 - x)^9 to second order
  EXPECT_NEAR(t.survival(12) / exact, 1.0, 1e-12);
  EXPECT_NEAR(t.hazard(12), 1.0 - (1.0 - q), 1e-9);  // P(T = 13 | T > 12) -> q
}

TEST(AttemptDistribution, TheHazardIsConstantFromWhereItSaysSo) {
  // One pair: geometric, the hazard is q from the first transmission on.
  EXPECT_LE(AttemptDistribution({0.64}, 1).constant_hazard_from(), 1u);
  // Nine peers at different q: the hazard climbs towards the smallest q (the last peer to ack)
  // and settles; the chain holds a head's count there (protocol_chain.cpp).
  const AttemptDistribution t({0.2, 0.3, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99}, 9);
  const std::uint32_t from = t.constant_hazard_from();
  EXPECT_GT(from, 10u);
  const double settled = t.hazard(from);
  for (std::uint32_t r = from; r < from + 200; ++r) EXPECT_NEAR(t.hazard(r), settled, 1e-11 * settled) << r;
  EXPECT_GT(std::abs(t.hazard(from - 1) - settled), 1e-12 * settled);
  EXPECT_NEAR(settled, 0.2, 1e-9);
}

TEST(AttemptDistribution, AMissingPeerMeansNeverConfirmed) {
  const AttemptDistribution t({0.9, 0.0, 0.8}, 3);
  EXPECT_TRUE(t.never_confirmed());
  EXPECT_EQ(t.survival(100), 1.0);
  EXPECT_EQ(t.hazard(5), 0.0);
  EXPECT_TRUE(std::isinf(t.mean()));
  // ... unless fewer acks are needed.
  EXPECT_FALSE(AttemptDistribution({0.9, 0.0, 0.8}, 2).never_confirmed());
}

TEST(AttemptDistribution, BadInputIsAnError) {
  using mcswarm::testing::failure_of;
  EXPECT_EQ(failure_of([] { AttemptDistribution({0.5, 1.5}, 1); }), "ack probability of peer 1 must be in [0, 1], not 1.5");
  EXPECT_EQ(failure_of([] { AttemptDistribution({0.5, 0.5}, 3); }), "target acks must be in 1..2 (the number of peers), not 3");
}

}  // namespace
}  // namespace mcswarm::analysis
