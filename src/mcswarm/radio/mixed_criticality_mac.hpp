// The paper's MAC protocol: mixed-criticality broadcast over TDMA with delayed acknowledgements
// (the reference's "protocol1", sections 3.1-3.7 of the reference behaviour).
//
// What it is for: the MAC itself notices that the network can no longer deliver its traffic and
// says so to the application by switching from LO to HI criticality. The application reads the
// level (criticality(), last_hi_tick()) and adapts, e.g. by pulling the swarm together.
//
// How it works, per node:
//
//  * Buffers in priority order (first = highest), each LO or HI, with a time-to-live and a number
//    of acknowledgements (distinct peers) a message needs. In each own slot the node sends the
//    head of the first non-empty buffer allowed in the current mode (HI buffers always, LO buffers
//    only in LO), or, if there is none, a no-op frame.
//  * Delayed acks: bit j of `pending_acks` means "in the most recent tick of slot j I received a
//    payload frame". Every node clears bit (t - 1) mod L at the start of every tick, and sets it
//    when a payload frame arrives in that tick. Every frame it sends, payload or no-op, carries
//    these bits. A node that receives a frame with one of its own slots' bits set adds the frame's
//    sender to the ack set of the buffer it sent from last. A confirmation from peer i therefore
//    needs two successful links: j -> i in j's slot and i -> j in i's slot within the next table
//    round. Ack sets are cleared only when the head leaves, so acks accumulate across
//    retransmissions of the same head. No-op frames carry acks but are never acknowledged.
//  * Settling, at each own slot, before choosing what to send: if the last payload sent has at
//    least target_acks acks it is confirmed and removed (lazily, one table round after it was sent;
//    the next head goes out in the same slot). Otherwise the transmission failed: `failed` += 1.
//  * The switch to HI: in LO, when failed > a + b * busy (reference a = 5, b = 0.5), where `busy`
//    counts payload transmissions in the current busy period. On the switch every LO buffer is
//    emptied, and while in HI LO messages are refused at queue(). With every transmission failing
//    the switch comes at the 12th own slot of a busy period (11 failures > 5 + 11/2).
//  * Expiry: after a failed evaluation, if the node is in HI (`ExpiryPolicy::kHiOnly`, the
//    reference code) or in any mode (`kAlways`, the paper's wording), the head of the buffer just
//    sent is dropped if it has been queued for at least its TTL. At most one message expires per
//    own slot, and a head older than its TTL is still sent once before it can expire.
//  * An idle own slot (nothing to send) ends the busy period: busy = failed = 0, and a node in HI
//    returns to LO. Successes reset nothing.
//
// Departure from the reference: with several own slots, an ack can arrive while no payload is
// outstanding (the reference throws "unexpected ack"); here it is ignored. With one own slot per
// node, as in the paper, this cannot happen.
//
// Per-tick calls follow the tick order of section 1.2: act(t) in the act phase, then (after the
// medium) receive(t, ...), then any number of queue(..., t). None of them allocates once a buffer
// has reached its high-water mark (see PayloadQueue).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/bit_field.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_counters.hpp"
#include "mcswarm/radio/payload_queue.hpp"
#include "mcswarm/radio/slot_table.hpp"

namespace mcswarm {

/// When a head's time-to-live is enforced.
enum class ExpiryPolicy : std::uint8_t {
  kHiOnly,  ///< only in HI mode: the reference code, which produced the paper's figures
  kAlways,  ///< in LO and HI: the paper's wording ("retried for a maximum of 0.8 s")
};

std::string_view to_string(ExpiryPolicy policy);
/// "hi-only" or "always"; anything else is an Error naming `key_path`.
ExpiryPolicy parse_expiry_policy(std::string_view text, std::string_view key_path);

/// One buffer of the mixed-criticality MAC.
struct BufferSettings {
  std::string name;                            ///< unique; what the application queues into
  Criticality criticality = Criticality::kLo;  ///< LO buffers are emptied and refused in HI
  std::optional<Ticks> ttl;                    ///< time-to-live from queueing; nullopt = never (TOML: ttl_ticks)
  std::uint32_t target_acks = 1;               ///< distinct peers that must acknowledge a message
};

/// The paper's buffers for 10 robots: position (HI, TTL 80 ticks, 9 acks), then coverage (HI,
/// never expires, 9 acks).
std::vector<BufferSettings> paper_buffers();

class MixedCriticalityMac;

struct MixedCriticalitySettings {
  using Protocol = MixedCriticalityMac;

  SlotTable slot_table;                               ///< empty: one slot per node (node i owns slot i of N)
  std::vector<BufferSettings> buffers = paper_buffers();  ///< in priority order, first = highest
  double threshold_a = 5.0;  ///< switch to HI when failed > a + b * busy (TOML: switch_threshold_a)
  double threshold_b = 0.5;  ///< failures allowed per payload transmission (TOML: switch_threshold_b)
  ExpiryPolicy expiry = ExpiryPolicy::kHiOnly;        ///< when TTLs are enforced

