// What a MAC protocol reports about itself: per-node counters, per-buffer counters, and the
// message (if any) it settled in the latest act().
//
// These are the numbers later outputs report (messages sent, confirmed and expired, time in HI),
// so every MAC fills the same structs; counters that do not apply to a protocol stay 0 (naive
// broadcast never confirms or expires anything and never leaves LO).
#pragma once

#include <cstdint>

#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/frame.hpp"

namespace mcswarm {

/// Cumulative counters of one node's MAC since the start of the run.
struct MacCounters {
  std::uint64_t payload_frames_sent = 0;  ///< frames with a payload, first sends and retransmissions
  std::uint64_t retransmissions = 0;      ///< payload frames that repeated one already sent
  std::uint64_t noop_frames_sent = 0;     ///< idle own slots (no-op frames carrying only ack bits)
  std::uint64_t messages_confirmed = 0;   ///< heads removed because enough peers acknowledged them
  std::uint64_t messages_expired = 0;     ///< heads dropped by their time-to-live
  std::uint64_t messages_flushed = 0;     ///< LO messages dropped when the node switched to HI
  std::uint64_t messages_refused = 0;     ///< queue() calls refused (LO buffer while in HI)
  std::uint64_t ticks_in_hi = 0;          ///< ticks at whose act() the node ended in HI
  std::uint64_t switches_to_hi = 0;       ///< LO -> HI mode switches
  std::uint64_t switches_to_lo = 0;       ///< HI -> LO mode switches
};

/// Cumulative counters of one buffer of one node.
struct BufferCounters {
  std::uint64_t queued = 0;     ///< messages accepted by queue()
  std::uint64_t refused = 0;    ///< messages refused by queue() (LO buffer while in HI)
  std::uint64_t confirmed = 0;  ///< messages removed as confirmed
  std::uint64_t expired = 0;    ///< messages dropped by their time-to-live
  std::uint64_t flushed = 0;    ///< messages dropped when the node switched to HI (LO buffers)
};

/// A message that left its buffer in the latest act(), confirmed or expired (at most one per tick:
/// only the sender's own slot settles its last transmission).
struct Settlement {
  enum class Outcome : std::uint8_t { kConfirmed, kExpired };

  Outcome outcome = Outcome::kConfirmed;
  BufferId buffer;
  Tick queue_tick;
  Tick settle_tick;                ///< the tick of the act() that removed it
  std::uint32_t transmissions = 0; ///< how often it was sent (1 = confirmed after its first send)
  Payload payload;
};

}  // namespace mcswarm
