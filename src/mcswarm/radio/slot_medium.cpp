#include "mcswarm/radio/slot_medium.hpp"

#include <algorithm>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr std::uint8_t kNotDecoded = 0xff;

}  // namespace

SlotMedium::SlotMedium(const LinkModel& link, const LinkEnvironment& environment)
    : channel_(link.make_channel(environment)),
      seed_(environment.seed),
      heard_(environment.node_count, 0),
      pdr_(environment.node_count, 0.0),
      decoded_step_(environment.node_count, kNotDecoded),
      miss_(environment.node_count, 1.0),
      concurrent_(environment.node_count, 0) {}

SlotMedium::SlotMedium(const SlotMedium& other)
    : channel_(other.channel_->clone()),
      seed_(other.seed_),
      heard_(other.heard_),
      pdr_(other.pdr_),
      decoded_step_(other.decoded_step_),
      miss_(other.miss_),
      concurrent_(other.concurrent_),
      collisions_(other.collisions_) {}

SlotMedium& SlotMedium::operator=(const SlotMedium& other) {
  if (this != &other) *this = SlotMedium(other);
  return *this;
}

inline void SlotMedium::hear(std::size_t receiver, const Frame* frame, std::span<Reception> received) {
  heard_[receiver] = static_cast<std::uint8_t>(std::min(heard_[receiver] + 1, 2));
  if (heard_[receiver] == 1 && frame != nullptr) {
    received[receiver].frame = FrameRef(*frame);
  } else {
    received[receiver].frame.reset();
  }
}

void SlotMedium::deliver(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
                         std::span<Reception> received) {
  const std::size_t n = heard_.size();
  MCSWARM_ASSERT(outgoing.size() == n && positions.size() == n && received.size() == n,
                 "deliver() needs one entry per node in every span");
  std::fill(heard_.begin(), heard_.end(), std::uint8_t{0});
  std::fill(received.begin(), received.end(), Reception{});

  bool any_unicast = false;
  for (std::size_t s = 0; s < n; ++s) {
    if (!outgoing[s]) continue;
    const Frame& frame = *outgoing[s];
    MCSWARM_ASSERT(frame.sender.index() == s, "outgoing[i] must be a frame sent by node i");
    if (frame.clear_channel_assessment && heard_[s] > 0) continue;
    received[s].transmitted = true;
    hear(s, nullptr, received);  // the sender's own receiver holds its own frame (half duplex, see header)
    if (frame.addressing == Addressing::kFlood) {
      spread_flood(t, frame, positions, received);
      continue;
    }
    any_unicast = any_unicast || frame.addressing == Addressing::kUnicast;
    channel_->delivery_probabilities(t, frame.sender, positions, pdr_);
    const std::uint64_t key_prefix =
        stream_key_prefix(seed_, StreamKind::kLinkDelivery, static_cast<std::uint64_t>(t.count()), s);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == s) continue;
      const double pdr = pdr_[r];
      // A PDR of 0 or 1 decides without a draw; skipping it shifts nothing, since draws are keyed.
      if (pdr <= 0.0) continue;
      if (pdr < 1.0 && counter_uniform(stream_key_from_prefix(key_prefix, r)) >= pdr) continue;
      hear(r, &frame, received);
    }
  }
  if (any_unicast) draw_unicast_acks(t, outgoing, positions, received);
  collisions_ += static_cast<std::uint64_t>(std::count(heard_.begin(), heard_.end(), std::uint8_t{2}));
}

void SlotMedium::draw_unicast_acks(Tick t, std::span<const std::optional<Frame>> outgoing,
                                   std::span<const Vec2> positions, std::span<Reception> received) {
  for (std::size_t s = 0; s < outgoing.size(); ++s) {
    if (!outgoing[s] || outgoing[s]->addressing != Addressing::kUnicast || !received[s].transmitted) continue;
    const Frame& frame = *outgoing[s];
    const std::size_t r = frame.receiver.index();
    MCSWARM_ASSERT(r < outgoing.size() && r != s, "a unicast frame is for another node on the medium");
    if (received[r].frame.get() != &frame) continue;  // lost, or lost in a collision
    const double pdr = channel_->delivery_probability(t, frame.receiver, frame.sender, positions);
    if (pdr <= 0.0) continue;
    received[s].acked =
        pdr >= 1.0 ||
        counter_uniform(stream_key(seed_, StreamKind::kUnicastAck, static_cast<std::uint64_t>(t.count()), s, r)) < pdr;
  }
}

void SlotMedium::spread_flood(Tick t, const Frame& frame, std::span<const Vec2> positions,
                              std::span<Reception> received) {
  const std::size_t n = heard_.size();
  const FloodShape& shape = frame.flood;
  MCSWARM_ASSERT(shape.transmissions >= 1 && shape.relay_steps >= 1, "a flood has at least one transmission and step");
  const std::size_t initiator = frame.sender.index();
  std::fill(decoded_step_.begin(), decoded_step_.end(), kNotDecoded);
  decoded_step_[initiator] = 0;
  // A node that decoded in step h transmits in steps h + 1, h + 3, ..., h + 2 N - 1.
  const auto transmits_in = [&](std::size_t node, std::size_t step) {
    const std::uint8_t h = decoded_step_[node];
    if (h == kNotDecoded || step <= h) return false;
    const std::size_t since = step - h;
    return since % 2 == 1 && since < 2 * static_cast<std::size_t>(shape.transmissions);
  };
  const std::uint64_t key_prefix = stream_key_prefix(seed_, StreamKind::kFloodReception,
                                                     static_cast<std::uint64_t>(t.count()), initiator);
  std::size_t last_transmission_step = 2 * static_cast<std::size_t>(shape.transmissions) - 1;
  for (std::size_t step = 1; step <= shape.relay_steps && step <= last_transmission_step; ++step) {
    std::fill(miss_.begin(), miss_.end(), 1.0);
    std::fill(concurrent_.begin(), concurrent_.end(), std::uint16_t{0});
    for (std::size_t j = 0; j < n; ++j) {
      if (!transmits_in(j, step)) continue;
      channel_->delivery_probabilities(t, NodeId(static_cast<NodeId::rep_type>(j)), positions, pdr_);
      for (std::size_t r = 0; r < n; ++r) {
        if (decoded_step_[r] != kNotDecoded || pdr_[r] <= 0.0) continue;
        miss_[r] *= 1.0 - pdr_[r];
        ++concurrent_[r];
      }
    }
    for (std::size_t r = 0; r < n; ++r) {
      if (concurrent_[r] == 0) continue;
      double p = 1.0 - miss_[r];
      for (std::uint16_t extra = 1; extra < concurrent_[r]; ++extra) p *= shape.alignment;
      if (p <= 0.0) continue;
      if (p < 1.0 && counter_uniform(stream_key_from_prefix(key_prefix, step * n + r)) >= p) continue;
      decoded_step_[r] = static_cast<std::uint8_t>(step);
      last_transmission_step = std::max(last_transmission_step, step + 2 * static_cast<std::size_t>(shape.transmissions) - 1);
      received[r].flood_step = static_cast<std::uint8_t>(step);
      hear(r, &frame, received);
    }
  }
}

}  // namespace mcswarm
