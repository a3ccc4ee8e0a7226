// Flooding in the Glossy / LWB style: the alternative the paper cites, for comparison.
//
// Time is cut into rounds of one slot (one tick, 10 ms); each round carries exactly one flood,
// initiated by the round's owner in the slot table (by default node i owns round i of N, as in the
// paper's TDMA). The initiator sends the head of its first non-empty buffer (buffers in priority
// order, each a FIFO); every other node relays it within the same round with synchronous
// transmissions, so the message crosses several hops in one tick. How a flood spreads (each node
// transmits `transmissions` times, within `relay_steps` steps, and concurrent relays interfere
// constructively with a stated probability) is the medium's part: slot_medium.hpp states the model
// and frame.hpp's FloodShape carries these settings.
//
// As in Glossy and LWB there are no acknowledgements: the sender never learns who got a flood, so
// nothing is confirmed or expires and the node stays in LO. Redundancy comes from the relays, and
// optionally from flooding every message `repeats` more times in later rounds. An own round with
// nothing queued carries no flood. Every node relays every flood (an always-on relay, as in Glossy;
// relaying costs the MAC nothing here). Receivers hand each flood's payload to the application,
// copies of a repeated message included.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_counters.hpp"
#include "mcswarm/radio/ring_queue.hpp"
#include "mcswarm/radio/slot_table.hpp"

namespace mcswarm {

class FloodingMac;

struct FloodingSettings {
  using Protocol = FloodingMac;

  SlotTable slot_table{};  ///< empty: one round per node in turn (node i initiates in slot i of N)
  std::vector<std::string> buffers = {"position", "coverage"};  ///< names, in priority order; each its own FIFO
  std::uint32_t repeats = 0;        ///< extra floods of every message, 0..1000
  std::uint32_t transmissions = 3;  ///< N: transmissions of each node per flood, 1..100 (Glossy's N_TX)
  std::uint32_t relay_steps = 8;    ///< synchronous transmission steps in a round, 1..200 (about 1 ms each for 32 bytes)
  double alignment = 0.95;          ///< c: chance that one more concurrent relay stays constructive, in [0, 1]

  /// Throws Error naming the key, e.g. "radio.mac.relay_steps must be 1..200".
  void validate(std::size_t node_count, std::string_view key_path = "radio.mac") const;
  /// The flood shape these settings give every frame.
  [[nodiscard]] FloodShape shape() const;
};

class FloodingMac {
 public:
  static constexpr std::string_view kName = "flooding";

  /// Node `self` of `node_count`. Validates `settings` (throws Error).
  FloodingMac(NodeId self, std::size_t node_count, const FloodingSettings& settings);

  [[nodiscard]] BufferId buffer_id(std::string_view name) const;
  [[nodiscard]] std::size_t buffer_count() const { return buffers_.size(); }
  [[nodiscard]] std::string_view buffer_name(BufferId buffer) const { return get(buffer).name; }

  /// Appends repeats + 1 copies of the message to the buffer. Always accepted.
  bool queue(BufferId buffer, const Payload& payload, Tick now);
  /// In an own round, the head copy of the first non-empty buffer as a flood (and it leaves the
  /// buffer: a flood always goes out); otherwise nothing.
  [[nodiscard]] std::optional<Frame> act(Tick t);
  /// The payload of the flood received this tick, if any.
  [[nodiscard]] std::optional<ReceivedMessage> receive(Tick t, const Reception& reception);

  [[nodiscard]] Criticality criticality() const { return Criticality::kLo; }
  [[nodiscard]] std::optional<Tick> last_hi_tick() const { return std::nullopt; }
  [[nodiscard]] const MacCounters& counters() const { return counters_; }
  [[nodiscard]] const BufferCounters& buffer_counters(BufferId buffer) const { return get(buffer).counters; }
  /// Always nothing: without acks no message is ever confirmed, and nothing expires.
  [[nodiscard]] const std::optional<Settlement>& last_settlement() const { return no_settlement_; }

  [[nodiscard]] NodeId id() const { return self_; }
  [[nodiscard]] std::size_t queue_length(BufferId buffer) const { return get(buffer).queue.size(); }
  [[nodiscard]] std::size_t queued_messages() const;

 private:
  struct Copy {
    Payload payload;
    Tick queue_tick;
    bool repeat = false;  // not the first copy of its message
  };
  struct Buffer {
    std::string name;
    RingQueue<Copy> queue{64};
    BufferCounters counters{};
  };

  [[nodiscard]] const Buffer& get(BufferId buffer) const;
  [[nodiscard]] Buffer& get(BufferId buffer);

  NodeId self_;
  SlotClock clock_;
  SlotBits own_slots_;
  std::uint32_t repeats_;
  FloodShape shape_;
  std::vector<Buffer> buffers_;
  MacCounters counters_;
  std::optional<Settlement> no_settlement_;
};

}  // namespace mcswarm
