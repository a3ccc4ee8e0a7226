// A closed form for the probability that a node's position message misses its deadline, cheap
// enough for a controller to evaluate every tick (no chain, no table): for the predictive
// cohesion policy, which pulls the swarm together when this probability gets too high, before the
// protocol's own switch to HI says the network is failing.
//
// Where it comes from (docs/analysis.md, "The no-backlog closed form"): a message of the highest
// priority buffer that finds its buffer empty goes out in the node's first own slot after it was
// queued, w ticks later (w in 1..L), and is retransmitted in every own slot until confirmed, one
// round after the transmission that completes its acks. After T transmissions its latency is
// w + L T, with T the attempt count of attempt_distribution.hpp (q_i = PDR(d_i)^2 for a peer at
// distance d_i with symmetric links). It therefore meets a deadline D exactly when
// T <= r(w) = floor((D - w) / L), and
//
//     P(miss) = (1 / L) sum_{w = 1..L} P(T > r(w))        (w uniform: messages queued at any tick)
//
// For the paper (D = TTL = 80, L = 10, 9 of 9 acks) r(w) = 7 for every w, so P(miss) = P(T > 7) =
// 1 - prod_i (1 - (1 - q_i)^7). Nothing else delays such a message: strict priority means lower
// buffers never hold it up, the mode only decides whether a late message is also dropped, and
// with a period of at least the deadline plus one round its predecessor is gone before it comes.
// The prediction is a lower bound on the exact chain's miss probability (protocol_chain.hpp),
// and equal to it up to the rare backlog of one position message behind the previous one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <variant>

#include "mcswarm/analysis/node_model.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm::analysis {

struct DeadlinePrediction {
  Ticks deadline{80};             ///< from queueing to confirmation
  std::size_t table_length = 10;  ///< L: ticks between two own slots
  std::uint32_t target_acks = 9;  ///< K: peers that must acknowledge
};

/// P(miss) for a message that waits `wait` ticks (1..L) for its first own slot.
double deadline_miss_after_wait(std::span<const double> ack_probabilities, const DeadlinePrediction& settings,
                                std::int64_t wait);

/// P(miss) averaged over waits 1..L (a message queued at a uniformly random tick).
double deadline_miss(std::span<const double> ack_probabilities, const DeadlinePrediction& settings);

/// The built-in link models whose PDR depends on the distance only (link_model.hpp), as a plain
/// value that a cohesion policy can hold.
using DistanceLaw = std::variant<PaperLinkModel, PerfectLink, UnitDiscLink>;

/// The distance law of `link`; an Error for a model that is not one (a custom model), since the
/// prediction needs PDR(d).
DistanceLaw distance_law(const LinkModel& link);

/// PDR(metres) of the law.
double delivery_probability(const DistanceLaw& law, double metres);

/// The same from the distances (m) to the peers, with PDR(d)^2 the ack probability of a peer at
/// distance d (links symmetric). 1 if there are fewer peers than target acks. At most kMaxPeers
/// (attempt_distribution.hpp) peers.
double predicted_deadline_miss(std::span<const double> peer_distances, const DistanceLaw& link,
                               const DeadlinePrediction& settings = {});

/// The same for buffer `buffer` of a node with periodic traffic, averaged over the waits of its
/// messages in one arrival cycle. For the first buffer this is a lower bound on the exact miss
/// probability (a message can only be later than w + L T, never earlier), which makes it a safe
/// bracket for searches (boundary_search.hpp).
double no_backlog_miss(const NodeModel& node, std::size_t buffer, std::int64_t deadline);

}  // namespace mcswarm::analysis
