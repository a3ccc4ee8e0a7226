// Tests of radio/log_distance_link and radio/shadowing: the O-QPSK curve against values computed
// independently (Python's math module on the Annex E formula) and its limits; the log-distance
// PDR against hand-worked path-loss arithmetic; shadowing's mean, variance and correlation in
// space and time within sampling error; obstacle attenuation lowering the SNR by exactly the
// configured loss per wall and obstacle; validation messages.
#include "mcswarm/radio/log_distance_link.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/radio_math.hpp"
#include "mcswarm/radio/shadowing.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

// --- the O-QPSK curve -----------------------------------------------------------------------

TEST(OqpskCurve, AgreesWithIndependentlyComputedValues) {
  // From Python: ber(s) = 8/15 * 1/16 * sum((-1)**k * comb(16, k) * exp(20 * s * (1/k - 1)) for k in 2..16).
  EXPECT_NEAR(oqpsk_bit_error_rate(1.0), 0.00016152668792294804, 1e-17);     // 0 dB
  EXPECT_NEAR(oqpsk_packet_delivery(0.0, 32), 0.9594892454421267, 1e-14);   // (1 - BER)^256
  EXPECT_NEAR(oqpsk_packet_delivery(-1.53397902904353, 32), 0.5, 1e-9);     // the 50% point of 32 bytes
  EXPECT_NEAR(oqpsk_packet_delivery(0.5900667497087674, 32), 0.99, 1e-9);   // the 99% point
  EXPECT_NEAR(oqpsk_packet_delivery(0.4034989080713258, 20), 0.99, 1e-9);   // 20 bytes: the CC2420's sensitivity test
}

TEST(OqpskCurve, LimitsAtLowAndHighSnr) {
  // As s -> 0 every exponential -> 1 and sum_{k=2..16} (-1)^k C(16, k) = 0 - 1 + 16 = 15, so the
  // BER -> 8/15 * 1/16 * 15 = 1/2.
  EXPECT_NEAR(oqpsk_bit_error_rate(1e-9), 0.5, 1e-7);
  // At high SNR the k = 2 term dominates: 8/15 * 1/16 * 120 exp(-10 s) = 4 exp(-10 s); at s = 3 the
  // next term is 560 / 120 * exp(-40 + 30) = 2e-4 of it.
  EXPECT_NEAR(oqpsk_bit_error_rate(3.0) / (4.0 * std::exp(-30.0)), 1.0, 3e-4);
  EXPECT_EQ(oqpsk_packet_delivery(10.0, 127), 1.0);  // BER ~ 4 e^-100: (1 - BER) rounds to 1
  // More bytes, more chances of an error: the PDR falls with the packet length at any SNR.
  for (double snr = -4.0; snr <= 2.0; snr += 0.25) {
    EXPECT_LT(oqpsk_packet_delivery(snr, 64), oqpsk_packet_delivery(snr, 16)) << snr;
  }
}

TEST(OqpskCurve, FromTheCertainSnrUpTheFormulaGivesExactlyOne) {
  // oqpsk_packet_delivery answers 1 there without evaluating the formula; the formula agrees.
  for (double snr = kOqpskCertainSnrDb; snr <= 40.0; snr += 0.001) {
    // The formula as the code evaluates it: e^(8 L ln(1 - BER)) with 10^(SNR/10) = e^(SNR ln(10) / 10).
    const double ber = oqpsk_bit_error_rate(radio_math::det_exp(snr * (std::log(10.0) / 10.0)));
    ASSERT_EQ(radio_math::det_exp(8.0 * 127 * radio_math::det_log(1.0 - ber)), 1.0) << snr;
    ASSERT_EQ(oqpsk_packet_delivery(snr, 127), 1.0) << snr;
  }
  EXPECT_LT(oqpsk_packet_delivery(kOqpskCertainSnrDb - 2.0, 127), 1.0);
}

TEST(OqpskCurve, LawPdrRisesWithSnrAndStaysInTheUnitInterval) {
  double previous = 0.0;
  for (double snr = -20.0; snr <= 15.0; snr += 0.01) {
    const double pdr = oqpsk_packet_delivery(snr, 32);
    EXPECT_GE(pdr, previous) << snr;
    EXPECT_GE(pdr, 0.0);
    EXPECT_LE(pdr, 1.0);
    previous = pdr;
  }
}