  /// Throws Error naming the key, e.g. "radio.mac.buffers[1].target_acks must be >= 1". Needs the
  /// node count (2..kMaxRadioNodes) to check the slot table and that target_acks does not exceed
  /// the number of peers.
  void validate(std::size_t node_count, std::string_view key_path = "radio.mac") const;
};

class MixedCriticalityMac {
 public:
  static constexpr std::string_view kName = "mixed-criticality";

  /// Node `self` of `node_count`. Validates `settings` (throws Error).
  MixedCriticalityMac(NodeId self, std::size_t node_count, const MixedCriticalitySettings& settings);

  /// The buffer called `name`; an unknown name is an Error listing the known ones.
  [[nodiscard]] BufferId buffer_id(std::string_view name) const;
  [[nodiscard]] std::size_t buffer_count() const { return buffers_.size(); }
  [[nodiscard]] const BufferSettings& buffer_settings(BufferId buffer) const { return get(buffer).settings; }
  [[nodiscard]] std::string_view buffer_name(BufferId buffer) const { return get(buffer).settings.name; }

  /// Appends a message (non-empty payload) to `buffer`, queued at tick `now`. Returns false, and
  /// keeps nothing, if the buffer is LO and the node is in HI.
  bool queue(BufferId buffer, const Payload& payload, Tick now);

  /// Act phase of tick t: updates the pending-ack bit of this slot; in an own slot settles the
  /// last transmission and returns the frame to send (payload or no-op); otherwise nothing.
  [[nodiscard]] std::optional<Frame> act(Tick t);

  /// Sense phase of tick t: takes acks from the received frame and returns its payload, if any.
  [[nodiscard]] std::optional<ReceivedMessage> receive(Tick t, const Reception& reception);

  [[nodiscard]] Criticality criticality() const { return mode_; }
  /// The last tick at which, after act(), the node was in HI; nullopt if it never was.
  [[nodiscard]] std::optional<Tick> last_hi_tick() const { return last_hi_tick_; }
  [[nodiscard]] const MacCounters& counters() const { return counters_; }
  [[nodiscard]] const BufferCounters& buffer_counters(BufferId buffer) const { return get(buffer).counters; }
  /// The message the latest act() removed as confirmed or expired, if any.
  [[nodiscard]] const std::optional<Settlement>& last_settlement() const { return last_settlement_; }

  // Protocol state, for tests, traces and researchers.
  [[nodiscard]] NodeId id() const { return self_; }
  [[nodiscard]] std::uint32_t busy() const { return busy_; }      ///< payload sends in this busy period
  [[nodiscard]] std::uint32_t failed() const { return failed_; }  ///< failed evaluations in this busy period
  [[nodiscard]] const SlotBits& pending_acks() const { return pending_acks_; }
  [[nodiscard]] std::size_t queue_length(BufferId buffer) const { return get(buffer).queue.size(); }
  [[nodiscard]] std::size_t queued_messages() const;
  /// Peers that have acknowledged the head of `buffer` so far.
  [[nodiscard]] std::size_t head_acks(BufferId buffer) const { return get(buffer).acked_by.count(); }

 private:
  struct Buffer {
    BufferSettings settings;
    PayloadQueue queue;
    BitField acked_by;                     // peers that acked the current head, one bit per node
    std::uint32_t head_transmissions = 0;  // sends of the current head so far
    BufferCounters counters{};
  };

  MixedCriticalityMac(NodeId self, std::size_t node_count, const MixedCriticalitySettings& settings,
                      const SlotTable& table);
  [[nodiscard]] const Buffer& get(BufferId buffer) const;
  [[nodiscard]] Buffer& get(BufferId buffer);
  void settle_last_transmission(Tick t);
  void remove_head(Buffer& buffer, BufferId id, Settlement::Outcome outcome, Tick t);
  void switch_to_hi();
  void count_tick_in_hi(Tick t);
  [[nodiscard]] Frame select_frame(Tick t);

  NodeId self_;
  SlotClock clock_;
  SlotBits own_slots_;
  double threshold_a_;
  double threshold_b_;
  ExpiryPolicy expiry_;
  std::vector<Buffer> buffers_;

  Criticality mode_ = Criticality::kLo;
  SlotBits pending_acks_;
  std::optional<BufferId> tx_buffer_;  // buffer whose head went out in the last own slot
  std::uint32_t busy_ = 0;
  std::uint32_t failed_ = 0;
  std::optional<Tick> last_hi_tick_;
  std::optional<Settlement> last_settlement_;
  MacCounters counters_;
};

}  // namespace mcswarm
