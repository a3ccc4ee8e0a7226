// Tests of radio/gilbert_elliott_link: the PDR in each state against the paper's law, sojourn
// (burst) lengths against their geometric distribution (chi-square), the stationary share of bad
// ticks, one state per pair in both directions, answers that do not depend on how often or in
// which order the channel is asked, and validation messages.
#include "mcswarm/radio/gilbert_elliott_link.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

// Two nodes 2.5 m apart: the good state's PDR is the paper's at k = 1/4,
// 0.95 / (1 + ((2.5 - 0.5) / 4)^2) = 0.95 / 1.25 = 0.76; the bad state's 0.25 * 0.76 = 0.19.
constexpr double kGood = 0.95 / 1.25;
const std::array<Vec2, 2> kTwoNodes{Vec2{0.0, 0.0}, Vec2{2.5, 0.0}};

GilbertElliottLink bursty() {
  return GilbertElliottLink{.good = PaperLinkModel::with_k(0.25), .bad_pdr_factor = 0.25, .mean_good_s = 0.2, .mean_bad_s = 0.05};
}

/// The channel's PDR for pair {0, 1} in ticks 1..ticks.
std::vector<double> pdr_series(const GilbertElliottLink& model, std::uint64_t seed, std::int64_t ticks) {
  const auto channel = LinkModel(model).make_channel({.seed = seed, .node_count = 2, .scene = nullptr});
  std::vector<double> series;
  for (std::int64_t t = 1; t <= ticks; ++t) series.push_back(channel->delivery_probability(Tick(t), NodeId(0), NodeId(1), kTwoNodes));
  return series;
}

TEST(GilbertElliottLink, ThePdrIsThePapersLawInTheGoodStateAndAFractionOfItInTheBad) {
  EXPECT_DOUBLE_EQ(PaperLinkModel::with_k(0.25).delivery_probability(2.5), kGood);
  int good = 0, bad = 0;
  for (double pdr : pdr_series(bursty(), 1, 5000)) {
    if (pdr == kGood) {
      ++good;
    } else {
      EXPECT_EQ(pdr, 0.25 * kGood);
      ++bad;
    }
  }
  EXPECT_GT(good, 0);
  EXPECT_GT(bad, 0);
}

/// Runs of equal state in a series, by state (true = bad), as lengths in ticks; the first and the
/// last run are cut by the window and left out.
std::map<bool, std::vector<std::int64_t>> sojourns(const std::vector<double>& series) {
  std::map<bool, std::vector<std::int64_t>> runs;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= series.size(); ++i) {
    if (i < series.size() && series[i] == series[start]) continue;
    if (start > 0 && i < series.size()) runs[series[start] != kGood].push_back(static_cast<std::int64_t>(i - start));
    start = i;
  }
  return runs;
}

/// Pearson's chi-square of observed lengths against Geometric(q) on 1, 2, ...: bins 1..bins-1 and
/// a tail bin for >= bins.
double chi_square_geometric(const std::vector<std::int64_t>& lengths, double q, int bins) {
  std::vector<double> observed(static_cast<std::size_t>(bins), 0.0);
  for (std::int64_t l : lengths) observed[static_cast<std::size_t>(std::min<std::int64_t>(l, bins) - 1)] += 1.0;
  double chi = 0.0;
  const auto n = static_cast<double>(lengths.size());
  for (int k = 1; k <= bins; ++k) {
    // P(L = k) = (1 - q)^(k - 1) q; the tail P(L >= bins) = (1 - q)^(bins - 1).
    const double p = k < bins ? std::pow(1.0 - q, k - 1) * q : std::pow(1.0 - q, bins - 1);
    const double expected = n * p;
    chi += (observed[static_cast<std::size_t>(k - 1)] - expected) * (observed[static_cast<std::size_t>(k - 1)] - expected) / expected;
  }
  return chi;
}

TEST(GilbertElliottLink, StatisticsBurstLengthsFollowTheirGeometricDistribution) {
  // Mean burst 0.05 s = 5 ticks (q = 0.2), mean good time 0.2 s = 20 ticks (q = 0.05). Over 400000
  // ticks about 16000 of each. Bins: bursts 1..15 and >= 16 (expected >= 16000 * 0.8^15 = 563);
  // good sojourns 1..40 and >= 41 (expected >= 16000 * 0.95^40 = 2056). Chi-square critical values
  // at alpha = 0.001: 37.70 for 15 degrees of freedom, 73.40 for 40.
  const auto runs = sojourns(pdr_series(bursty(), 7, 400000));
  const std::vector<std::int64_t>& bursts = runs.at(true);
  const std::vector<std::int64_t>& good = runs.at(false);
  ASSERT_GT(bursts.size(), 14000u);
  ASSERT_GT(good.size(), 14000u);
  EXPECT_LT(chi_square_geometric(bursts, 0.2, 16), 37.70);
  EXPECT_LT(chi_square_geometric(good, 0.05, 41), 73.40);
  // Means: 1 / q, with standard error sqrt(1 - q) / q / sqrt(n); allow 4 of them.
  const auto mean = [](const std::vector<std::int64_t>& v) {
    double sum = 0;
    for (std::int64_t l : v) sum += static_cast<double>(l);
    return sum / static_cast<double>(v.size());
  };
  EXPECT_NEAR(mean(bursts), 5.0, 4 * std::sqrt(0.8) / 0.2 / std::sqrt(static_cast<double>(bursts.size())));
  EXPECT_NEAR(mean(good), 20.0, 4 * std::sqrt(0.95) / 0.05 / std::sqrt(static_cast<double>(good.size())));
  // A test that can fail: the same bursts are far from a geometric law of mean 4 ticks.
  EXPECT_GT(chi_square_geometric(bursts, 0.25, 16), 200.0);
}

