// A scripted network: the real MAC (radio/mixed_criticality_mac) on N nodes, tick by tick in the
// reference's phase order (act, deliver, receive, queue), with a rule that decides every
// reception. It is how the deterministic bounds (fault_model.hpp) are checked against the
// protocol itself: with the worst-case fault injector (fault_injector.hpp) as the rule, the
// victim's response times must reach the bound, and with any admissible pattern never exceed it.
//
// Only the victim queues messages: buffer b at release + m P_b for m = 0, 1, ... (in the sense
// phase). The other nodes send no-op frames, which carry their ack bits as the protocol
// requires. A receiver that hears two frames in one tick gets neither, as on the slot medium.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/mixed_criticality_mac.hpp"

namespace mcswarm::analysis {

/// Whether the frame `sender` sends in tick `t` reaches `receiver`.
using ReceptionRule = std::function<bool(Tick t, NodeId sender, NodeId receiver)>;

struct ScenarioSettings {
  std::size_t nodes = 10;
  MixedCriticalitySettings mac;   ///< the same for every node
  NodeId victim{};
  std::vector<Ticks> periods;     ///< per buffer of the victim
  Tick release{1};                ///< the victim queues one message in every buffer at this tick
  Tick end{2000};                 ///< last tick simulated
  std::int64_t window = 100;      ///< for failed_receptions_per_window
};

struct ScenarioOutcome {
  /// Per buffer, per message in queueing order: queue -> confirmation, or nullopt (expired,
  /// flushed or still queued at the end).
  std::vector<std::vector<std::optional<Ticks>>> responses;
  std::vector<BufferCounters> counters;   ///< the victim's, per buffer
  std::uint64_t switches_to_hi = 0;       ///< the victim's
  std::optional<Tick> first_hi_tick;      ///< the victim's first tick in HI
  /// Failed receptions of payload frames in the worst window of `window` slots (all senders).
  std::int64_t failed_receptions_per_window = 0;

  /// The largest confirmed response of `buffer`, or nullopt if none was confirmed.
  [[nodiscard]] std::optional<Ticks> worst_response(std::size_t buffer) const;
};

ScenarioOutcome run_scenario(const ScenarioSettings& settings, const ReceptionRule& rule);

}  // namespace mcswarm::analysis