// --- log-distance path loss -----------------------------------------------------------------

/// The PDR from node 0 to node 1 at `metres` along x, tick 1, for a channel of `model`.
double pdr_at(const LinkModel& model, double metres, const StaticScene* scene = nullptr) {
  const std::array<Vec2, 2> positions{Vec2{0.0, 0.0}, Vec2{metres, 0.0}};
  std::array<double, 2> pdr{};
  model.make_channel({.seed = 1, .node_count = 2, .scene = scene})->delivery_probabilities(Tick(1), NodeId(0), positions, pdr);
  return pdr[1];
}

TEST(LogDistanceLink, PdrIsTheCurveAtTheHandWorkedSnr) {
  // Defaults without shadowing: SNR = -25 dBm - PL(d) - (-95 dBm), PL(d) = 40.05 + 40 log10(d).
  //   d = 6 m: PL = 40.05 + 40 * 0.778151 = 71.1761 dB, SNR = -1.17605 dB, PDR 0.67327 (Python);
  //   d = 4 m: PL = 40.05 + 24.0824 = 64.1324 dB, SNR = 5.8676 dB, PDR 1 - 2.8e-14;
  //   d = 0.5 m: closer than d_ref = 1 m, so PL = PL(1 m) = 40.05 dB, SNR = 29.95 dB, PDR 1.
  LogDistanceLink model;
  model.shadowing_sigma_db = 0.0;
  EXPECT_NEAR(model.path_loss_db(6.0), 40.05 + 40.0 * 0.77815125038364363, 1e-12);
  EXPECT_NEAR(model.snr_db(6.0, 0.0, 0.0), -1.1760500153457372, 1e-12);
  EXPECT_NEAR(pdr_at(model, 6.0), 0.6732659456485285, 1e-12);
  EXPECT_EQ(pdr_at(model, 6.0), oqpsk_packet_delivery(-25.0 - (40.05 + 40.0 * std::log10(6.0)) + 95.0, 32));
  EXPECT_NEAR(pdr_at(model, 4.0), 0.9999999999999716, 1e-15);
  EXPECT_EQ(model.path_loss_db(0.5), 40.05);
  EXPECT_EQ(pdr_at(model, 0.5), 1.0);
  // n = 2, PL(1 m) = 40 dB, 0 dBm, noise -100 dBm, 20 bytes at 100 m: PL = 40 + 20 * 2 = 80 dB,
  // SNR = 0 - 80 + 100 = 20 dB: PDR 1. At 1000 m: PL = 100 dB, SNR 0 dB: (1 - 0.000161527)^160.
  const LogDistanceLink free_space{.tx_power_dbm = 0.0, .reference_loss_db = 40.0, .exponent = 2.0,
                                   .noise_floor_dbm = -100.0, .packet_bytes = 20, .shadowing_sigma_db = 0.0};
  EXPECT_EQ(pdr_at(free_space, 100.0), 1.0);
  EXPECT_NEAR(pdr_at(free_space, 1000.0), std::pow(1.0 - 0.00016152668792294804, 160.0), 1e-12);
}

TEST(LogDistanceLink, PdrFallsWithDistanceWithoutShadowingAndIsTheSameBothWays) {
  LogDistanceLink model;
  model.shadowing_sigma_db = 0.0;
  double previous = 1.0;
  for (double d = 0.0; d <= 10.0; d += 0.01) {
    const double pdr = pdr_at(model, d);
    EXPECT_LE(pdr, previous) << d;
    previous = pdr;
  }
  // With shadowing the pair's value is the same in both directions.
  const auto channel = LinkModel(LogDistanceLink{}).make_channel({.seed = 3, .node_count = 3, .scene = nullptr});
  const std::array<Vec2, 3> positions{Vec2{0.1, 0.2}, Vec2{4.3, -1.0}, Vec2{-2.0, 2.5}};
  for (std::int64_t t : {1, 77, 5000}) {
    for (std::uint16_t a = 0; a < 3; ++a) {
      for (std::uint16_t b = 0; b < 3; ++b) {
        if (a == b) continue;
        EXPECT_EQ(channel->delivery_probability(Tick(t), NodeId(a), NodeId(b), positions),
                  channel->delivery_probability(Tick(t), NodeId(b), NodeId(a), positions));
      }
    }
  }
}

