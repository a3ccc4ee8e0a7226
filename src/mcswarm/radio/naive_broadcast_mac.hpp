// Naive broadcast: the baseline MAC the earlier paper (Signer & Gray, WMC 2022) compared against
// (the reference's "naive_broadcast", section 3.8 of the reference behaviour).
//
// No slots, no acknowledgements, no criticality: every queued message is put into one FIFO as
// `repeats` + 1 copies, and the node offers the head in every tick in which the FIFO is not empty.
// It listens before it talks: the medium holds the frame back if the node's receiver already heard
// a lower-id sender in that tick (clear-channel assessment), and the head leaves the FIFO only once
// it has actually gone out. Redundancy (the repeats) is the only defence against losses, and the
// sender never learns whether anybody heard it; the node stays in LO for ever.
//
// Buffer names exist only so that applications written for the mixed-criticality MAC can queue by
// the same names; every buffer feeds the same FIFO, and frames carry the buffer id for statistics.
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

namespace mcswarm {

class NaiveBroadcastMac;

struct NaiveBroadcastSettings {
  using Protocol = NaiveBroadcastMac;

  std::uint32_t repeats = 3;  ///< extra copies of every message (numRepeats; 3 in the flocking experiment, 13 in the circle one)
  std::vector<std::string> buffers = {"position", "coverage"};  ///< names accepted by queue(); all share one FIFO

  /// Throws Error naming the key, e.g. "radio.mac.buffers[1] \"position\" is used twice". (Any
  /// number of nodes can share the FIFO-per-node protocol, so `node_count` is not checked.)
  void validate(std::size_t node_count, std::string_view key_path = "radio.mac") const;
};

class NaiveBroadcastMac {
 public:
  static constexpr std::string_view kName = "naive-broadcast";

  /// Node `self` of `node_count`. Validates `settings` (throws Error).
  NaiveBroadcastMac(NodeId self, std::size_t node_count, const NaiveBroadcastSettings& settings);

  [[nodiscard]] BufferId buffer_id(std::string_view name) const;
  [[nodiscard]] std::size_t buffer_count() const { return names_.size(); }
  [[nodiscard]] std::string_view buffer_name(BufferId buffer) const;

  /// Appends repeats + 1 copies of the message to the FIFO. Always accepted.
  bool queue(BufferId buffer, const Payload& payload, Tick now);
  /// The head of the FIFO, if any, marked for clear-channel assessment.
  [[nodiscard]] std::optional<Frame> act(Tick t);
  /// Drops the head if the medium sent it, and returns the payload received, if any.
  [[nodiscard]] std::optional<ReceivedMessage> receive(Tick t, const Reception& reception);

  [[nodiscard]] Criticality criticality() const { return Criticality::kLo; }
  [[nodiscard]] std::optional<Tick> last_hi_tick() const { return std::nullopt; }
  [[nodiscard]] const MacCounters& counters() const { return counters_; }
  [[nodiscard]] const BufferCounters& buffer_counters(BufferId buffer) const;
  /// Always nothing: without acks no message is ever confirmed, and nothing expires.
  [[nodiscard]] const std::optional<Settlement>& last_settlement() const { return no_settlement_; }

  [[nodiscard]] NodeId id() const { return self_; }
  /// Copies waiting in the FIFO.
  [[nodiscard]] std::size_t queued_messages() const { return fifo_.size(); }

 private:
  struct Copy {
    Payload payload;
    BufferId buffer;
    Tick queue_tick;
    bool repeat = false;  // not the first copy of its message
  };

  NodeId self_;
  std::uint32_t repeats_;
  std::vector<std::string> names_;
  std::vector<BufferCounters> buffer_counters_;
  RingQueue<Copy> fifo_;
  MacCounters counters_;
  std::optional<Settlement> no_settlement_;
};

}  // namespace mcswarm
