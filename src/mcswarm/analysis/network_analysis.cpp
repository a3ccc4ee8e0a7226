#include "mcswarm/analysis/network_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <optional>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/link_channel.hpp"

namespace mcswarm::analysis {
namespace {

SlotTable table_of(const MixedCriticalitySettings& mac, std::size_t nodes) {
  return mac.slot_table.empty() ? SlotTable::one_slot_per_node(nodes) : mac.slot_table;
}

std::size_t own_slot_of(const SlotTable& table, std::size_t node) {
  const SlotBits& slots = table.own_slots[node];
  for (std::size_t s = 0; s < table.length; ++s) {
    if (slots.test(s)) return s;
  }
  return table.length;
}

// E[min(T, m)] averaged over the messages of one arrival cycle of buffer b, m = ceil((TTL - w) / L)
// (at least 1) the attempts a message gets in HI before it expires, w its wait for the first own slot.
double mean_attempts_before_expiry(const NodeModel& model, std::size_t b, const std::vector<double>& q) {
  const AttemptDistribution attempts(q, model.buffers[b].target_acks);
  const auto length = static_cast<std::int64_t>(model.table_length);
  const std::int64_t ttl = model.buffers[b].ttl->count();
  const std::vector<std::int64_t> waits = model.waits(b);
  double sum = 0.0;
  for (const std::int64_t wait : waits) {
    const std::int64_t m = std::max<std::int64_t>(1, (ttl - wait + length - 1) / length);
    for (std::int64_t r = 0; r < m; ++r) sum += attempts.survival(static_cast<std::uint32_t>(r));
  }
  return sum / static_cast<double>(waits.size());
}

// The first buffer (in priority order) at which the cumulative HI-mode demand, in transmissions
// per round, reaches 1, or nullopt. In HI, LO messages are refused; a HI buffer without a TTL needs
// E[T] transmissions per message; one with a TTL needs E[min(T, m)] if its messages find it empty
// and are sent from their first own slot, m = ceil((TTL - w) / L) being the attempts before
// expiry. `certain` counts that only where it is guaranteed (the first HI buffer, with a period
// of at least TTL + L, so that in HI a message has always expired or been confirmed before the
// next one comes) and one transmission (a head older than its TTL is still sent once) elsewhere,
// which makes the demand a lower bound: a buffer it overloads has no steady state. Otherwise the
// figure is an estimate.
struct Overload {
  std::size_t buffer = 0;
  double demand = 0.0;
};

std::optional<Overload> hi_overload(const NodeModel& model, const std::vector<double>& q, const std::vector<double>& per_round,
                                    const std::vector<double>& mean_attempts, bool certain) {
  double demand = 0.0;
  bool first_hi = true;
  for (std::size_t b = 0; b < model.buffers.size(); ++b) {
    const BufferSettings& settings = model.buffers[b];
    if (settings.criticality != Criticality::kHi) continue;
    if (!settings.ttl) {
      demand += per_round[b] * mean_attempts[b];
    } else if (!certain || (first_hi && model.arrivals[b].period >= settings.ttl->count() +
                                                                      static_cast<std::int64_t>(model.table_length))) {
      demand += per_round[b] * mean_attempts_before_expiry(model, b, q);
    } else {
      demand += per_round[b];
    }
    first_hi = false;
    if (demand >= 1.0) return Overload{.buffer = b, .demand = demand};
  }
  return std::nullopt;
}

// Marks `from` and every lower-priority buffer as always backlogged.
std::string backlog_from(NodeModel& model, NodeAnalysis& node, std::size_t from) {
  std::string names;
  for (std::size_t c = from; c < model.buffers.size(); ++c) {
    node.backlogged[c] = true;
    model.arrivals[c] = ArrivalStream::backlogged();
    names += (names.empty() ? "" : ", ") + model.buffers[c].name;
  }
  return names;
}

// Solves one node: decides which buffers are certainly overloaded, then the chain, then (if the
// chain is not manageable) an approximation.
NodeAnalysis analyse_node(NodeModel model, const AnalysisOptions& options) {
  NodeAnalysis node;
  const std::size_t buffers = model.buffers.size();
  node.backlogged.assign(buffers, false);
  const std::vector<double> q = model.ack_probabilities();
  const auto length = static_cast<double>(model.table_length);
  bool any_saturated = false;
  std::vector<double> per_round(buffers, 0.0);  // messages per round
  for (std::size_t b = 0; b < buffers; ++b) {
    node.mean_attempts.push_back(AttemptDistribution(q, model.buffers[b].target_acks).mean());
    const ArrivalStream& stream = model.arrivals[b];
    any_saturated = any_saturated || stream.saturated;
    per_round[b] = stream.saturated ? std::numeric_limits<double>::infinity() : length * stream.rate();
    node.load += per_round[b] * node.mean_attempts[b];
  }
  const bool heavy = node.load >= 1.0 && !any_saturated;
  if (heavy) {
    if (const auto overload = hi_overload(model, q, per_round, node.mean_attempts, true)) {
      const std::string names = backlog_from(model, node, overload->buffer);
      node.note = fmt::format("overloaded (at least {:.3g} transmissions per round needed even in HI): {} always backlogged",
                              overload->demand, names);
    }
  }
  bool backlogged = false;
  for (const bool b : node.backlogged) backlogged = backlogged || b;

  ChainOptions chain = options.chain;
  // Saturated buffers keep the node busy for ever: hold the LO slack (see ChainOptions) far
  // above anything a switch can come back from in practice, and say so if it mattered.
  if (any_saturated && !chain.slack_cap) chain.slack_cap = model.threshold_a + 100.0;
  const auto use_chain = [&](SolutionMethod method, std::string note) {
    node.method = method;
    node.note = std::move(note);
    if (node.chain.capped_per_round > 0.0) {
      node.method = SolutionMethod::kApproximation;
      node.note += fmt::format("{}the LO slack reached its cap of {} (mass {:.3g} per round): the HI figures are upper bounds",
                               node.note.empty() ? "" : "; ", *chain.slack_cap, node.chain.capped_per_round);
    }
    if (node.chain.lumped_per_round > 0.0) {
      node.method = SolutionMethod::kApproximation;
      node.note += fmt::format("{}heads sent 4095 times held there before their hazard settled (mass {:.3g} per round)",
                               node.note.empty() ? "" : "; ", node.chain.lumped_per_round);
    }
    node.statistics = node.chain.statistics;
    return node;
  };
  if (!options.force_approximation) {
    node.chain = solve_steady_state(model, chain);
    if (node.chain.converged) return use_chain(backlogged ? SolutionMethod::kExactBacklogged : SolutionMethod::kExact, node.note);
    const std::string why = node.chain.failure;
    if (heavy && !backlogged) {
      // Too heavy for the chain. If even HI probably cannot keep up (the estimate of the HI
      // demand reaches one transmission per round), the limit in which the overloaded buffers
      // are always backlogged is the better picture.
      if (const auto overload = hi_overload(model, q, per_round, node.mean_attempts, false)) {
        const std::vector<ArrivalStream> original = model.arrivals;
        const ChainResult unbacklogged = node.chain;
        const std::string names = backlog_from(model, node, overload->buffer);
        node.chain = solve_steady_state(model, chain);
        if (node.chain.converged) {
          return use_chain(SolutionMethod::kApproximation,
                           fmt::format("{}; about {:.3g} transmissions per round needed in HI: solved with {} always backlogged",
                                       why, overload->demand, names));
        }
        node.backlogged.assign(buffers, false);
        model.arrivals = original;
        node.chain = unbacklogged;
      }
    }
    if (node.chain.rounds >= node.chain.cycle_rounds && node.chain.cycle_rounds > 0) {
      // The chain ran for a long time from an empty node: its last cycle is the best estimate.
      return use_chain(SolutionMethod::kApproximation, fmt::format("chain: {}; statistics of its last cycle", why));
    }
    node.note = why;
  }
  node.method = SolutionMethod::kApproximation;
  if (backlogged || any_saturated) fail("the analysis of node {} failed: {}", model.own_slot, node.note);
  node.note = fmt::format("no-backlog approximation ({})", options.force_approximation ? "requested" : node.note);
  node.chain = solve_isolated_groups(model, options.chain);
  if (!node.chain.converged) fail("the analysis of node {} failed: {}", model.own_slot, node.chain.failure);
  node.statistics = node.chain.statistics;
  return node;
}

}  // namespace

DeliveryMatrix DeliveryMatrix::from_positions(std::span<const Vec2> positions, const LinkModel& link) {
  // Through the model's channel, as the slot medium asks it, so that the PDRs are the very ones a
  // run draws against (assumption A1 of docs/analysis.md: they do not change over the ticks).
  const std::unique_ptr<LinkChannel> channel = link.make_channel({.seed = 1, .node_count = positions.size(), .scene = nullptr});
  DeliveryMatrix matrix(positions.size());
  std::vector<double> row(positions.size());
  for (std::size_t s = 0; s < positions.size(); ++s) {
    channel->delivery_probabilities(Tick(0), NodeId(static_cast<std::uint16_t>(s)), positions, row);
    for (std::size_t r = 0; r < positions.size(); ++r) {
      if (r != s) matrix.set(s, r, row[r]);
    }
  }
  return matrix;
}

void NetworkModel::validate() const {
  const std::size_t n = node_count();
  if (n < 2 || n > kMaxRadioNodes) fail("the analysis needs 2..{} nodes, not {}", kMaxRadioNodes, n);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t r = 0; r < n; ++r) {
      const double p = pdr(s, r);
      if (r != s && !(p >= 0.0 && p <= 1.0)) fail("delivery probability from node {} to node {} must be in [0, 1], not {}", s, r, p);
    }
  }
  mac.validate(n);
  if (mac.buffers.size() > kMaxAnalysedBuffers) {
    fail("the analysis handles at most {} MAC buffers, not {}", kMaxAnalysedBuffers, mac.buffers.size());
  }
  if (traffic.size() != mac.buffers.size()) fail("traffic: {} entries for {} MAC buffers", traffic.size(), mac.buffers.size());
  for (std::size_t b = 0; b < traffic.size(); ++b) {
    if (!traffic[b].saturated && traffic[b].period.count() < 1) {
      fail("traffic of buffer '{}': the period must be >= 1 tick, not {}", mac.buffers[b].name, traffic[b].period.count());
    }
  }
  const SlotTable table = table_of(mac, n);
  std::vector<std::size_t> owners(table.length, 0);
  for (std::size_t node = 0; node < n; ++node) {
    const std::size_t count = table.own_slots[node].count();
    if (count != 1) fail("the analysis needs every node to own exactly one slot; node {} owns {}", node, count);
    ++owners[own_slot_of(table, node)];
  }
  for (std::size_t s = 0; s < table.length; ++s) {
    if (owners[s] > 1) fail("slot {} has {} owners; the analysis does not model colliding frames", s, owners[s]);
  }
}