TEST(LogDistanceLink, ShadowingShiftsTheSnrByTheFieldsValue) {
  // PDR = curve(SNR(d) - S) with S the pair's field value: pair {0, 1} of 2 nodes is 0 * 2 + 1.
  const LogDistanceLink model;  // sigma 4 dB, D = 1 m, T = 5 s
  const ShadowingField field(9, 4.0, 1.0, 5.0);
  const std::array<Vec2, 2> positions{Vec2{-1.0, 0.5}, Vec2{4.0, 1.5}};
  const auto channel = LinkModel(model).make_channel({.seed = 9, .node_count = 2, .scene = nullptr});
  const double d = std::sqrt(25.0 + 1.0);
  for (std::int64_t t : {1, 250, 777, 12345}) {
    const double s = field.at(1, Vec2{1.5, 1.0}, Tick(t));
    EXPECT_EQ(channel->delivery_probability(Tick(t), NodeId(0), NodeId(1), positions),
              oqpsk_packet_delivery(model.snr_db(d, s, 0.0), 32))
        << t;
  }
}

// --- shadowing statistics --------------------------------------------------------------------

struct Moments {
  double mean_a = 0, mean_b = 0, variance_a = 0, variance_b = 0, correlation = 0;
};

/// Sample moments of S at two points (midpoint, tick) over `pairs` independent pairs.
Moments moments(const ShadowingField& field, Vec2 ma, Tick ta, Vec2 mb, Tick tb, std::size_t pairs) {
  std::vector<double> a(pairs), b(pairs);
  for (std::size_t p = 0; p < pairs; ++p) {
    a[p] = field.at(p, ma, ta);
    b[p] = field.at(p, mb, tb);
  }
  Moments m;
  for (std::size_t p = 0; p < pairs; ++p) {
    m.mean_a += a[p] / static_cast<double>(pairs);
    m.mean_b += b[p] / static_cast<double>(pairs);
  }
  double cov = 0;
  for (std::size_t p = 0; p < pairs; ++p) {
    m.variance_a += (a[p] - m.mean_a) * (a[p] - m.mean_a) / static_cast<double>(pairs - 1);
    m.variance_b += (b[p] - m.mean_b) * (b[p] - m.mean_b) / static_cast<double>(pairs - 1);
    cov += (a[p] - m.mean_a) * (b[p] - m.mean_b) / static_cast<double>(pairs - 1);
  }
  m.correlation = cov / std::sqrt(m.variance_a * m.variance_b);
  return m;
}

constexpr std::size_t kPairs = 40000;
constexpr double kSigma = 4.0;
// Sampling errors for n = 40000 standard-ish samples: mean sigma / sqrt(n) = 0.02 dB; variance
// sigma^2 sqrt(2 / n) = 0.113 dB^2; correlation (1 - rho^2) / sqrt(n) <= 0.005. Allow 4 of each.
constexpr double kMeanTolerance = 4 * kSigma / 200.0;
constexpr double kVarianceTolerance = 4 * kSigma * kSigma * 0.00707;
double correlation_tolerance(double rho) { return 4 * (1 - rho * rho) / 200.0 + 1e-3; }

TEST(ShadowingField, StatisticsMeanZeroAndVarianceSigmaSquaredOnAndBetweenKnots) {
  const ShadowingField field(21, kSigma, 1.0, 5.0);  // T = 500 ticks
  // On a knot in every dimension, in the middle of a cell in every dimension, and somewhere odd.
  for (const auto& [m, t] : std::vector<std::pair<Vec2, Tick>>{{{0.0, 0.0}, Tick(500)},
                                                              {{0.5, -1.5}, Tick(750)},
                                                              {{2.37, 1.81}, Tick(1234)}}) {
    const Moments s = moments(field, m, t, m, t, kPairs);
    EXPECT_NEAR(s.mean_a, 0.0, kMeanTolerance) << m.x << "," << m.y << " t " << t.count();
    EXPECT_NEAR(s.variance_a, kSigma * kSigma, kVarianceTolerance) << m.x << "," << m.y << " t " << t.count();
  }
}

