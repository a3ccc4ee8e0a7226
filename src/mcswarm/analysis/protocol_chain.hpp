// The exact Markov chain of one node's mixed-criticality MAC under independent losses, and the
// no-backlog approximation built from the same transition rule. docs/analysis.md derives it.
//
// The chain is observed at the node's own slots (one step = one table round of L ticks). Its
// state just before the own slot's selection is
//
//     (mode, busy, failed, and per buffer: messages queued n_b, transmissions of the head r_b)
//
// which is all the protocol's future depends on: the queue ticks of the queued messages follow
// from n_b and the time, because arrivals are deterministic and every removal takes the oldest
// message (FIFO, section 3.4); the ack set of a head matters only through the chance that the
// next transmission completes it, which is the hazard of the attempt distribution at r_b
// (attempt_distribution.hpp); in HI the counters are never compared and are dropped, and in LO
// two (busy, failed) pairs with the same slack a + b busy - failed are merged when a and b are
// dyadic (the reference's 5 and 0.5 are), since only the slack decides a future switch.
//
// One step applies the protocol's rules in the order of the reference (sections 3.3-3.4): select
// the first non-empty allowed buffer (or send a no-op: an idle slot returns HI to LO and resets
// the counters); the transmission succeeds with probability hazard(r_b); the messages queued
// during the round join their buffers (LO ones are refused in HI); at the next own slot a success
// removes the head (its latency is that slot's tick minus its queue tick), a failure adds one to
// `failed`, may switch to HI (emptying the LO buffers) and may expire the head of the buffer just
// sent if it is at least its TTL old (in HI, or always with ExpiryPolicy::kAlways).
//
// The arrivals repeat every C = lcm(L, periods) / L rounds, so the chain is periodic. It is
// iterated from an empty node, cycle by cycle (C times the period of the slack lattice, 2 for
// b = 1/2, since a node that never idles alternates between lattice classes), accelerated by
// reduced rank extrapolation that is kept only when it helps, until the L1 change d over a plain
// cycle satisfies d < tolerance (1 - c), c the observed contraction per cycle; the statistics of
// that cycle are the periodic steady state. States below `prune` are dropped each round and the
// dropped mass is reported.
//
// The no-backlog approximation (solve_isolated_groups) runs the same steps for every group of
// messages queued in the same tick as if the node were idle, empty and in LO when they arrive,
// and adds up the groups of one cycle. It ignores queueing behind earlier groups and carrying
// HI over from one group to the next, so it is exact only in light traffic; for the highest
// priority buffer it reduces to the closed form latency = wait + L T (deadline_prediction.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "mcswarm/analysis/node_model.hpp"
#include "mcswarm/analysis/node_statistics.hpp"

namespace mcswarm::analysis {

struct ChainOptions {
  double prune = 1e-15;                 ///< states below this probability are dropped
  double tolerance = 1e-8;              ///< L1 distance to the steady state, estimated (see solve_steady_state)
  std::size_t max_states = 300000;      ///< give up (not manageable) beyond this many states
  std::int64_t max_rounds = 100000;     ///< give up after this many rounds without convergence
  double max_state_steps = 1e8;         ///< give up after this much work (states x rounds)
  std::int64_t max_cycle_rounds = 20000;  ///< give up if the arrival pattern repeats less often
  /// If set, the slack a + b busy - failed of LO states is held at most at this value (busy is
  /// reduced). Only needed when the node never idles (saturated traffic): otherwise a LO node
  /// whose failure share stays below b drifts to ever larger slacks and has no steady state.
  /// Holding the slack lower can only make a switch more likely; the mass held is reported.
  std::optional<double> slack_cap;
};

struct ChainResult {
  NodeStatistics statistics;
  bool converged = false;
  std::string failure;              ///< why not (empty if converged)
  std::int64_t rounds = 0;          ///< rounds iterated
  std::int64_t cycle_rounds = 0;    ///< C, the period of the arrival pattern in rounds
  double change = 0.0;              ///< L1 change over the last cycle
  double truncated_per_round = 0.0; ///< largest mass dropped in one round of the reported cycle
  double capped_per_round = 0.0;    ///< largest mass whose slack was held at the cap in one round
  /// Largest mass per round whose head transmission count was held at 4095 while its hazard was
  /// still changing by more than 1e-12 (normally the count is held only where it no longer does).
  double lumped_per_round = 0.0;
  std::size_t peak_states = 0;      ///< largest number of states held at once
};

/// The periodic steady state of `model` (every buffer periodic or saturated).
ChainResult solve_steady_state(const NodeModel& model, const ChainOptions& options = {});

/// The no-backlog approximation of `model` (periodic buffers only): see above.
ChainResult solve_isolated_groups(const NodeModel& model, const ChainOptions& options = {});

}  // namespace mcswarm::analysis
