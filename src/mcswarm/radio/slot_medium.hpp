// The slot medium: resolves, once per tick, which node receives which frame.
//
// A tick is one 10 ms slot; every node offers at most one frame and receives at most one
// (section 2.3 of the reference behaviour). For each offered frame, in ascending sender id:
//
//  * clear-channel assessment: a frame that asks for it is held back if the sender's own receiver
//    has already heard a frame from a lower-id sender in this tick (the reference's actuator order);
//  * every other node is an independent receiver: it hears the frame if
//    counter_uniform(stream_key(seed, kLinkDelivery, t, sender, receiver)) < PDR(distance), the
//    distance taken from the positions given for this tick (after motion);
//  * a receiver that hears two or more frames in one tick gets none of them (no capture effect);
//    a node that sends in a tick hears nothing else in it (see below);
//  * nothing blocks the radio: no walls, obstacles or bodies; no noise, fading or interference.
//
// Every draw is keyed by (seed, tick, sender, receiver) rather than taken from a sequential
// stream, so whether receiver 3 gets a frame does not depend on the order in which receivers are
// visited, on how many other frames were drawn first, or on which link model the other pairs use.
//
// Departure from the reference, on purpose: the reference also draws for the sender's *own*
// sensor (which then holds the sender's own frame, ignored by the MAC). With sequential draws that
// draw shifted every later number; with keyed draws it would change nothing, so it is not made.
// The sender's receiver is instead treated as holding its own frame with certainty, which is what
// the reference does 95% of the time: the only observable effect is that a node sending in a tick
// never receives another node's frame in that tick (half duplex). In the dfrontier setup (one
// owner per slot) no two frames share a tick, so nothing changes at all.
//
// The medium holds per-node scratch arrays sized at construction: deliver() never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm {

class SlotMedium {
 public:
  /// A medium for `node_count` nodes (ids 0..node_count-1) whose draws derive from `seed`.
  SlotMedium(const LinkModel& link, std::uint64_t seed, std::size_t node_count);

  /// Resolves tick `t`. `outgoing[i]` is the frame node i offers (or nothing), `positions[i]` its
  /// position in metres; `received[i]` is overwritten with what node i gets. All three spans have
  /// one entry per node.
  void deliver(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
               std::span<Reception> received);

  [[nodiscard]] const LinkModel& link() const { return link_; }
  [[nodiscard]] std::size_t node_count() const { return heard_.size(); }

  /// Receiver-ticks, since the start, in which a node heard two or more frames and so got none (a
  /// node's own transmission counts as one of them). Always 0 with one owner per slot.
  [[nodiscard]] std::uint64_t collisions() const { return collisions_; }

 private:
  LinkModel link_;
  std::uint64_t seed_;
  std::vector<std::uint8_t> heard_;  // per receiver: frames heard this tick (0, 1, or 2 = "two or more")
  std::uint64_t collisions_ = 0;
};

}  // namespace mcswarm