TEST(ShadowingField, StatisticsCorrelationInTimeFollowsTheStatedModel) {
  const ShadowingField field(22, kSigma, 1.0, 5.0);  // T = 500 ticks
  const Vec2 m{0.3, 0.6};
  // Same cell: rho = cos(pi (f' - f) / 2). From a knot to half a step: 1/sqrt(2); a quarter: cos(pi/8).
  for (const auto& [from, to, rho] : std::vector<std::tuple<std::int64_t, std::int64_t, double>>{
           {500, 750, std::cos(std::numbers::pi / 4)}, {500, 625, std::cos(std::numbers::pi / 8)}, {600, 900, std::cos(0.3 * std::numbers::pi)}}) {
    const Moments s = moments(field, m, Tick(from), m, Tick(to), kPairs);
    EXPECT_NEAR(s.correlation, rho, correlation_tolerance(rho)) << from << " -> " << to;
  }
  // One step apart, both on knots: independent knots. Two steps and more apart: nothing shared.
  EXPECT_NEAR(moments(field, m, Tick(500), m, Tick(1000), kPairs).correlation, 0.0, correlation_tolerance(0));
  EXPECT_NEAR(moments(field, m, Tick(520), m, Tick(1530), kPairs).correlation, 0.0, correlation_tolerance(0));
  // Neighbouring cells share one knot: f = 0.75 and f' = 0.25 of the next cell give sin(3 pi / 8) cos(pi / 8).
  const double shared = std::sin(3 * std::numbers::pi / 8) * std::cos(std::numbers::pi / 8);
  EXPECT_NEAR(moments(field, m, Tick(875), m, Tick(1125), kPairs).correlation, shared, correlation_tolerance(shared));
}

TEST(ShadowingField, StatisticsCorrelationInSpaceFollowsTheStatedModel) {
  const ShadowingField field(23, kSigma, 0.5, 5.0);  // D = 0.5 m
  const Tick t(1000);  // on a time knot
  // Along x from a spatial knot (x = 1.0 = 2 D): half a step (0.25 m) gives 1/sqrt(2), a whole step
  // (0.5 m) gives 0; along y the same; diagonally half a step in both gives 1/2.
  const double half = std::cos(std::numbers::pi / 4);
  EXPECT_NEAR(moments(field, {1.0, 0.0}, t, {1.25, 0.0}, t, kPairs).correlation, half, correlation_tolerance(half));
  EXPECT_NEAR(moments(field, {1.0, 0.0}, t, {1.5, 0.0}, t, kPairs).correlation, 0.0, correlation_tolerance(0));
  EXPECT_NEAR(moments(field, {1.0, 0.0}, t, {1.0, -0.25}, t, kPairs).correlation, half, correlation_tolerance(half));
  EXPECT_NEAR(moments(field, {1.0, 0.0}, t, {1.25, 0.25}, t, kPairs).correlation, 0.5, correlation_tolerance(0.5));
}

TEST(ShadowingField, DifferentPairsAndSeedsAreIndependent) {
  const ShadowingField field(24, kSigma, 1.0, 5.0);
  const ShadowingField other(25, kSigma, 1.0, 5.0);
  std::vector<double> a(kPairs), b(kPairs), c(kPairs);
  for (std::size_t p = 0; p < kPairs; ++p) {
    a[p] = field.at(2 * p, {0.4, 0.4}, Tick(300));
    b[p] = field.at(2 * p + 1, {0.4, 0.4}, Tick(300));
    c[p] = other.at(2 * p, {0.4, 0.4}, Tick(300));
  }
  const auto correlation = [](const std::vector<double>& x, const std::vector<double>& y) {
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      sxy += x[i] * y[i];
      sxx += x[i] * x[i];
      syy += y[i] * y[i];
    }
    return sxy / std::sqrt(sxx * syy);
  };
  EXPECT_NEAR(correlation(a, b), 0.0, correlation_tolerance(0));
  EXPECT_NEAR(correlation(a, c), 0.0, correlation_tolerance(0));
  EXPECT_EQ(ShadowingField(24, 0.0, 1.0, 5.0).at(3, {0.4, 0.4}, Tick(300)), 0.0);  // sigma 0: none
}

