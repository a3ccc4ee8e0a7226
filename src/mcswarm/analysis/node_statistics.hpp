// What one node's MAC does in the long run, as the analysis (protocol_chain.hpp) computes it and
// the Monte Carlo check (monte_carlo.hpp) measures it. "Round" = one table round of L ticks, i.e.
// one own slot of the node; rates per round divided by L are rates per tick.
#pragma once

#include <cstdint>
#include <vector>

namespace mcswarm::analysis {

struct BufferStatistics {
  bool saturated = false;          ///< always backlogged: no latencies, only throughput
  /// latency[l] = P(an offered message is confirmed exactly l ticks after it was queued). Sums to
  /// `confirmed`. Empty for a saturated buffer.
  std::vector<double> latency;
  double offered_per_round = 0.0;  ///< messages offered (queued, or refused as LO in HI) per round
  double confirmed = 0.0;          ///< fractions of the offered messages (0 for a saturated buffer)
  double expired = 0.0;
  double flushed = 0.0;
  double refused = 0.0;
  double confirmed_per_round = 0.0;  ///< confirmations per round (saturated buffers too)
  double expired_per_round = 0.0;

  /// P(an offered message is confirmed within `deadline` ticks of queueing).
  [[nodiscard]] double confirmed_within(std::int64_t deadline) const;
  /// P(late, expired, flushed or refused) = 1 - confirmed_within(deadline); 1 for a saturated buffer.
  [[nodiscard]] double miss_probability(std::int64_t deadline) const;
};

struct NodeStatistics {
  std::vector<BufferStatistics> buffers;   ///< in priority order
  double hi_fraction = 0.0;                ///< rounds (= ticks) in HI after the own slot's act
  double switches_to_hi_per_round = 0.0;   ///< LO -> HI switches per own slot
  double switches_to_lo_per_round = 0.0;
  double idle_fraction = 0.0;              ///< own slots with nothing to send (a no-op frame)
  double failed_per_round = 0.0;           ///< own-slot evaluations that found the last frame unconfirmed
};

}  // namespace mcswarm::analysis
