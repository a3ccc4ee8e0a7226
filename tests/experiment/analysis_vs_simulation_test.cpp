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
  std::vector<Observation> runs;
  for (int run = 0; run < kRuns; ++run) {
    config.seed = 100 + static_cast<std::uint64_t>(run);
    runs.push_back(observe_radio_experiment(config, seconds_to_ticks(60), Ticks(90)));
  }
  const RunsComparison all = compare_runs(analysis, runs, deadlines);
  for (std::size_t b = 0; b < 2; ++b) {
    const BufferComparison& x = all.pooled.buffers[b];
    EXPECT_GT(x.compared, 20000u) << b;
    EXPECT_LE(x.ks_distance, 2.0 * x.ks_tolerance) << "buffer " << b << ": KS " << x.ks_distance << " with " << x.compared << " messages";
  }
  const double p = analysis.buffers[0].miss_probability(80);
  const Estimate m = all.observed_miss[0];
  const double offered = static_cast<double>(all.pooled.buffers[0].offered);
  const double miss_se = std::max(m.standard_error, std::sqrt(p * (1.0 - p) / offered));
  EXPECT_LE(std::abs(p - m.mean), kStudent * miss_se) << "position miss: analysis " << p << ", simulation " << m.mean << " +- " << miss_se;
  const Estimate h = all.observed_hi_fraction;
  EXPECT_LE(std::abs(analysis.hi_fraction - h.mean), kStudent * h.standard_error + 1e-6)
      << "HI fraction: analysis " << analysis.hi_fraction << ", simulation " << h.mean << " +- " << h.standard_error;
}

TEST(AnalysisVsSimulation, LineAtAQuarterAndFortyCentimetres) { check({"line k=1/4 0.4 m", false, 0.25, 0.4}); }

TEST(AnalysisVsSimulation, GridAtAHalfAndHalfAMetre) { check({"grid k=1/2 0.5 m", true, 0.5, 0.5}); }

TEST(AnalysisVsSimulation, LineWithOverloadedEndsAtAnEighthAndOneMetre) { check({"line k=1/8 1 m", false, 0.125, 1.0}); }

}  // namespace
}  // namespace mcswarm
