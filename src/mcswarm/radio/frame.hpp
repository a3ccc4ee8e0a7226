// What goes over the air in one slot, and what a node's radio hands back after the medium ran.
//
// A `Frame` is the reference's protocol1 frame (section 2.1) as a plain value: sender, opaque
// payload (empty = a no-op frame), the buffer it came from, the tick it was queued, and the
// delayed-ack bits (bit j = "in the most recent tick of slot j I received a payload frame").
// Broadcast is the only addressing mode the MACs here use, so there is no receiver field. The
// reference's no-op frame has a blank buffer name and queue time 0; here it has buffer 0 and
// tick 0, and is recognised by its empty payload.
//
// `clear_channel_assessment` is set by MACs that listen before they talk (naive broadcast): the
// medium then sends the frame only if the sender's own receiver has heard nothing from a lower-id
// sender in the same tick (section 2.3). Whether a frame went out comes back in `Reception`.
#pragma once

#include <cstdint>
#include <optional>

#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/payload.hpp"
#include "mcswarm/radio/slot_table.hpp"

namespace mcswarm {

/// A MAC buffer, by its position in the configured buffer list (0 = highest priority).
using BufferId = StrongId<struct BufferIdTag, std::uint8_t>;

struct Frame {
  NodeId sender{};
  Payload payload{};   ///< empty: a no-op frame (sent only to carry the ack bits)
  BufferId buffer{};   ///< buffer the payload was queued in (0 for a no-op frame)
  Tick queue_tick{};   ///< tick the payload was queued (0 for a no-op frame)
  SlotBits acks{};     ///< delayed-ack bits, one per slot of the table
  bool clear_channel_assessment = false;  ///< send only if the channel is clear (see above)

  [[nodiscard]] bool is_noop() const { return payload.empty(); }
  friend bool operator==(const Frame&, const Frame&) = default;
};

/// One node's view of the medium after a tick: the single frame it received, if any, and whether
/// the frame it offered (if any) was actually sent (false only when clear-channel assessment
/// held it back).
struct Reception {
  std::optional<Frame> frame;
  bool transmitted = false;
};

/// A payload handed from the MAC to the application: at most one per node per tick.
struct ReceivedMessage {
  NodeId sender;
  BufferId buffer;
  Tick queue_tick;
  Payload payload;
};

}  // namespace mcswarm
