// The timing analysis (src/mcswarm/analysis) against the simulated protocol: the radio
// experiment runs the real MAC on the slot medium, and at four points of the validation grid of
// docs/analysis.md the analysis must agree with it within sampling error.
//
// Sampling error is that of the comparison's own design (8 runs of 600 s from the empty network,
// the first 60 s left out), measured by 100 replicates of the same design with the Monte Carlo
// of the analysed rules (analysis/rules_calibration.hpp): messages of one node are correlated (a
// message queued behind a slow one is slow too, and a node's messages share its HI periods) and
// the runs start away from the steady state, so neither the independent-message KS tolerance
// 1.9495 / sqrt(n) nor a standard error over 8 runs is the right yardstick near overload. The
// fourth point, line k = 1/8 at 1.5 m (nodes with a load of 0.986 transmissions per round), is
// where the grid's coverage KS exceeded the independent-message tolerance 2.5 times.
// Tolerances (fixed seeds, so the test is deterministic):
//  * KS distance of the pooled latency CDFs: at most the largest of the 100 replicates' (a
//    correct simulator exceeds it with probability 1/101);
//  * miss ratio and HI fraction: within 4.5 of the replicates' standard deviations of the
//    replicates' mean (two-sided 7e-6 for a normal law), plus 1e-6 for figures that are 0 in every
//    replicate.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/analysis/rules_calibration.hpp"
#include "mcswarm/analysis/simulation_comparison.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"
#include "mcswarm/experiment/radio_observation.hpp"

namespace mcswarm {
namespace {

using namespace mcswarm::analysis;

constexpr int kRuns = 8;
constexpr std::size_t kReplicates = 100;
constexpr double kSpread = 4.5;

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
  const Calibration rules = calibrate_comparison(model, analysis,
                                                 {.end_tick = config.duration.count(),
                                                  .first_tick = runs.front().first_tick,
                                                  .last_tick = runs.front().last_tick,
                                                  .runs = kRuns,
                                                  .replicates = kReplicates,
                                                  .seed = 1},
                                                 deadlines);
  for (std::size_t b = 0; b < 2; ++b) {
    const BufferComparison& x = all.pooled.buffers[b];
    EXPECT_GT(x.compared, 5000u) << b;
    EXPECT_LE(x.ks_distance, calibrated_ks_tolerance(rules.ks[b]))
        << "buffer " << b << ": KS " << x.ks_distance << " with " << x.compared << " messages";
  }
  const Estimate m = all.observed_miss[0];
  EXPECT_LE(std::abs(m.mean - rules.miss[0].mean()), kSpread * rules.miss[0].standard_deviation() + 1e-6)
      << "position miss: analysis " << analysis.buffers[0].miss_probability(80) << ", rules " << rules.miss[0].mean() << " +- "
      << rules.miss[0].standard_deviation() << ", simulation " << m.mean;
  const Estimate h = all.observed_hi_fraction;
  EXPECT_LE(std::abs(h.mean - rules.hi_fraction.mean()), kSpread * rules.hi_fraction.standard_deviation() + 1e-6)
      << "HI fraction: analysis " << analysis.hi_fraction << ", rules " << rules.hi_fraction.mean() << " +- "
      << rules.hi_fraction.standard_deviation() << ", simulation " << h.mean;
  // The replicates themselves are centred on the analysis's steady state, up to the warm-up's
  // bias, which is small at these points.
  EXPECT_LE(std::abs(rules.hi_fraction.mean() - analysis.hi_fraction), 0.01);
}

TEST(AnalysisVsSimulation, LineAtAQuarterAndFortyCentimetres) { check({"line k=1/4 0.4 m", false, 0.25, 0.4}); }

TEST(AnalysisVsSimulation, GridAtAHalfAndHalfAMetre) { check({"grid k=1/2 0.5 m", true, 0.5, 0.5}); }

TEST(AnalysisVsSimulation, LineWithOverloadedEndsAtAnEighthAndOneMetre) { check({"line k=1/8 1 m", false, 0.125, 1.0}); }

TEST(AnalysisVsSimulation, LineWithNodesCloseToOverloadAtAnEighthAndOneAndAHalfMetres) {
  check({"line k=1/8 1.5 m", false, 0.125, 1.5});
}

}  // namespace
}  // namespace mcswarm
