// A Monte Carlo of the same abstract rules as the Markov chain (protocol_chain.hpp), to check it.
//
// It simulates one node round by round (own slot by own slot) with explicit ack sets: in every
// transmission each peer acks if two independent draws succeed, the frame reaching the peer
// (NodeModel::to_peer) and the peer's next frame reaching the node (from_peer), and the ack set
// of a head persists until the head leaves. Settlement, the switch rule, flushing, expiry and
// idle slots follow sections 3.3-3.4 of the reference behaviour directly, with the MAC's own
// counters (busy and failed keep counting in HI). It shares no code with the chain beyond the
// model, so agreement checks the chain's state reduction (hazard instead of ack sets, merged
// counters) as well as its bookkeeping. It is not the simulator: no medium, no frames, one node.
//
// Draws come from RandomStream(seed, StreamKind::kAnalysisMonteCarlo, stream_index), two per
// peer per transmission in peer order.
#pragma once

#include <cstdint>

#include "mcswarm/analysis/node_model.hpp"
#include "mcswarm/analysis/node_statistics.hpp"

namespace mcswarm::analysis {

struct MonteCarloOptions {
  std::int64_t rounds = 200000;       ///< rounds counted
  std::int64_t warmup_rounds = 5000;  ///< rounds simulated first and not counted
  std::uint64_t seed = 1;
  std::uint64_t stream_index = 0;     ///< e.g. the node id
};

/// Counts over the counted rounds, as rates and fractions in the units of NodeStatistics.
NodeStatistics simulate_node(const NodeModel& model, const MonteCarloOptions& options = {});

}  // namespace mcswarm::analysis
