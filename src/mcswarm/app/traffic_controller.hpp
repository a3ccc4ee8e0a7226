// Periodic traffic from static nodes: the application of a protocol-only experiment (`mcswarm radio`).
//
// Every node stands still and queues one message into MAC buffer b every periods[b] ticks, node i
// first at tick 1 + floor(i P / N) (P = periods[b], N nodes), so that the nodes' messages are spread
// evenly over the period. Each payload names its message: the sender (2 bytes) and the sender's
// running message number (4 bytes), little-endian, so that whoever watches the run (the radio
// experiment's observer) can follow every message from its queueing to its receptions and its
// confirmation.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mcswarm/app/controller.hpp"

namespace mcswarm {

/// Which message a traffic payload is.
struct TrafficMessageId {
  NodeId sender;
  std::uint32_t number = 0;  ///< 0, 1, ... in the order the sender queued them (all buffers together)
  friend bool operator==(const TrafficMessageId&, const TrafficMessageId&) = default;
};

[[nodiscard]] Payload encode_traffic(TrafficMessageId id);
/// Fails (Error) unless `payload` is a traffic payload.
[[nodiscard]] TrafficMessageId decode_traffic(const Payload& payload);

class TrafficController final : public SwarmController {
 public:
  /// `periods[b]` is the period of MAC buffer b, in ticks (>= 1); one entry per buffer of the MAC.
  TrafficController(std::size_t nodes, std::vector<Ticks> periods);

  void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) override;
  [[nodiscard]] std::unique_ptr<SwarmController> clone() const override {
    return std::make_unique<TrafficController>(*this);
  }

 private:
  std::vector<Ticks> periods_;
  std::vector<Tick> next_due_;         // per (node, buffer): node * buffers + buffer
  std::vector<std::uint32_t> numbers_; // per node: the next message number
};

/// Makes TrafficControllers for a run; checks that there is one period per MAC buffer.
class TrafficControllerFactory final : public ControllerFactory {
 public:
  explicit TrafficControllerFactory(std::vector<Ticks> periods) : periods_(std::move(periods)) {}
  [[nodiscard]] std::string name() const override { return "traffic"; }
  [[nodiscard]] std::unique_ptr<SwarmController> make(const ControllerContext& context) const override;

 private:
  std::vector<Ticks> periods_;
};

}  // namespace mcswarm
