// The slot medium: resolves, once per tick, which node receives which frame.
//
// A tick is one 10 ms slot; every node offers at most one frame and receives at most one
// (section 2.3 of the reference behaviour). For each offered frame, in ascending sender id:
//
//  * clear-channel assessment: a frame that asks for it is held back if the sender's own receiver
//    has already heard a frame from a lower-id sender in this tick (the reference's actuator order);
//  * broadcast and unicast frames: every other node is an independent receiver: it hears the frame
//    if counter_uniform(stream_key(seed, kLinkDelivery, t, sender, receiver)) < PDR, the PDR that
//    the link channel gives for this tick, sender and receiver (from the positions given for this
//    tick, after motion; see link_channel.hpp);
//  * a flood frame starts a flood that is resolved within the tick (below);
//  * a receiver that hears two or more frames in one tick gets none of them (no capture effect);
//    a node that sends in a tick hears nothing else in it (see below);
//  * whatever the link channel models (distance, walls, fading) is in its PDR; beyond that nothing
//    interferes: a frame that failed its draw disturbs no one.
//
// Unicast acks (the reference's second draw): after every frame of the tick has been resolved, a
// unicast frame's receiver that got exactly that frame (no collision) acknowledges it at the MAC
// level; the ack reaches the sender if counter_uniform(stream_key(seed, kUnicastAck, t, sender,
// receiver)) < the channel's PDR from the receiver back to the sender. The sender's Reception then
// has `acked` set. Broadcasts and floods are never acknowledged this way.
//
// Floods (Glossy's synchronous transmissions, as a stated simplification of the physical layer):
// the flood runs in `relay_steps` steps inside the slot. The initiator transmits in steps 1, 3, 5, ...
// (`transmissions` times); a node that first decodes the frame in step h relays it in steps h + 1,
// h + 3, ... (`transmissions` times, as far as the steps go). In each step, a node that has not yet
// decoded the frame and hears k transmitters j with PDRs p_j > 0 (the link channel's, from each
// transmitter) decodes it with probability
//
//     c^(k - 1) * (1 - prod_j (1 - p_j))      (c = FloodShape::alignment)
//
// decided by counter_uniform(stream_key(seed, kFloodReception, t, initiator, step * N + receiver)):
// the concurrent transmissions of the same frame interfere constructively with probability c for
// every transmitter beyond the first (each must stay aligned within the chip period), and if they
// do, the receiver decodes the sum whenever any one of the signals alone would have been decoded.
// Transmitters with PDR 0 to the receiver are out of its reach and do not count in k. A node that
// decodes the flood counts as having heard one frame in the tick (so a second frame in the same
// tick collides with it, as for any frame); its Reception says in which step it decoded it.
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
// A Reception refers to the receiver's frame in `outgoing` instead of copying it (frame.hpp). The
// medium holds per-node scratch arrays sized at construction: deliver() never allocates. It owns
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
  /// position in metres; `received[i]` is overwritten with what node i gets, referring into
  /// `outgoing` (which must therefore outlive its use). All three spans have one entry per node.
  void deliver(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
               std::span<Reception> received);

  [[nodiscard]] std::size_t node_count() const { return heard_.size(); }
  [[nodiscard]] LinkChannel& channel() { return *channel_; }
  [[nodiscard]] const LinkChannel& channel() const { return *channel_; }

  /// Receiver-ticks, since the start, in which a node heard two or more frames and so got none (a
  /// node's own transmission counts as one of them). Always 0 with one owner per slot.
  [[nodiscard]] std::uint64_t collisions() const { return collisions_; }

 private:
  // A node hears one more frame (nullptr: its own); saturates at "two or more".
  void hear(std::size_t receiver, const Frame* frame, std::span<Reception> received);
  void spread_flood(Tick t, const Frame& frame, std::span<const Vec2> positions, std::span<Reception> received);
  void draw_unicast_acks(Tick t, std::span<const std::optional<Frame>> outgoing, std::span<const Vec2> positions,
                         std::span<Reception> received);

  std::unique_ptr<LinkChannel> channel_;
  std::uint64_t seed_;
  std::vector<std::uint8_t> heard_;  // per receiver: frames heard this tick (0, 1, or 2 = "two or more")
  std::vector<double> pdr_;          // scratch: the current sender's PDR to every node
  // Flood scratch, per node: the step it decoded the flood in (kNotDecoded if not yet; 0 for the
  // initiator), and in the current step the product of (1 - p_j) and the count of transmitters.
  std::vector<std::uint8_t> decoded_step_;
  std::vector<double> miss_;
  std::vector<std::uint16_t> concurrent_;
  std::uint64_t collisions_ = 0;
};

}  // namespace mcswarm
