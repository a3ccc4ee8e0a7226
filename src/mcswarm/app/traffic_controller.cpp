#include "mcswarm/app/traffic_controller.hpp"

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

constexpr std::uint8_t kTrafficPayloadSize = 6;

}  // namespace

Payload encode_traffic(TrafficMessageId id) {
  Payload payload;
  payload.size = kTrafficPayloadSize;
  const std::uint16_t sender = id.sender.value();
  payload.bytes[0] = static_cast<std::uint8_t>(sender);
  payload.bytes[1] = static_cast<std::uint8_t>(sender >> 8);
  for (std::size_t i = 0; i < 4; ++i) payload.bytes[2 + i] = static_cast<std::uint8_t>(id.number >> (8 * i));
  return payload;
}

TrafficMessageId decode_traffic(const Payload& payload) {
  if (payload.size != kTrafficPayloadSize) fail("a traffic payload has {} bytes, not {}", kTrafficPayloadSize, payload.size);
  TrafficMessageId id;
  id.sender = NodeId(static_cast<std::uint16_t>(payload.bytes[0] | (payload.bytes[1] << 8)));
  for (std::size_t i = 0; i < 4; ++i) id.number |= static_cast<std::uint32_t>(payload.bytes[2 + i]) << (8 * i);
  return id;
}

TrafficController::TrafficController(std::size_t nodes, std::vector<Ticks> periods)
    : periods_(std::move(periods)), next_due_(nodes * periods_.size()), numbers_(nodes, 0) {
  const auto n = static_cast<std::int64_t>(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    for (std::size_t b = 0; b < periods_.size(); ++b) {
      MCSWARM_ASSERT(periods_[b].count() >= 1, "traffic periods are at least one tick");
      next_due_[i * periods_.size() + b] = Tick(1 + static_cast<std::int64_t>(i) * periods_[b].count() / n);
    }
  }
}

void TrafficController::step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) {
  const std::size_t buffers = periods_.size();
  for (std::size_t i = 0; i < perceptions.size(); ++i) {
    const Tick now = perceptions[i].now;
    for (std::size_t b = 0; b < buffers; ++b) {
      Tick& due = next_due_[i * buffers + b];
      if (due != now) continue;
      due += periods_[b];
      const TrafficMessageId id{NodeId(static_cast<std::uint16_t>(i)), numbers_[i]++};
      outputs[i].messages.push(BufferId(static_cast<BufferId::rep_type>(b)), encode_traffic(id));
    }
  }
}

std::unique_ptr<SwarmController> TrafficControllerFactory::make(const ControllerContext& context) const {
  if (periods_.size() != context.mac.buffer_count()) {
    fail("traffic: {} periods for {} MAC buffers (one period per buffer)", periods_.size(), context.mac.buffer_count());
  }
  for (std::size_t b = 0; b < periods_.size(); ++b) {
    if (periods_[b].count() < 1) fail("traffic: buffer {} has period {} ticks; it must be >= 1", b, periods_[b].count());
  }
  return std::make_unique<TrafficController>(context.robots.size(), periods_);
}

}  // namespace mcswarm
