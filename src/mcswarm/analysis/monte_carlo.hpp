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
// Two ways to run it, one loop:
//  * simulate_node: long-run rates and latency distribution after a warm-up, in the units of
//    the chain's NodeStatistics (the chain's check);
//  * simulate_node_run: one run of the radio experiment's length, from the empty node at tick 0,
//    as a list of messages and ticks in HI in the form the comparison with the simulator takes
//    (simulation_comparison.hpp). Runs of it give the sampling distribution of what the radio
//    experiment would observe if it followed exactly the analysed rules (rules_calibration.hpp).
//
// Draws come from RandomStream(seed, StreamKind::kAnalysisMonteCarlo, stream_index), two per
// peer per transmission in peer order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mcswarm/analysis/node_model.hpp"
#include "mcswarm/analysis/node_statistics.hpp"
#include "mcswarm/analysis/simulation_comparison.hpp"

namespace mcswarm::analysis {

struct MonteCarloOptions {
  std::int64_t rounds = 200000;       ///< rounds counted
  std::int64_t warmup_rounds = 5000;  ///< rounds simulated first and not counted
  std::uint64_t seed = 1;
  std::uint64_t stream_index = 0;     ///< e.g. the node id
};

/// Counts over the counted rounds, as rates and fractions in the units of NodeStatistics.
NodeStatistics simulate_node(const NodeModel& model, const MonteCarloOptions& options = {});

struct NodeRunOptions {
  std::size_t node = 0;              ///< the node's index, written as the messages' sender
  std::int64_t end_tick = 120000;    ///< the run covers ticks 1 .. end_tick
  std::int64_t hi_from_tick = 1;     ///< ticks in HI are counted from this tick to end_tick
  std::uint64_t seed = 1;
  std::uint64_t stream_index = 0;
};

struct NodeRun {
  std::int64_t hi_ticks = 0;             ///< ticks in [hi_from_tick, end_tick] at whose act the node was in HI
  std::vector<std::uint64_t> queued;     ///< per buffer: messages queued
  std::vector<std::uint64_t> refused;    ///< per buffer: messages refused (LO in HI)
};

/// One run from the empty node in LO, with every buffer periodic (throws Error otherwise). Appends
/// to `messages` every message queued in ticks 1 .. end_tick (refused ones excepted), in queueing
/// order per buffer, with its confirmation tick if it was confirmed by end_tick. (Appending lets a
/// caller gather a network's run in one vector and reuse it from run to run.)
NodeRun simulate_node_run(const NodeModel& model, const NodeRunOptions& options, std::vector<ObservedMessage>& messages);

}  // namespace mcswarm::analysis