NodeModel NetworkModel::node(std::size_t j) const {
  const std::size_t n = node_count();
  const SlotTable table = table_of(mac, n);
  NodeModel model;
  model.table_length = table.length;
  model.own_slot = own_slot_of(table, j);
  model.buffers = mac.buffers;
  for (const BufferTraffic& t : traffic) {
    model.arrivals.push_back(t.saturated ? ArrivalStream::backlogged() : ArrivalStream::periodic(t.period.count(), j, n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i == j) continue;
    model.to_peer.push_back(pdr(j, i));
    model.from_peer.push_back(pdr(i, j));
  }
  model.threshold_a = mac.threshold_a;
  model.threshold_b = mac.threshold_b;
  model.expiry = mac.expiry;
  return model;
}

std::string_view to_string(SolutionMethod method) {
  switch (method) {
    case SolutionMethod::kExact:
      return "exact";
    case SolutionMethod::kExactBacklogged:
      return "exact-backlogged";
    case SolutionMethod::kApproximation:
      return "approximation";
  }
  return "?";
}

double BufferAnalysis::miss_probability(std::int64_t deadline) const {
  double miss = expired + flushed + refused + unbounded;
  for (std::size_t l = deadline < 0 ? 0 : static_cast<std::size_t>(deadline) + 1; l < latency.size(); ++l) miss += latency[l];
  return miss;
}

std::int64_t BufferAnalysis::latency_quantile(double q) const {
  if (confirmed <= 0.0) return 0;
  double cumulative = 0.0;
  for (std::size_t l = 0; l < latency.size(); ++l) {
    cumulative += latency[l];
    if (cumulative >= q * confirmed) return static_cast<std::int64_t>(l);
  }
  return latency.empty() ? 0 : static_cast<std::int64_t>(latency.size() - 1);
}

std::vector<double> NetworkAnalysis::node_miss_probabilities(std::size_t buffer, std::int64_t deadline) const {
  std::vector<double> miss;
  for (const NodeAnalysis& node : nodes) {
    miss.push_back(node.backlogged[buffer] ? 1.0 : node.statistics.buffers[buffer].miss_probability(deadline));
  }
  return miss;
}

NetworkAnalysis analyse_network(const NetworkModel& model, const AnalysisOptions& options) {
  model.validate();
  NetworkAnalysis analysis;
  const std::size_t n = model.node_count();
  for (std::size_t j = 0; j < n; ++j) {
    analysis.nodes.push_back(analyse_node(model.node(j), options));
    const NodeAnalysis& node = analysis.nodes.back();
    analysis.exact = analysis.exact && node.method != SolutionMethod::kApproximation;
    analysis.hi_fraction += node.statistics.hi_fraction / static_cast<double>(n);
    analysis.switches_to_hi_per_round += node.statistics.switches_to_hi_per_round / static_cast<double>(n);
  }
  // Every node offers each buffer at the same rate, so the per-buffer figures are plain means over
  // the nodes of the per-offered-message figures.
  const double share = 1.0 / static_cast<double>(n);
  for (std::size_t b = 0; b < model.mac.buffers.size(); ++b) {
    BufferAnalysis buffer;
    buffer.name = model.mac.buffers[b].name;
    buffer.settings = model.mac.buffers[b];
    buffer.traffic = model.traffic[b];
    for (const NodeAnalysis& node : analysis.nodes) {
      const BufferStatistics& stats = node.statistics.buffers[b];
      if (node.backlogged[b] || stats.saturated) {
        buffer.unbounded += share;
        continue;
      }
      if (buffer.latency.size() < stats.latency.size()) buffer.latency.resize(stats.latency.size(), 0.0);
      for (std::size_t l = 0; l < stats.latency.size(); ++l) buffer.latency[l] += share * stats.latency[l];
      buffer.confirmed += share * stats.confirmed;
      buffer.expired += share * stats.expired;
      buffer.flushed += share * stats.flushed;
      buffer.refused += share * stats.refused;
    }
    if (buffer.confirmed > 0.0) {
      for (std::size_t l = 0; l < buffer.latency.size(); ++l) buffer.mean_latency += static_cast<double>(l) * buffer.latency[l];
      buffer.mean_latency /= buffer.confirmed;
      buffer.p50 = buffer.latency_quantile(0.5);
      buffer.p95 = buffer.latency_quantile(0.95);
      buffer.p99 = buffer.latency_quantile(0.99);
      buffer.p999 = buffer.latency_quantile(0.999);
    }
    analysis.buffers.push_back(std::move(buffer));
  }
  return analysis;
}

}  // namespace mcswarm::analysis
