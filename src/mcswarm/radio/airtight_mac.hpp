// AirTight's point-to-point MAC with its analytic fault-model switch: the protocol the paper's MAC
// descends from (Harbin et al.; the reference's "airtight" variant, section 3.8 of the reference
// behaviour), for comparison.
//
// Every buffer has a recipient; frames are unicast in the node's TDMA slots and acknowledged at the
// MAC level (the medium's second keyed draw, slot_medium.hpp); the ack is checked in the tick right
// after sending. Criticality switches come from a fault model computed ahead of time rather than
// from the paper's a + b * busy threshold:
//
//  * FaultModel(n, level) = the smallest m with P[Binomial(n, 1 - p^2) <= m] >= confidence: at most
//    m of n transmissions fail, with the stated confidence, if every link (data and ack) has PDR p.
//    The reference's values are p = 0.9632 (its older PDR law, 0.99 / (1 + ((d - 1.5) / 3)^2), at
//    2 m) with confidence 0.999 for LO, and p = 0.792 (the same law at 3 m) with 0.99999 for HI;
//    the HI value is the larger of the HI and LO ones.
//  * In LO, a failed transmission (no ack) with failed > FaultModel(busy, LO) switches the node to
//    HI: every LO buffer is emptied, and LO messages are refused while in HI. In HI, a failed
//    transmission with failed > FaultModel(busy, HI) drops the head if it is at least R_HI old (its
//    response time in HI). An idle own slot (nothing eligible to send) ends the busy period: busy =
//    failed = 0, and HI returns to LO. `busy` counts transmissions in the busy period, `failed`
//    those that were not acknowledged; a success removes the head and resets nothing.
//  * Release jitter control: a message queued at tick `now` gets queue time max(next, now), and
//    next moves to that queue time + the buffer's period; a head is sent only once its queue time
//    has come, so a buffer never releases more than one message per period.
//  * Response times from the AirTight analysis, at construction: the supply S(x) = 1 + ceil(x / m)
//    * L ticks (m own slots in a table of L) gives x slots; buffer i with c_i unicast copies per
//    message needs the least fixed point of
//        LO: x = c_i + FaultModel(x, LO) + sum_{k < i} c_k ceil(S(x) / T_k)
//        HI: x = c_i + FaultModel(x, HI) + sum_{k < i, HI} c_k ceil(S(x) / T_k)
//                                        + sum_{k < i, LO} c_k ceil(R_LO,i / T_k)
//    (T_k the periods), R = S(x). As in the reference the iteration gives up ("unschedulable", an
//    Error naming the buffer) once x exceeds the buffer's period. c_i = 1 in the reference; here
//    it is the number of recipients below.
//
// The explorer sends to each neighbour: a buffer's recipient is one node or, by default, every
// other node, and queue() expands each message into one unicast copy per recipient (ascending node
// id, the node itself left out), one after the other in the buffer's FIFO, all with the message's
// queue time. Each copy is a message of its own to the MAC: it is sent, acknowledged, retried and
// dropped on its own, and the buffer counters count copies. The analysis accounts for the copies
// (c_i = N - 1 for a buffer to every peer). Receivers hand over only frames addressed to them;
// a copy whose ack was lost is sent again and arrives twice (the application copes, as with the
// paper's MAC). Not modelled: the reference's multi-hop forwarding (fwdFrom / fwdBuffer).
//
// Per-tick calls follow the tick order of section 1.2: act(t), the medium, receive(t, ...), queue.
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

/// FaultModel(n) for one criticality level: the number of failures out of n transmissions that is
/// exceeded with probability at most 1 - confidence when each fails with probability 1 - p^2.
/// Asked for n that only grows (within a busy period), it costs O(1) per step of n: it keeps
/// P[Binomial(n, f) > m] and the binomial probability at m, and updates them by their ratios
/// (no factorials, no underflow); asked for a smaller n, it starts again from n = 0.
class BinomialFaultModel {
 public:
  /// p in (0, 1], confidence in (0, 1).
  BinomialFaultModel(double assumed_pdr, double confidence);
  [[nodiscard]] std::uint32_t max_failures(std::uint32_t transmissions);

 private:
  void restart();
  double fail_;        // f = 1 - p^2
  double tail_limit_;  // 1 - confidence
  std::uint32_t n_ = 0;
  std::uint32_t m_ = 0;
  double tail_ = 0.0;  // P[Binomial(n, f) > m]
  double pmf_ = 1.0;   // P[Binomial(n, f) = m]
};

/// One buffer (flow) of the AirTight MAC.
struct AirTightBufferSettings {
  std::string name;                            ///< unique; what the application queues into
  Criticality criticality = Criticality::kLo;  ///< LO buffers are emptied and refused in HI
  Ticks period{100};                           ///< ticks >= 1: release spacing and the analysis' period (TOML: period_ticks)
  std::optional<NodeId> recipient;             ///< one node, or nullopt: every other node (TOML: recipient = index or "all")
};

/// The explorer's two buffers for AirTight: position (HI, period 300 ticks) and coverage (HI,
/// period 100 ticks), both to every peer. The longest periods the analysis needs for 10 nodes are
/// far apart from what the explorer queues: every message becomes 9 unicasts.
std::vector<AirTightBufferSettings> airtight_explorer_buffers();

class AirTightMac;

struct AirTightSettings {
  using Protocol = AirTightMac;

