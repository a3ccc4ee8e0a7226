#include "mcswarm/analysis/rules_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcswarm/analysis/monte_carlo.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {

double NullDistribution::mean() const {
  double sum = 0.0;
  for (const double x : values) sum += x;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

double NullDistribution::standard_deviation() const {
  if (values.size() < 2) return 0.0;
  const double m = mean();
  double squares = 0.0;
  for (const double x : values) squares += (x - m) * (x - m);
  return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

double NullDistribution::quantile(double q) const {
  if (values.empty()) fail("no replicates to take a quantile of");
  if (!(q >= 0.0 && q <= 1.0)) fail("a quantile needs 0 <= q <= 1, not {}", q);
  const auto m = static_cast<double>(values.size());
  const auto order = static_cast<std::size_t>(std::ceil(q * m));
  return values[std::clamp<std::size_t>(order, 1, values.size()) - 1];
}

double NullDistribution::fraction_at_least(double x) const {
  if (values.empty()) return 0.0;
  const auto at_least = static_cast<std::size_t>(values.end() - std::lower_bound(values.begin(), values.end(), x));
  return static_cast<double>(at_least) / static_cast<double>(values.size());
}

double effective_messages(const NullDistribution& ks) {
  const double median = ks.quantile(0.5);
  if (!(median > 0.0)) return std::numeric_limits<double>::infinity();
  return (kKolmogorovMedian / median) * (kKolmogorovMedian / median);
}

double calibrated_ks_tolerance(const NullDistribution& ks) { return ks.quantile(0.999); }

void simulate_rules_run(const NetworkModel& model, const CalibrationDesign& design, std::uint64_t stream_base, Observation& run) {
  const std::size_t nodes = model.node_count();
  const std::size_t buffers = model.mac.buffers.size();
  run.messages.clear();
  run.hi_fraction.clear();
  run.refused.clear();
  run.first_tick = design.first_tick;
  run.last_tick = design.last_tick;
  std::vector<double> queued(buffers, 0.0), refused(buffers, 0.0);
  const auto span = static_cast<double>(design.end_tick - design.first_tick + 1);
  for (std::size_t j = 0; j < nodes; ++j) {
    const NodeRun one = simulate_node_run(model.node(j),
                                          {.node = j,
                                           .end_tick = design.end_tick,
                                           .hi_from_tick = design.first_tick,
                                           .seed = design.seed,
                                           .stream_index = stream_base + j},
                                          run.messages);
    run.hi_fraction.push_back(static_cast<double>(one.hi_ticks) / span);
    for (std::size_t b = 0; b < buffers; ++b) {
      queued[b] += static_cast<double>(one.queued[b]);
      refused[b] += static_cast<double>(one.refused[b]);
    }
  }
  for (std::size_t b = 0; b < buffers; ++b) {
    const double offered = queued[b] + refused[b];
    run.refused.push_back(offered > 0.0 ? refused[b] / offered : 0.0);
  }
}

Calibration calibrate_comparison(const NetworkModel& model, const NetworkAnalysis& analysis, const CalibrationDesign& design,
                                 const std::vector<std::int64_t>& deadlines) {
  if (design.runs < 1 || design.replicates < 1) fail("a calibration needs at least one run and one replicate");
  if (!(1 <= design.first_tick && design.first_tick <= design.last_tick && design.last_tick <= design.end_tick)) {
    fail("the compared window [{}, {}] must lie in the run's ticks 1..{}", design.first_tick, design.last_tick, design.end_tick);
  }
  const std::size_t nodes = model.node_count();
  const std::size_t buffers = model.mac.buffers.size();
  Calibration result{.design = design, .ks = std::vector<NullDistribution>(buffers),
                     .miss = std::vector<NullDistribution>(buffers), .hi_fraction = {}};
  std::vector<Observation> runs(design.runs);
  for (std::size_t m = 0; m < design.replicates; ++m) {
    for (std::size_t r = 0; r < design.runs; ++r) simulate_rules_run(model, design, (m * design.runs + r) * nodes, runs[r]);
    const RunsComparison c = compare_runs(analysis, runs, deadlines);
    for (std::size_t b = 0; b < buffers; ++b) {
      result.ks[b].values.push_back(c.pooled.buffers[b].ks_distance);
      result.miss[b].values.push_back(c.observed_miss[b].mean);
    }
    result.hi_fraction.values.push_back(c.observed_hi_fraction.mean);
  }
  for (NullDistribution& d : result.ks) std::sort(d.values.begin(), d.values.end());
  for (NullDistribution& d : result.miss) std::sort(d.values.begin(), d.values.end());
  std::sort(result.hi_fraction.values.begin(), result.hi_fraction.values.end());
  return result;
}

}  // namespace mcswarm::analysis