TEST(GilbertElliottLink, StatisticsTheShareOfBadTicksIsStationaryFromTheStart) {
  // P(bad) = 0.05 / (0.2 + 0.05) = 0.2, at tick 1 as at any later tick: over 20000 pairs (seeds),
  // the share of pairs in the bad state at ticks 1 and 3000 is 0.2 within 4 standard errors
  // (sqrt(0.16 / 20000) = 0.0028).
  const GilbertElliottLink model = bursty();
  EXPECT_DOUBLE_EQ(model.bad_fraction(), 0.2);
  for (std::int64_t t : {1, 3000}) {
    int bad = 0;
    constexpr int kSeeds = 20000;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      const auto channel = LinkModel(model).make_channel({.seed = static_cast<std::uint64_t>(seed), .node_count = 2, .scene = nullptr});
      bad += channel->delivery_probability(Tick(t), NodeId(0), NodeId(1), kTwoNodes) != kGood ? 1 : 0;
    }
    EXPECT_NEAR(bad / static_cast<double>(kSeeds), 0.2, 4 * 0.0028) << t;
  }
}

TEST(GilbertElliottLink, OneStatePerPairBothWaysAndIndependentOfHowItIsAsked) {
  // Four nodes: pairs are independent, each the same in both directions; asking every tick, every
  // 37th tick, or backwards gives the same answers.
  const GilbertElliottLink model = bursty();
  const std::array<Vec2, 4> positions{Vec2{0, 0}, Vec2{1, 0}, Vec2{0, 1.5}, Vec2{2, 2}};
  const LinkEnvironment environment{.seed = 3, .node_count = 4, .scene = nullptr};
  const auto every_tick = LinkModel(model).make_channel(environment);
  std::vector<std::array<double, 4>> rows;
  for (std::int64_t t = 1; t <= 2000; ++t) {
    std::array<double, 4> row{};
    every_tick->delivery_probabilities(Tick(t), NodeId(2), positions, row);
    rows.push_back(row);
    EXPECT_EQ(every_tick->delivery_probability(Tick(t), NodeId(1), NodeId(2), positions), row[1]) << t;
  }
  const auto sparse = LinkModel(model).make_channel(environment);
  for (std::int64_t t = 1; t <= 2000; t += 37) {
    EXPECT_EQ(sparse->delivery_probability(Tick(t), NodeId(2), NodeId(0), positions), rows[static_cast<std::size_t>(t - 1)][0]) << t;
  }
  const auto backwards = LinkModel(model).make_channel(environment);
  for (std::int64_t t = 2000; t >= 1; t -= 13) {
    EXPECT_EQ(backwards->delivery_probability(Tick(t), NodeId(3), NodeId(2), positions), rows[static_cast<std::size_t>(t - 1)][3]) << t;
  }
  // Pairs {2, 0} and {2, 1} do not burst together (they would if the state were per node).
  int differ = 0;
  for (const auto& row : rows) {
    const bool bad0 = row[0] != PaperLinkModel::with_k(0.25).delivery_probability(1.5);
    const bool bad1 = row[1] != PaperLinkModel::with_k(0.25).delivery_probability(std::sqrt(1.0 + 2.25));
    differ += bad0 != bad1 ? 1 : 0;
  }
  EXPECT_GT(differ, 200);
}

TEST(GilbertElliottLink, AMeanOfOneTickSwitchesEveryTick) {
  const GilbertElliottLink flicker{.good = PaperLinkModel::with_k(0.25), .bad_pdr_factor = 0.0, .mean_good_s = 0.01, .mean_bad_s = 0.01};
  const std::vector<double> series = pdr_series(flicker, 2, 100);
  for (std::size_t i = 1; i < series.size(); ++i) EXPECT_NE(series[i] == 0.0, series[i - 1] == 0.0) << i;
}

TEST(GilbertElliottLink, ValidateNamesTheKey) {
  const auto error = [](const GilbertElliottLink& model) {
    try {
      LinkModel(model).validate("radio.link");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(GilbertElliottLink{}), "no error");
  EXPECT_THAT(error(GilbertElliottLink{.bad_pdr_factor = 1.5}), HasSubstr("radio.link.bad_pdr_factor must be in [0, 1]"));
  EXPECT_THAT(error(GilbertElliottLink{.mean_good_s = 0.001}), HasSubstr("radio.link.mean_good_s must be"));
  EXPECT_THAT(error(GilbertElliottLink{.mean_bad_s = -1}), HasSubstr("radio.link.mean_bad_s must be"));
  EXPECT_THAT(error(GilbertElliottLink{.good = {.pdr_max = 2}}), HasSubstr("radio.link.pdr_max"));
  EXPECT_EQ(LinkModel(GilbertElliottLink{}).name(), "gilbert-elliott");
}

}  // namespace
}  // namespace mcswarm
