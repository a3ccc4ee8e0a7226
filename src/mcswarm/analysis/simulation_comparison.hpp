// Comparing the analysis with what a simulation of the protocol observed: the latency
// distributions (Kolmogorov-Smirnov distance), the deadline-miss ratios and the HI fractions.
//
// The observation is a plain list of messages (sender, buffer, queue tick, confirmation tick) and
// the per-node fractions of time in HI over a window, so any simulation can supply it (today
// experiment/radio_experiment, which runs the real MAC on the slot medium).
//
// What is compared, per buffer, over the messages queued in [first_tick, last_tick]:
//  * the distribution of the latency of the confirmed messages of the nodes at which the buffer
//    has a steady state (not backlogged), against the analysis's, by the KS distance
//    sup_l |F_analysis(l) - F_observed(l)|, with the 99.9% DKW tolerance 1.9495 / sqrt(n) for n
//    independent messages (DKW: P(sup |F_n - F| > e) <= 2 exp(-2 n e^2) = 0.001);
//  * the fraction of the offered messages not confirmed within the deadline (last_tick must lie a
//    deadline before the end of the run so that every counted message had its chance);
//  * the HI fraction, per node and on average.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "mcswarm/analysis/network_analysis.hpp"

namespace mcswarm::analysis {

struct ObservedMessage {
  std::size_t sender = 0;
  std::size_t buffer = 0;
  std::int64_t queued = 0;
  std::optional<std::int64_t> confirmed;
};

struct Observation {
  std::vector<ObservedMessage> messages;
  std::int64_t first_tick = 0;        ///< messages queued in [first_tick, last_tick] are compared
  std::int64_t last_tick = 0;
  std::vector<double> hi_fraction;    ///< per node, over the same stretch of time
  std::vector<double> refused;        ///< per buffer: refused / offered over the run (LO in HI)
};

/// sqrt(ln(2 / 0.001) / 2) = 1.94948...: with the DKW inequality, the 99.9% bound on sqrt(n) KS.
inline constexpr double kKsConstant999 = 1.9495;

/// 1.9495 / sqrt(n): the KS distance that n independent samples of the true distribution exceed
/// with probability at most 0.001 (Dvoretzky-Kiefer-Wolfowitz with Massart's constant).
double ks_tolerance(std::size_t samples);

/// sup_l |F_a(l) - F_b(l)| for two distributions on 0, 1, 2, ... given as weights (each
/// normalised by its own total).
double ks_distance(const std::vector<double>& a, const std::vector<double>& b);

struct BufferComparison {
  std::size_t compared = 0;            ///< confirmed messages in the latency comparison
  std::vector<double> predicted;       ///< latency weights of the analysis (steady-state nodes)
  std::vector<double> observed;        ///< latency counts observed (the same nodes)
  double ks_distance = 0.0;
  double ks_tolerance = 0.0;
  std::int64_t deadline = 0;
  std::size_t offered = 0;             ///< messages in the miss comparison (all nodes)
  double predicted_miss = 0.0;
  double observed_miss = 0.0;
};

struct Comparison {
  std::vector<BufferComparison> buffers;
  double predicted_hi_fraction = 0.0;
  double observed_hi_fraction = 0.0;
  std::vector<double> predicted_node_hi;
  std::vector<double> observed_node_hi;
};

/// `deadlines`: per buffer, in ticks.
Comparison compare(const NetworkAnalysis& analysis, const Observation& observation, const std::vector<std::int64_t>& deadlines);

/// The mean of a figure over independent runs and its standard error s / sqrt(runs) (0 for one run).
struct Estimate {
  double mean = 0.0;
  double standard_error = 0.0;
};
Estimate estimate(const std::vector<double>& per_run);

/// Several independent runs of the same network (same windows, different seeds): the latency
/// distributions compared on all runs' messages together, the miss ratios and HI fractions as
/// estimates over the runs.
struct RunsComparison {
  Comparison pooled;                    ///< every run's messages in one sample (its HI figures: the mean)
  std::vector<Estimate> observed_miss;  ///< per buffer
  Estimate observed_hi_fraction;
  std::vector<Estimate> observed_node_hi;
  std::size_t runs = 0;
};
RunsComparison compare_runs(const NetworkAnalysis& analysis, const std::vector<Observation>& runs,
                            const std::vector<std::int64_t>& deadlines);

}  // namespace mcswarm::analysis