  SlotTable slot_table{};  ///< empty: one slot per node (node i owns slot i of N); every node needs >= 1 own slot
  std::vector<AirTightBufferSettings> buffers = airtight_explorer_buffers();  ///< in priority order
  double lo_assumed_pdr = 0.99 / (1.0 + (0.5 / 3.0) * (0.5 / 3.0));  ///< p of FaultModel(., LO), in (0, 1]: 0.9632
  double lo_confidence = 0.999;      ///< confidence of FaultModel(., LO), in (0, 1)
  double hi_assumed_pdr = 0.792;     ///< p of FaultModel(., HI), in (0, 1]: 0.99 / (1 + 0.5^2)
  double hi_confidence = 0.99999;    ///< confidence of FaultModel(., HI), in (0, 1)

  /// Throws Error naming the key, e.g. "radio.mac.buffers[1].period_ticks must be >= 1", and runs
  /// the analysis for every node (an unschedulable buffer is an Error naming it and the node).
  void validate(std::size_t node_count, std::string_view key_path = "radio.mac") const;
};

/// A buffer's response times from the analysis, in ticks (for buffers the node sends nothing
/// into, 0); R_HI only for HI buffers.
struct AirTightResponseTimes {
  Ticks lo{0};
  std::optional<Ticks> hi{};
  friend bool operator==(const AirTightResponseTimes&, const AirTightResponseTimes&) = default;
};

/// The analysis for node `self` of `node_count` (settings validated apart from schedulability).
/// Throws Error naming the buffer if one is unschedulable.
std::vector<AirTightResponseTimes> airtight_response_times(const AirTightSettings& settings, NodeId self,
                                                           std::size_t node_count, std::string_view key_path = "radio.mac");

class AirTightMac {
 public:
  static constexpr std::string_view kName = "airtight";

  /// Node `self` of `node_count`. Validates `settings` and runs the analysis (throws Error).
  AirTightMac(NodeId self, std::size_t node_count, const AirTightSettings& settings);

  [[nodiscard]] BufferId buffer_id(std::string_view name) const;
  [[nodiscard]] std::size_t buffer_count() const { return buffers_.size(); }
  [[nodiscard]] std::string_view buffer_name(BufferId buffer) const { return get(buffer).settings.name; }

  /// Queues one unicast copy of the message per recipient (none for a buffer whose only recipient
  /// is this node). Returns false, keeping nothing, if the buffer is LO and the node is in HI.
  bool queue(BufferId buffer, const Payload& payload, Tick now);
  /// Act phase: settles the previous tick's transmission by its ack; in an own slot returns the
  /// head copy of the first eligible buffer, unicast to its recipient (or nothing if idle).
  [[nodiscard]] std::optional<Frame> act(Tick t);
  /// Sense phase: records the ack of this tick's transmission; returns the payload of a frame
  /// addressed to this node, if any.
  [[nodiscard]] std::optional<ReceivedMessage> receive(Tick t, const Reception& reception);

  [[nodiscard]] Criticality criticality() const { return mode_; }
  [[nodiscard]] std::optional<Tick> last_hi_tick() const { return last_hi_tick_; }
  [[nodiscard]] const MacCounters& counters() const { return counters_; }
  [[nodiscard]] const BufferCounters& buffer_counters(BufferId buffer) const { return get(buffer).counters; }
  [[nodiscard]] const std::optional<Settlement>& last_settlement() const { return last_settlement_; }

  // Protocol state, for tests, traces and researchers.
  [[nodiscard]] NodeId id() const { return self_; }
  [[nodiscard]] std::uint32_t busy() const { return busy_; }
  [[nodiscard]] std::uint32_t failed() const { return failed_; }
  [[nodiscard]] std::size_t queue_length(BufferId buffer) const { return get(buffer).queue.size(); }
  [[nodiscard]] std::size_t queued_messages() const;
  [[nodiscard]] const AirTightResponseTimes& response_times(BufferId buffer) const { return get(buffer).response; }

 private:
  struct Copy {
    Payload payload;
    Tick queue_tick;
    NodeId recipient;
    std::uint32_t transmissions = 0;
  };
  struct Buffer {
    AirTightBufferSettings settings;
    AirTightResponseTimes response;
    RingQueue<Copy> queue{64};
    Tick next_release{0};
    BufferCounters counters{};
  };

  [[nodiscard]] const Buffer& get(BufferId buffer) const;
  [[nodiscard]] Buffer& get(BufferId buffer);
  void settle_last_transmission(Tick t);
  void remove_head(Buffer& buffer, BufferId id, Settlement::Outcome outcome, Tick t);
  void switch_to_hi();
  [[nodiscard]] std::uint32_t hi_fault_bound(std::uint32_t transmissions);
  void count_tick_in_hi(Tick t);

  NodeId self_;
  std::size_t node_count_;
  SlotClock clock_;
  SlotBits own_slots_;
  std::vector<Buffer> buffers_;
  BinomialFaultModel lo_faults_;
  BinomialFaultModel hi_faults_;

  Criticality mode_ = Criticality::kLo;
  std::optional<BufferId> tx_buffer_;  // buffer whose head went out in the previous tick
  bool tx_acked_ = false;              // whether that transmission's ack came back
  std::uint32_t busy_ = 0;
  std::uint32_t failed_ = 0;
  std::optional<Tick> last_hi_tick_;
  std::optional<Settlement> last_settlement_;
  MacCounters counters_;
};

}  // namespace mcswarm
