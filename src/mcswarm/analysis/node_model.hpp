// One node of the mixed-criticality MAC as the probabilistic analysis sees it.
//
// Under independent losses a node's MAC evolves independently of the other nodes' queues: every
// peer sends a frame (payload or no-op) in each of its slots, and every frame carries the ack
// bits, so whether peer i acknowledges a transmission of node j depends only on the two links
// between them (attempt_distribution.hpp), never on what i itself has to send. What a node's
// evolution needs is therefore this: its place in the slot table, its buffers, the arrival times
// of its messages, the ack probability of each peer and the switching rule. (The nodes' processes
// are correlated through shared link draws, but each node's marginal law is exactly that of
// this model, and every figure the analysis reports is a per-node marginal or an average of them.)
//
// Arrivals follow `mcswarm radio` (experiment/radio_experiment.hpp): node i of N queues buffer b's
// messages at ticks 1 + floor(i P / N) + m P, m = 0, 1, ..., in the sense phase, so a message
// queued at tick q can first go out in the first own slot strictly after q. A saturated buffer
// always has a message waiting, one queued so long ago that it is older than any TTL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "mcswarm/radio/mixed_criticality_mac.hpp"

namespace mcswarm::analysis {

/// When one buffer of one node receives its messages.
struct ArrivalStream {
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max() / 4;

  bool saturated = false;        ///< always backlogged (the arrival ticks below are unused)
  std::int64_t first_tick = 1;   ///< tick of the first message (queued in the sense phase)
  std::int64_t period = 100;     ///< ticks between messages, >= 1; kNever for a single message

  /// The `mcswarm radio` pattern for node `node` of `nodes`: first at 1 + floor(node period / nodes).
  static ArrivalStream periodic(std::int64_t period, std::size_t node, std::size_t nodes);
  /// One message at `tick` and none after it.
  static ArrivalStream single(std::int64_t tick) { return {.saturated = false, .first_tick = tick, .period = kNever}; }
  /// No messages at all.
  static ArrivalStream none() { return single(kNever); }
  static ArrivalStream backlogged() { return {.saturated = true, .first_tick = kNever, .period = kNever}; }

  /// The number of messages queued at ticks < t.
  [[nodiscard]] std::int64_t queued_before(std::int64_t t) const {
    if (saturated || t <= first_tick) return 0;
    return (t - first_tick - 1) / period + 1;
  }
  /// The tick the message with 0-based index `index` is queued.
  [[nodiscard]] std::int64_t queue_tick(std::int64_t index) const { return first_tick + index * period; }
  /// Messages per tick (0 for a single message or none; saturated streams have no rate).
  [[nodiscard]] double rate() const { return period >= kNever ? 0.0 : 1.0 / static_cast<double>(period); }
};

/// Everything the per-node analysis (protocol_chain.hpp) and its Monte Carlo check need.
struct NodeModel {
  std::size_t table_length = 10;  ///< L: slots per table round; own slots are ticks own_slot + 1 + k L
  std::size_t own_slot = 0;       ///< the node's one slot
  std::vector<BufferSettings> buffers;   ///< in priority order (as MixedCriticalitySettings)
  std::vector<ArrivalStream> arrivals;   ///< one per buffer
  std::vector<double> to_peer;    ///< per peer: PDR of this node's frames at the peer
  std::vector<double> from_peer;  ///< per peer: PDR of the peer's frames at this node
  double threshold_a = 5.0;       ///< switch to HI when failed > a + b * busy
  double threshold_b = 0.5;
  ExpiryPolicy expiry = ExpiryPolicy::kHiOnly;

  /// The tick of the node's k-th own slot (k = 0 is the first).
  [[nodiscard]] std::int64_t own_slot_tick(std::int64_t k) const {
    return static_cast<std::int64_t>(own_slot) + 1 + k * static_cast<std::int64_t>(table_length);
  }
  /// Ticks from a message queued at tick `queued` to the node's first own slot after it, 1..L.
  [[nodiscard]] std::int64_t wait_after(std::int64_t queued) const;
  /// The waits of the messages of periodic buffer `buffer` over one cycle of the pattern (they
  /// repeat every L / gcd(L, P) messages).
  [[nodiscard]] std::vector<std::int64_t> waits(std::size_t buffer) const;
  /// Per peer: the probability q_i = to_peer[i] * from_peer[i] that it acknowledges a transmission.
  [[nodiscard]] std::vector<double> ack_probabilities() const;
  /// Throws Error if the model is inconsistent (sizes, probabilities, too many buffers).
  void validate() const;
};

/// The analysis handles at most this many buffers per node (the chain's state packs four).
inline constexpr std::size_t kMaxAnalysedBuffers = 4;

}  // namespace mcswarm::analysis
