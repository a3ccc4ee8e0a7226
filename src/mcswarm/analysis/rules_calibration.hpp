// What a simulator that follows exactly the analysed rules would show in a given comparison
// design: the sampling distribution of the comparison's figures, from runs of the Monte Carlo of
// the rules (monte_carlo.hpp, simulate_node_run) with the design of the radio experiment's runs.
//
// Why it is needed (docs/analysis.md, section 8): the KS tolerance 1.9495 / sqrt(n) holds for n
// independent messages, and the standard error over a few runs is itself uncertain. At a node
// close to overload (load 0.98 transmissions per round) a coverage message waits behind the
// backlog left by the ones before it, so latencies are correlated over thousands of messages;
// the effective sample of a 1140-s run is under a tenth of its count, and a run that starts from
// the empty node has not reached the steady state after a 60-s warm-up. Neither is an error of
// the analysis or of the simulator, but both make a correct simulator exceed the independent-
// message tolerance. The calibration measures the design's own spread instead: every replicate
// is R runs of every node from the empty node at tick 0 (the radio experiment's start), kept
// from the same first tick to the same last tick, compared with the analysis by the same
// function (simulation_comparison.hpp) as the simulated runs.
//
// What it does not capture: the nodes of one replicate are simulated independently, while in the
// radio experiment they share link draws (node i's ack of node j's frame and node j's reception
// of i's payload use the same draw). Each node's law is the same either way (node_model.hpp);
// only the spread of figures pooled over nodes can differ, and the docs quantify it.
//
// Replicate m, run r, node j draws from stream (m R + r) N + j of
// RandomStream(seed, StreamKind::kAnalysisMonteCarlo, .): deterministic, and independent of how
// the replicates are shared among threads (they are not: one thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/analysis/simulation_comparison.hpp"

namespace mcswarm::analysis {

struct CalibrationDesign {
  std::int64_t end_tick = 120000;   ///< each run covers ticks 1 .. end_tick
  std::int64_t first_tick = 6001;   ///< messages queued in [first_tick, last_tick] are compared,
  std::int64_t last_tick = 119910;  ///< HI time from first_tick to end_tick (as Observation)
  std::size_t runs = 5;             ///< runs pooled per replicate
  std::size_t replicates = 1000;
  std::uint64_t seed = 1;
};

/// The replicates' values of one figure, sorted, and what is read off them.
struct NullDistribution {
  std::vector<double> values;  ///< sorted, one per replicate
  [[nodiscard]] double mean() const;
  [[nodiscard]] double standard_deviation() const;
  /// The q-quantile (0 <= q <= 1): the value of order ceil(q M) among the M replicates.
  [[nodiscard]] double quantile(double q) const;
  /// The fraction of replicates at least `x` (a one-sided p-value for a statistic like KS).
  [[nodiscard]] double fraction_at_least(double x) const;
};

struct Calibration {
  CalibrationDesign design;
  std::vector<NullDistribution> ks;    ///< per buffer: the pooled KS distance against the analysis
  std::vector<NullDistribution> miss;  ///< per buffer: the mean over runs of the observed miss ratio
  NullDistribution hi_fraction;        ///< the mean over runs of the network's HI fraction
};

/// The median of the Kolmogorov distribution, the limit law of sqrt(n) KS for n independent samples.
inline constexpr double kKolmogorovMedian = 0.8276;

/// How many independent messages would give the replicates' median KS distance:
/// (kKolmogorovMedian / median)^2, a measure of how much the design's correlation and warm-up
/// shrink its sample. Infinite when the median is 0 (more than half the replicates agree exactly
/// with the analysis). Only a measure: the replicates' KS distances are not a scaled Kolmogorov
/// law (their tail is heavier: tests/analysis/rules_calibration_test.cpp), so tolerances are
/// read off the replicates' quantiles instead.
double effective_messages(const NullDistribution& ks);

/// The KS tolerance of a calibrated comparison: the replicates' 99.9% quantile (with fewer than
/// 1000 replicates, their largest value, i.e. a level of about 1 - 1 / (M + 1)).
double calibrated_ks_tolerance(const NullDistribution& ks);

/// Runs the replicates. `deadlines` as for compare().
Calibration calibrate_comparison(const NetworkModel& model, const NetworkAnalysis& analysis, const CalibrationDesign& design,
                                 const std::vector<std::int64_t>& deadlines);

/// One run of the whole network under the analysed rules, as an Observation of that design
/// (every node independently; node j draws from stream stream_base + j), written into `run`
/// (whose vectors' capacity is reused).
void simulate_rules_run(const NetworkModel& model, const CalibrationDesign& design, std::uint64_t stream_base, Observation& run);

}  // namespace mcswarm::analysis
