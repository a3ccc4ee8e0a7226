#include "mcswarm/radio/slot_medium.hpp"

#include <algorithm>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {

SlotMedium::SlotMedium(const LinkModel& link, const LinkEnvironment& environment)
    : channel_(link.make_channel(environment)),
      seed_(environment.seed),
      heard_(environment.node_count, 0),
      pdr_(environment.node_count, 0.0) {}

SlotMedium::SlotMedium(const SlotMedium& other)
    : channel_(other.channel_->clone()),
      seed_(other.seed_),
      heard_(other.heard_),
      pdr_(other.pdr_),
      collisions_(other.collisions_) {}

SlotMedium& SlotMedium::operator=(const SlotMedium& other) {
  if (this != &other) *this = SlotMedium(other);
  return *this;
}

void SlotMedium::deliver(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
                         std::span<Reception> received) {
  const std::size_t n = heard_.size();
  MCSWARM_ASSERT(outgoing.size() == n && positions.size() == n && received.size() == n,
                 "deliver() needs one entry per node in every span");
  std::fill(heard_.begin(), heard_.end(), std::uint8_t{0});
  std::fill(received.begin(), received.end(), Reception{});

  // `heard_` saturates at 2: only "none", "exactly one" and "a collision" matter.
  const auto hear = [&](std::size_t receiver, const Frame* frame) {
    heard_[receiver] = static_cast<std::uint8_t>(std::min(heard_[receiver] + 1, 2));
    if (heard_[receiver] == 1 && frame != nullptr) {
      received[receiver].frame = *frame;
    } else {
      received[receiver].frame.reset();
    }
  };

  for (std::size_t s = 0; s < n; ++s) {
    if (!outgoing[s]) continue;
    const Frame& frame = *outgoing[s];
    MCSWARM_ASSERT(frame.sender.index() == s, "outgoing[i] must be a frame sent by node i");
    if (frame.clear_channel_assessment && heard_[s] > 0) continue;
    received[s].transmitted = true;
    hear(s, nullptr);  // the sender's own receiver holds its own frame (half duplex, see header)
    channel_->delivery_probabilities(t, frame.sender, positions, pdr_);
    const std::uint64_t key_prefix =
        stream_key_prefix(seed_, StreamKind::kLinkDelivery, static_cast<std::uint64_t>(t.count()), s);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == s) continue;
      const double pdr = pdr_[r];
      // A PDR of 0 or 1 decides without a draw; skipping it shifts nothing, since draws are keyed.
      if (pdr <= 0.0) continue;
      if (pdr < 1.0 && counter_uniform(stream_key_from_prefix(key_prefix, r)) >= pdr) continue;
      hear(r, &frame);
    }
  }
  collisions_ += static_cast<std::uint64_t>(std::count(heard_.begin(), heard_.end(), std::uint8_t{2}));
}

}  // namespace mcswarm
