// What goes over the air in one slot, and what a node's radio hands back after the medium ran.
//
// A `Frame` is the reference's frame (section 2.1) as a plain value: sender, how it is addressed,
// opaque payload (empty = a no-op frame), the buffer it came from, the tick it was queued, and the
// delayed-ack bits (bit j = "in the most recent tick of slot j I received a payload frame"; only the
// mixed-criticality MAC uses them). The reference's no-op frame has a blank buffer name and queue
// time 0; here it has buffer 0 and tick 0, and is recognised by its empty payload.
//
// Addressing (the medium resolves each differently, slot_medium.hpp):
//  * broadcast: every node that decodes the frame takes it (the paper's MAC, naive broadcast);
//  * unicast to `receiver`: every node within reach may decode it (and it collides there as any
//    frame does), but only the receiver's MAC takes it; if the receiver got it, the medium makes a
//    second keyed draw for the MAC-level ack travelling back, and tells the sender (AirTight);
//  * flood: the frame is the first transmission of a Glossy flood, which every node that decodes
//    it relays within the same tick (`flood` gives the flood's shape; flooding_mac.hpp).
//
// `clear_channel_assessment` is set by MACs that listen before they talk (naive broadcast): the
// medium then sends the frame only if the sender's own receiver has heard nothing from a lower-id
// sender in the same tick (section 2.3). Whether a frame went out comes back in `Reception`.
//
// A `Reception` does not hold a copy of the frame it got: it refers to the sender's entry of the
// frames offered in that tick (at 1000 nodes a copy per receiver would be 1000 copies of a frame
// with 1024 ack bits per tick). It is valid as long as those offered frames are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/bit_field.hpp"
#include "mcswarm/radio/payload.hpp"
#include "mcswarm/radio/slot_table.hpp"

namespace mcswarm {

/// At most this many nodes share a medium: a node's set of peers (e.g. those that acknowledged a
/// message) is a BitField.
inline constexpr std::size_t kMaxRadioNodes = BitField::kCapacity;

/// A MAC buffer, by its position in the configured buffer list (0 = highest priority).
using BufferId = StrongId<struct BufferIdTag, std::uint8_t>;

enum class Addressing : std::uint8_t {
  kBroadcast,  ///< for every node that decodes it
  kUnicast,    ///< for `Frame::receiver` only, acknowledged by the receiver's MAC
  kFlood,      ///< the initiator's transmission of a flood, relayed by every node within the tick
};

/// How a flood spreads within its tick (Glossy's parameters; see slot_medium.hpp for the model).
struct FloodShape {
  std::uint8_t transmissions = 3;  ///< N: how often each node transmits the frame in the flood (>= 1)
  std::uint8_t relay_steps = 8;    ///< synchronous transmission steps that fit into the slot (>= 1)
  double alignment = 0.95;         ///< c: probability that one more concurrent transmitter stays constructive, in [0, 1]
  friend bool operator==(const FloodShape&, const FloodShape&) = default;
};

struct Frame {
  NodeId sender{};
  Addressing addressing = Addressing::kBroadcast;
  NodeId receiver{};   ///< unicast only: the node it is for
  Payload payload{};   ///< empty: a no-op frame (sent only to carry the ack bits)
  BufferId buffer{};   ///< buffer the payload was queued in (0 for a no-op frame)
  Tick queue_tick{};   ///< tick the payload was queued (0 for a no-op frame)
  SlotBits acks{};     ///< delayed-ack bits, one per slot of the table (mixed-criticality only; else empty)
  bool clear_channel_assessment = false;  ///< send only if the channel is clear (see above)
  FloodShape flood{};  ///< flood only: how it spreads

  [[nodiscard]] bool is_noop() const { return payload.empty(); }
  friend bool operator==(const Frame&, const Frame&) = default;
};

/// A reference to a frame someone else holds, with the interface of std::optional<Frame> for
/// reading (has_value, *, ->): what a Reception holds.
class FrameRef {
 public:
  constexpr FrameRef() = default;
  constexpr FrameRef(std::nullopt_t) {}  // NOLINT(google-explicit-constructor): "no frame", as for std::optional
  constexpr explicit FrameRef(const Frame& frame) : frame_(&frame) {}

  [[nodiscard]] constexpr bool has_value() const { return frame_ != nullptr; }
  constexpr explicit operator bool() const { return has_value(); }
  [[nodiscard]] constexpr const Frame& operator*() const {
    MCSWARM_ASSERT(frame_ != nullptr, "no frame to read");
    return *frame_;
  }
  [[nodiscard]] constexpr const Frame* operator->() const { return &**this; }
  [[nodiscard]] constexpr const Frame* get() const { return frame_; }
  constexpr void reset() { frame_ = nullptr; }

 private:
  const Frame* frame_ = nullptr;
};

/// One node's view of the medium after a tick: the single frame it received, if any (referring to
/// the sender's offered frame), whether the frame it offered (if any) was actually sent (false only
/// when clear-channel assessment held it back), and for a unicast frame it sent, whether the
/// receiver's MAC-level ack came back.
struct Reception {
  FrameRef frame;
  bool transmitted = false;
  bool acked = false;              ///< unicast senders: the receiver got the frame and its ack got back
  std::uint8_t flood_step = 0;     ///< flood frames: the relay step (1 = the initiator's first) in which it was decoded
};

/// After copying receptions together with the offered frames they refer to (e.g. copying a
/// simulation's state), points each reception's frame at the same sender's entry of `outgoing`.
inline void refer_receptions_to(std::span<Reception> received, std::span<const std::optional<Frame>> outgoing) {
  for (Reception& reception : received) {
    if (!reception.frame) continue;
    const std::optional<Frame>& offered = outgoing[reception.frame->sender.index()];
    MCSWARM_ASSERT(offered.has_value(), "a reception refers to a frame that was offered");
    reception.frame = FrameRef(*offered);
  }
}

/// A payload handed from the MAC to the application: at most one per node per tick.
struct ReceivedMessage {
  NodeId sender;
  BufferId buffer;
  Tick queue_tick;
  Payload payload;
};

}  // namespace mcswarm
