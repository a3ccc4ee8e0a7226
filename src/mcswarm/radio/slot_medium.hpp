// The slot medium: resolves, once per tick, which node receives which frame.
//
// A tick is one 10 ms slot; every node offers at most one frame and receives at most one
// (section 2.3 of the reference behaviour). For each offered frame, in ascending sender id:
//
//  * clear-channel assessment: a frame that asks for it is held back if the sender's own receiver
//    has already heard a frame from a lower-id sender in this tick (the reference's actuator order);
//  * every other node is an independent receiver: it hears the frame if
//    counter_uniform(stream_key(seed, kLinkDelivery, t, sender, receiver)) < PDR, the PDR that the
//    link channel gives for this tick, sender and receiver (from the positions given for this
//    tick, after motion; see link_channel.hpp);
//  * a receiver that hears two or more frames in one tick gets none of them (no capture effect);
//    a node that sends in a tick hears nothing else in it (see below);
//  * whatever the link channel models (distance, walls, fading) is in its PDR; beyond that nothing
//    interferes: a frame that failed its draw disturbs no one.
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
// The medium holds per-node scratch arrays sized at construction: deliver() never allocates. It owns
// the run's link channel (its state is part of the run's state) and copies it with itself.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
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
  /// A medium for `environment.node_count` nodes (ids 0..node_count-1) whose draws derive from
  /// `environment.seed`, with a channel of `link` (validated; throws Error on bad settings).
  SlotMedium(const LinkModel& link, const LinkEnvironment& environment);
  /// The same without a scene (protocol tests, static nodes in open space).
  SlotMedium(const LinkModel& link, std::uint64_t seed, std::size_t node_count)
      : SlotMedium(link, LinkEnvironment{.seed = seed, .node_count = node_count, .scene = nullptr}) {}

  SlotMedium(const SlotMedium& other);
  SlotMedium& operator=(const SlotMedium& other);
  SlotMedium(SlotMedium&&) noexcept = default;
  SlotMedium& operator=(SlotMedium&&) noexcept = default;
  ~SlotMedium() = default;

  /// Resolves tick `t`. `outgoing[i]` is the frame node i offers (or nothing), `positions[i]` its
  /// position in metres; `received[i]` is overwritten with what node i gets. All three spans have
  /// one entry per node.
  void deliver(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
               std::span<Reception> received);

  [[nodiscard]] std::size_t node_count() const { return heard_.size(); }
  [[nodiscard]] LinkChannel& channel() { return *channel_; }
  [[nodiscard]] const LinkChannel& channel() const { return *channel_; }

  /// Receiver-ticks, since the start, in which a node heard two or more frames and so got none (a
  /// node's own transmission counts as one of them). Always 0 with one owner per slot.
  [[nodiscard]] std::uint64_t collisions() const { return collisions_; }

 private:
  std::unique_ptr<LinkChannel> channel_;
  std::uint64_t seed_;
  std::vector<std::uint8_t> heard_;  // per receiver: frames heard this tick (0, 1, or 2 = "two or more")
  std::vector<double> pdr_;          // scratch: the current sender's PDR to every node
  std::uint64_t collisions_ = 0;
};

}  // namespace mcswarm
