#include "mcswarm/analysis/simulation_comparison.hpp"

#include <cmath>
#include <span>

#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {

double ks_tolerance(std::size_t samples) {
  return samples == 0 ? 1.0 : kKsConstant999 / std::sqrt(static_cast<double>(samples));
}

double ks_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double total_a = 0.0, total_b = 0.0;
  for (const double x : a) total_a += x;
  for (const double x : b) total_b += x;
  if (!(total_a > 0.0) || !(total_b > 0.0)) return 1.0;
  double ca = 0.0, cb = 0.0, worst = 0.0;
  for (std::size_t l = 0; l < std::max(a.size(), b.size()); ++l) {
    if (l < a.size()) ca += a[l];
    if (l < b.size()) cb += b[l];
    const double d = ca / total_a - cb / total_b;
    worst = std::max(worst, d < 0.0 ? -d : d);
  }
  return worst;
}

namespace {

// The comparison of the messages of several observations together (they share their windows),
// with the given per-node HI fractions and per-buffer refused fractions.
Comparison compare_pooled(const NetworkAnalysis& analysis, std::span<const Observation> observations,
                          const std::vector<double>& node_hi, const std::vector<double>& refused_fraction,
                          const std::vector<std::int64_t>& deadlines) {
  const std::size_t nodes = analysis.nodes.size();
  const std::size_t buffers = analysis.buffers.size();
  if (deadlines.size() != buffers) fail("one deadline per buffer is needed");
  if (node_hi.size() != nodes) fail("one observed HI fraction per node is needed");
  Comparison result;
  for (std::size_t b = 0; b < buffers; ++b) {
    BufferComparison c;
    c.deadline = deadlines[b];
    c.predicted_miss = analysis.buffers[b].miss_probability(c.deadline);
    for (const NodeAnalysis& node : analysis.nodes) {
      if (node.backlogged[b] || node.statistics.buffers[b].saturated) continue;
      const std::vector<double>& pmf = node.statistics.buffers[b].latency;
      if (c.predicted.size() < pmf.size()) c.predicted.resize(pmf.size(), 0.0);
      for (std::size_t l = 0; l < pmf.size(); ++l) c.predicted[l] += pmf[l];
    }
    std::size_t missed = 0;
    for (const Observation& observation : observations) {
      for (const ObservedMessage& m : observation.messages) {
        if (m.buffer != b || m.queued < observation.first_tick || m.queued > observation.last_tick) continue;
        ++c.offered;
        const bool in_time = m.confirmed && *m.confirmed - m.queued <= c.deadline;
        missed += in_time ? 0 : 1;
        const NodeAnalysis& node = analysis.nodes[m.sender];
        if (!m.confirmed || node.backlogged[b] || node.statistics.buffers[b].saturated) continue;
        const auto l = static_cast<std::size_t>(*m.confirmed - m.queued);
        if (c.observed.size() <= l) c.observed.resize(l + 1, 0.0);
        c.observed[l] += 1.0;
        ++c.compared;
      }
    }
    // Refused messages never enter the message list: they count as misses at the observed rate.
    const double refused = b < refused_fraction.size() ? refused_fraction[b] : 0.0;
    const double accepted_miss = c.offered == 0 ? 0.0 : static_cast<double>(missed) / static_cast<double>(c.offered);
    c.observed_miss = refused + (1.0 - refused) * accepted_miss;
    c.ks_distance = ks_distance(c.predicted, c.observed);
    c.ks_tolerance = ks_tolerance(c.compared);
    result.buffers.push_back(std::move(c));
  }
  for (std::size_t j = 0; j < nodes; ++j) {
    result.predicted_node_hi.push_back(analysis.nodes[j].statistics.hi_fraction);
    result.observed_node_hi.push_back(node_hi[j]);
    result.observed_hi_fraction += node_hi[j] / static_cast<double>(nodes);
  }
  result.predicted_hi_fraction = analysis.hi_fraction;
  return result;
}

}  // namespace

Comparison compare(const NetworkAnalysis& analysis, const Observation& observation, const std::vector<std::int64_t>& deadlines) {
  return compare_pooled(analysis, {&observation, 1}, observation.hi_fraction, observation.refused, deadlines);
}

Estimate estimate(const std::vector<double>& per_run) {
  Estimate e;
  if (per_run.empty()) return e;
  for (const double x : per_run) e.mean += x;
  e.mean /= static_cast<double>(per_run.size());
  if (per_run.size() < 2) return e;
  double squares = 0.0;
  for (const double x : per_run) squares += (x - e.mean) * (x - e.mean);
  const auto n = static_cast<double>(per_run.size());
  e.standard_error = std::sqrt(squares / (n - 1.0) / n);
  return e;
}

RunsComparison compare_runs(const NetworkAnalysis& analysis, const std::vector<Observation>& runs,
                            const std::vector<std::int64_t>& deadlines) {
  if (runs.empty()) fail("no runs to compare with");
  RunsComparison result;
  result.runs = runs.size();
  std::vector<std::vector<double>> miss(deadlines.size()), refused(deadlines.size());
  std::vector<double> hi;
  std::vector<std::vector<double>> node_hi(analysis.nodes.size());
  for (const Observation& run : runs) {
    if (run.first_tick != runs.front().first_tick || run.last_tick != runs.front().last_tick) fail("the runs must share their windows");
    const Comparison one = compare(analysis, run, deadlines);
    for (std::size_t b = 0; b < deadlines.size(); ++b) {
      miss[b].push_back(one.buffers[b].observed_miss);
      refused[b].push_back(b < run.refused.size() ? run.refused[b] : 0.0);
    }
    hi.push_back(one.observed_hi_fraction);
    for (std::size_t j = 0; j < node_hi.size(); ++j) node_hi[j].push_back(one.observed_node_hi[j]);
  }
  for (const auto& m : miss) result.observed_miss.push_back(estimate(m));
  result.observed_hi_fraction = estimate(hi);
  std::vector<double> pooled_hi, pooled_refused;
  for (std::size_t j = 0; j < node_hi.size(); ++j) {
    result.observed_node_hi.push_back(estimate(node_hi[j]));
    pooled_hi.push_back(result.observed_node_hi.back().mean);
  }
  for (const auto& r : refused) pooled_refused.push_back(estimate(r).mean);
  result.pooled = compare_pooled(analysis, runs, pooled_hi, pooled_refused, deadlines);
  return result;
}

}  // namespace mcswarm::analysis
