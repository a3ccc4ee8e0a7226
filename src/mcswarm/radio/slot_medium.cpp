#include "mcswarm/radio/slot_medium.hpp"

#include <algorithm>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {

SlotMedium::SlotMedium(const LinkModel& link, std::uint64_t seed, std::size_t node_count)
    : link_(link), seed_(seed), heard_(node_count, 0) {
  link_.validate();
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
    for (std::size_t r = 0; r < n; ++r) {
      if (r == s) continue;
      const double pdr = link_.delivery_probability(positions[s], positions[r]);
      // A PDR of 0 or 1 decides without a draw; skipping it shifts nothing, since draws are keyed.
      if (pdr <= 0.0) continue;
      if (pdr < 1.0 && counter_uniform(stream_key(seed_, StreamKind::kLinkDelivery, static_cast<std::uint64_t>(t.count()),
                                                   s, r)) >= pdr) {
        continue;
      }
      hear(r, &frame);
    }
  }
  collisions_ += static_cast<std::uint64_t>(std::count(heard_.begin(), heard_.end(), std::uint8_t{2}));
}

}  // namespace mcswarm