TEST(StandardNormalQuantile, MatchesKnownQuantilesAndIsSymmetric) {
  EXPECT_EQ(standard_normal_quantile(0.5), 0.0);
  EXPECT_NEAR(standard_normal_quantile(0.975), 1.959963984540054, 2e-9);
  EXPECT_NEAR(standard_normal_quantile(0.8413447460685429), 1.0, 2e-9);  // Phi(1)
  EXPECT_NEAR(standard_normal_quantile(0.01), -2.3263478740408408, 3e-9);  // the lower tail branch
  EXPECT_NEAR(standard_normal_quantile(1e-12), -7.034483825301131, 1e-8);
  for (double p : {0.001, 0.02, 0.3, 0.45}) EXPECT_NEAR(standard_normal_quantile(p), -standard_normal_quantile(1 - p), 1e-9);
}

// --- obstacle attenuation --------------------------------------------------------------------

/// An arena with the four boundary walls, an interior wall along x = 2 (y in [-1, 1]) and a
/// cylinder of radius 0.2 m at (1, 0).
Arena walled_arena() {
  Arena arena;
  arena.walls = {Box{"wall-east", {3.0, 0.0}, {0.01, 6.0}, 0}, Box{"wall-west", {-3.0, 0.0}, {0.01, 6.0}, 0},
                 Box{"wall-north", {0.0, 3.0}, {6.0, 0.01}, 0}, Box{"wall-south", {0.0, -3.0}, {6.0, 0.01}, 0},
                 Box{"wall-inner", {2.0, 0.0}, {0.02, 2.0}, 0}};
  arena.obstacles = {Cylinder{"cyl", {1.0, 0.0}, 0.2}};
  return arena;
}

/// The PDR from node 0 at `a` to node 1 at `b`, tick 1.
double pdr_between(const LinkModel& model, Vec2 a, Vec2 b, const StaticScene* scene) {
  const std::array<Vec2, 2> positions{a, b};
  return model.make_channel({.seed = 1, .node_count = 2, .scene = scene})->delivery_probability(Tick(1), NodeId(0), NodeId(1), positions);
}

TEST(ObstacleLink, AWallBetweenTwoRobotsLowersTheSnrByExactlyTheWallLoss) {
  // Robots at (-1.4, 0.6) and (2.6, 0.6), 4 m apart across the inner wall (and clear of the
  // cylinder). Without shadowing the SNR is 5.8676 dB (PDR ~ 1); a 6 dB wall takes it to
  // -0.1324 dB: PDR 0.946254 (Python).
  const StaticScene scene(walled_arena());
  const Vec2 a{-1.4, 0.6};
  const Vec2 b{2.6, 0.6};
  ASSERT_EQ(scene.segment_crossings(a, b), (SegmentCrossings{.walls = 1, .obstacles = 0}));
  ObstacleLink model{.wall_loss_db = 6.0, .obstacle_loss_db = 3.0};
  model.propagation.shadowing_sigma_db = 0.0;
  EXPECT_NEAR(model.propagation.snr_db(4.0, 0.0, 0.0), 5.867600346881503, 1e-12);
  EXPECT_EQ(pdr_between(model, a, b, &scene), oqpsk_packet_delivery(model.propagation.snr_db(4.0, 0.0, 6.0), 32));
  EXPECT_NEAR(pdr_between(model, a, b, &scene), 0.9462542641611059, 1e-12);
  // The same link without a scene, or with a wall loss of 0, is the plain log-distance link.
  EXPECT_EQ(pdr_between(model, a, b, nullptr), pdr_between(model.propagation, a, b, nullptr));
  model.wall_loss_db = 0.0;
  EXPECT_EQ(pdr_between(model, a, b, &scene), pdr_between(model.propagation, a, b, nullptr));
  // A 10 dB wall: -4.1324 dB, PDR 1.2383e-5.
  model.wall_loss_db = 10.0;
  EXPECT_NEAR(pdr_between(model, a, b, &scene), 1.2382630824051156e-05, 1e-15);
}

