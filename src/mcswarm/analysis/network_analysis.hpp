// The probabilistic timing analysis of a whole network: every node's chain, combined per buffer.
//
// Input: the pairwise delivery probabilities (from node positions and a link model, or given),
// the MAC settings (slot table, buffers, switch thresholds, expiry policy) and the traffic of each
// buffer (periodic as in `mcswarm radio`, or saturated). Output, per buffer: the distribution of
// the time from queueing to confirmation by enough peers, its mean and percentiles, the fractions
// of messages confirmed, expired, flushed, refused or never confirmed, and the probability of
// missing a deadline; per node and for the network: the fraction of time in HI and the switches
// to HI per round.
//
// How each node is solved (NodeAnalysis::method, docs/analysis.md section "When the chain is
// used"):
//  * kExact: the periodic steady state of the node's Markov chain (protocol_chain.hpp), to the
//    reported truncation and convergence tolerance;
//  * kExactBacklogged: some buffers are certainly overloaded (their minimum demand, with every
//    higher-priority message needing at least one transmission, is one transmission per round or
//    more), so they have no steady state: their queues grow without bound and their messages
//    eventually miss any deadline. The chain is solved in the limit where they are always
//    backlogged, which is exact for the buffers above them and for the HI fraction;
//  * kApproximation: the chain is too large, too slow to converge, or the arrival pattern too
//    long; the no-backlog approximation (protocol_chain.hpp) is used instead and labelled so.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/analysis/node_model.hpp"
#include "mcswarm/analysis/node_statistics.hpp"
#include "mcswarm/analysis/protocol_chain.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/mixed_criticality_mac.hpp"

namespace mcswarm::analysis {

/// pdr(s, r): the probability that a frame sent by node s reaches node r (the diagonal is unused).
class DeliveryMatrix {
 public:
  explicit DeliveryMatrix(std::size_t nodes = 0) : nodes_(nodes), pdr_(nodes * nodes, 0.0) {}
  /// The PDR of every pair from the link model's channel at tick 0 (the analysis assumes them
  /// fixed: exact for the distance-only models, the built-in ones).
  static DeliveryMatrix from_positions(std::span<const Vec2> positions, const LinkModel& link);

  [[nodiscard]] std::size_t node_count() const { return nodes_; }
  [[nodiscard]] double operator()(std::size_t sender, std::size_t receiver) const { return pdr_[sender * nodes_ + receiver]; }
  void set(std::size_t sender, std::size_t receiver, double pdr) { pdr_[sender * nodes_ + receiver] = pdr; }

 private:
  std::size_t nodes_;
  std::vector<double> pdr_;
};

/// The traffic of one buffer, the same at every node.
struct BufferTraffic {
  bool saturated = false;  ///< always backlogged
  Ticks period{100};       ///< otherwise: node i queues at 1 + floor(i P / N) + m P (`mcswarm radio`)
};

struct NetworkModel {
  DeliveryMatrix pdr;
  MixedCriticalitySettings mac;
  std::vector<BufferTraffic> traffic;  ///< one per MAC buffer

  /// Throws Error naming what is wrong: matrix values, slot table (one slot per node), traffic.
  void validate() const;
  [[nodiscard]] std::size_t node_count() const { return pdr.node_count(); }
  /// Node j as the per-node analysis sees it.
  [[nodiscard]] NodeModel node(std::size_t j) const;
};

enum class SolutionMethod : std::uint8_t { kExact, kExactBacklogged, kApproximation };
std::string_view to_string(SolutionMethod method);

struct NodeAnalysis {
  SolutionMethod method = SolutionMethod::kExact;
  std::string note;                      ///< why the approximation, or which buffers are backlogged
  NodeStatistics statistics;
  std::vector<bool> backlogged;          ///< per buffer: overloaded, solved as always backlogged
  std::vector<double> mean_attempts;     ///< per buffer: E[T], transmissions per message
  double load = 0.0;                     ///< transmissions per round needed without any expiry
  ChainResult chain;                     ///< diagnostics of the solution used
};

struct BufferAnalysis {
  std::string name;
  BufferSettings settings;
  BufferTraffic traffic;
  /// latency[l]: P(an offered message, of any node, is confirmed l ticks after queueing).
  std::vector<double> latency;
  double confirmed = 0.0;   ///< fractions of the offered messages of all nodes
  double expired = 0.0;
  double flushed = 0.0;
  double refused = 0.0;
  double unbounded = 0.0;   ///< offered at nodes where the buffer is backlogged: never in time
  /// Of the confirmed messages: mean and percentiles of the latency in ticks (0 if none).
  double mean_latency = 0.0;
  std::int64_t p50 = 0, p95 = 0, p99 = 0, p999 = 0;

  /// P(an offered message is not confirmed within `deadline` ticks).
  [[nodiscard]] double miss_probability(std::int64_t deadline) const;
  /// The smallest l with P(latency <= l | confirmed) >= q.
  [[nodiscard]] std::int64_t latency_quantile(double q) const;
};

struct AnalysisOptions {
  ChainOptions chain;
  bool force_approximation = false;  ///< use the no-backlog approximation at every node
};

struct NetworkAnalysis {
  std::vector<NodeAnalysis> nodes;
  std::vector<BufferAnalysis> buffers;
  double hi_fraction = 0.0;               ///< mean over nodes
  double switches_to_hi_per_round = 0.0;  ///< mean over nodes (per node and own slot)
  bool exact = true;                      ///< no node needed the approximation

  /// Per node: P(a message of `buffer` from this node misses `deadline`).
  [[nodiscard]] std::vector<double> node_miss_probabilities(std::size_t buffer, std::int64_t deadline) const;
};

NetworkAnalysis analyse_network(const NetworkModel& model, const AnalysisOptions& options = {});

}  // namespace mcswarm::analysis
