// The timing analysis (src/mcswarm/analysis) against the simulated protocol: the radio
// experiment runs the real MAC on the slot medium, and at three points of the validation grid of
// docs/analysis.md the analysis must agree with it within sampling error.
//
// Tolerances (fixed seeds, so the test is deterministic; the derivations say how often a correct
// analysis would fail them for a random seed):
//  * latency CDFs, messages of 8 runs pooled: KS distance <= 2 x 1.9495 / sqrt(n). 1.9495 / sqrt(n)
//    is the 99.9% Dvoretzky-Kiefer-Wolfowitz bound for n independent messages; messages are not
//    independent (a message queued behind a slow one is slow too, and a node's messages share its
//    HI periods), and the factor 2 allows for an effective sample of n / 4. The whole validation
//    grid (tools/analysis_validation.py, docs/analysis.md) stays within it;
//  * miss ratio and HI fraction: the 8 runs are independent, so their mean has a standard error
//    s / sqrt(8), and the analysis must be within t(7, 0.9995) = 5.41 standard errors (two-sided
//    0.1% for a Student t with 7 degrees of freedom). A run with no miss at all gives no spread,
//    so the standard error is at least the binomial sqrt(p (1 - p) / n) of the predicted p.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/analysis/simulation_comparison.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"
#include "mcswarm/experiment/radio_observation.hpp"

namespace mcswarm {
namespace {

using namespace mcswarm::analysis;

constexpr int kRuns = 8;
constexpr double kStudent = 5.41;  // t(7) two-sided 0.1%

struct Point {
  const char* name;
  bool grid;
  double k;
  double spacing;
};

struct Spread {
  double mean = 0.0;
  double se = 0.0;
};

Spread spread_of(const std::vector<double>& x) {
  double sum = 0.0, squares = 0.0;
  for (const double v : x) sum += v;
  const double mean = sum / static_cast<double>(x.size());
  for (const double v : x) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()))};
}

void check(const Point& point) {
  SCOPED_TRACE(point.name);
  RadioExperimentConfig config;
  config.positions = point.grid ? grid_layout(10, point.spacing) : line_layout(10, point.spacing);
  config.link = PaperLinkModel::with_k(point.k);
  config.duration = seconds_to_ticks(600);
  const auto& mac = std::get<MixedCriticalitySettings>(config.mac);

  NetworkModel model{.pdr = DeliveryMatrix::from_positions(config.positions, config.link), .mac = mac, .traffic = {}};
  for (const Ticks period : config.periods) model.traffic.push_back({.saturated = false, .period = period});
  const NetworkAnalysis analysis = analyse_network(model);
  ASSERT_TRUE(analysis.exact);

  const std::vector<std::int64_t> deadlines = {80, 1 << 30};
  Observation pooled;
  std::vector<double> hi, miss;
  std::size_t offered = 0;
  for (int run = 0; run < kRuns; ++run) {
    config.seed = 100 + static_cast<std::uint64_t>(run);
    Observation one = observe_radio_experiment(config, seconds_to_ticks(60), Ticks(90));
    const Comparison c = compare(analysis, one, deadlines);
    hi.push_back(c.observed_hi_fraction);
    miss.push_back(c.buffers[0].observed_miss);
    offered += c.buffers[0].offered;
    // Pool the messages: each run's window is the same, so the queue ticks may repeat.
    pooled.first_tick = one.first_tick;
    pooled.last_tick = one.last_tick;
    pooled.messages.insert(pooled.messages.end(), one.messages.begin(), one.messages.end());
    pooled.hi_fraction = one.hi_fraction;
    pooled.refused = one.refused;
  }
  const Comparison all = compare(analysis, pooled, deadlines);
  for (std::size_t b = 0; b < 2; ++b) {
    const BufferComparison& x = all.buffers[b];
    EXPECT_GT(x.compared, 20000u) << b;
    EXPECT_LE(x.ks_distance, 2.0 * x.ks_tolerance) << "buffer " << b << ": KS " << x.ks_distance << " with " << x.compared << " messages";
  }
  const double p = analysis.buffers[0].miss_probability(80);
  const Spread m = spread_of(miss);
  const double miss_se = std::max(m.se, std::sqrt(p * (1.0 - p) / static_cast<double>(offered)));
  EXPECT_LE(std::abs(p - m.mean), kStudent * miss_se) << "position miss: analysis " << p << ", simulation " << m.mean << " +- " << miss_se;
  const Spread h = spread_of(hi);
  EXPECT_LE(std::abs(analysis.hi_fraction - h.mean), kStudent * h.se + 1e-6)
      << "HI fraction: analysis " << analysis.hi_fraction << ", simulation " << h.mean << " +- " << h.se;
}

TEST(AnalysisVsSimulation, LineAtAQuarterAndFortyCentimetres) { check({"line k=1/4 0.4 m", false, 0.25, 0.4}); }

TEST(AnalysisVsSimulation, GridAtAHalfAndHalfAMetre) { check({"grid k=1/2 0.5 m", true, 0.5, 0.5}); }

TEST(AnalysisVsSimulation, LineWithOverloadedEndsAtAnEighthAndOneMetre) { check({"line k=1/8 1 m", false, 0.125, 1.0}); }

}  // namespace
}  // namespace mcswarm