TEST(ObstacleLink, EachWallAndObstacleOnTheLineAddsItsLossWithShadowingToo) {
  const StaticScene scene(walled_arena());
  const ObstacleLink model{.wall_loss_db = 7.0, .obstacle_loss_db = 2.5};  // shadowing on (4 dB)
  const ShadowingField field(5, 4.0, 1.0, 5.0);
  constexpr std::size_t kNodes = 5;
  const auto channel = LinkModel(model).make_channel({.seed = 5, .node_count = kNodes, .scene = &scene});
  // 0 -> 1 along y = 0 meets the cylinder and the inner wall; 0 -> 2 nothing; 2 -> 1 the wall only
  // (it passes the cylinder 0.8 m away); 3 -> 4 along x = 1 the cylinder only.
  const std::array<Vec2, kNodes> positions{Vec2{0.0, 0.0}, Vec2{2.6, 0.0}, Vec2{0.0, 1.5}, Vec2{1.0, -1.5}, Vec2{1.0, 1.5}};
  const auto expected = [&](std::size_t a, std::size_t b, double attenuation, Tick t) {
    const double d = std::sqrt(squared_norm(positions[b] - positions[a]));
    const double s = field.at(a * kNodes + b, (positions[a] + positions[b]) * 0.5, t);
    return oqpsk_packet_delivery(model.propagation.snr_db(d, s, attenuation), 32);
  };
  EXPECT_EQ(scene.segment_crossings(positions[0], positions[1]), (SegmentCrossings{.walls = 1, .obstacles = 1}));
  EXPECT_EQ(scene.segment_crossings(positions[0], positions[2]), SegmentCrossings{});
  EXPECT_EQ(scene.segment_crossings(positions[2], positions[1]), (SegmentCrossings{.walls = 1, .obstacles = 0}));
  EXPECT_EQ(scene.segment_crossings(positions[3], positions[4]), (SegmentCrossings{.walls = 0, .obstacles = 1}));
  for (std::int64_t tick : {1, 401, 9999}) {
    const Tick t(tick);
    EXPECT_EQ(channel->delivery_probability(t, NodeId(0), NodeId(1), positions), expected(0, 1, 9.5, t));
    EXPECT_EQ(channel->delivery_probability(t, NodeId(0), NodeId(2), positions), expected(0, 2, 0.0, t));
    EXPECT_EQ(channel->delivery_probability(t, NodeId(2), NodeId(1), positions), expected(1, 2, 7.0, t));
    EXPECT_EQ(channel->delivery_probability(t, NodeId(4), NodeId(3), positions), expected(3, 4, 2.5, t));
  }
}

// --- validation ------------------------------------------------------------------------------

std::string validation_error(const LinkModel& model) {
  try {
    model.validate("radio.link");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(LogDistanceLink, ValidateNamesTheKey) {
  EXPECT_EQ(validation_error(LogDistanceLink{}), "no error");
  EXPECT_EQ(validation_error(ObstacleLink{}), "no error");
  EXPECT_THAT(validation_error(LogDistanceLink{.reference_distance_m = 0}), HasSubstr("radio.link.reference_distance_m"));
  EXPECT_THAT(validation_error(LogDistanceLink{.exponent = -1}), HasSubstr("radio.link.exponent"));
  EXPECT_THAT(validation_error(LogDistanceLink{.tx_power_dbm = std::nan("")}), HasSubstr("radio.link.tx_power_dbm"));
  EXPECT_THAT(validation_error(LogDistanceLink{.packet_bytes = 128}), HasSubstr("radio.link.packet_bytes must be 1..127"));
  EXPECT_THAT(validation_error(LogDistanceLink{.shadowing_sigma_db = -1}), HasSubstr("radio.link.shadowing_sigma_db"));
  EXPECT_THAT(validation_error(LogDistanceLink{.correlation_time_s = 0}), HasSubstr("radio.link.correlation_time_s"));
  EXPECT_THAT(validation_error(ObstacleLink{.wall_loss_db = -3}), HasSubstr("radio.link.wall_loss_db"));
  EXPECT_THAT(validation_error(ObstacleLink{.obstacle_loss_db = INFINITY}), HasSubstr("radio.link.obstacle_loss_db"));
  EXPECT_THAT(validation_error(ObstacleLink{.propagation = {.noise_floor_dbm = INFINITY}}), HasSubstr("radio.link.noise_floor_dbm"));
  EXPECT_EQ(LinkModel(LogDistanceLink{}).name(), "log-distance");
  EXPECT_EQ(LinkModel(ObstacleLink{}).name(), "obstacle");
}

}  // namespace
}  // namespace mcswarm
