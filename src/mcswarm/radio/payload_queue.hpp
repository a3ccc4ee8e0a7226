// A FIFO of queued messages (a payload and the tick it was queued at) stored as runs of repeats:
// the buffers of the mixed-criticality MAC.
//
// Why: the reference's queues have no length limit, and in the paper's study a robot that dwells on
// a cell re-plans and queues the same coverage message (its cell is Free) every tick, so under the
// none and mixed policies at k = 1/8 robots' queues reach 10^4 to 10^5 messages each. As
// plain values of 32 bytes (a 16-byte payload slot, its size, a 64-bit tick, padding) those queues
// took the runs' peak memory to 14 MB. Here a *run* is a sequence of messages with the same payload
// queued at evenly spaced ticks (T, T + s, T + 2s, ...); consecutive messages that continue the
// last run only increase its count, so a dwelling robot's queue costs a few bytes however long it
// dwells. Every message is still its own element: size() counts messages, and front() and
// pop_front() go through them one at a time, with their own ticks.
//
// The first run (the front) and the last (the one being extended) are kept decoded; the runs
// between them are stored in a RingQueue<std::uint8_t>, each as
//
//   [messages: varint] [first tick minus the previous run's last tick: zigzag varint]
//   [tick step: zigzag varint, only if more than one message] [payload size: 1 byte]
//   [which payload bytes differ from the previous run's: 16-bit mask] [those bytes]
//
// (a varint has 7 bits per byte, so small numbers take one byte). The bytes that differ matter for
// the other large queues of the study, the position buffers at poor links: some robots queue two
// position messages every tick for minutes (seen under the none policy at k = 1/8), alternating in
// their target and each with a new expiry tick, which take 6 to 8 bytes each stored this way
// instead of 32. The ring grows and never shrinks, so
// queueing and popping allocate nothing once a run has reached its high-water mark. Ticks may come
// in any order: differences are taken modulo 2^64, so any two ticks' difference round-trips
// exactly. A payload's bytes beyond its size are not kept; they read back as 0.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/payload.hpp"
#include "mcswarm/radio/ring_queue.hpp"

namespace mcswarm {

/// A message in a MAC buffer: what it carries and when it was queued.
struct QueuedPayload {
  Payload payload;
  Tick queue_tick;
  friend bool operator==(const QueuedPayload&, const QueuedPayload&) = default;
};

class PayloadQueue {
 public:
  /// Room for `initial_bytes` bytes of stored runs before the first growth.
  explicit PayloadQueue(std::size_t initial_bytes = 256) : stored_(initial_bytes) {}

  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Messages held.
  [[nodiscard]] std::size_t size() const { return size_; }
  /// Runs of repeats the messages form (for tests and memory accounting).
  [[nodiscard]] std::size_t runs() const { return size_ == 0 ? 0 : 1 + stored_runs_ + (has_back_ ? 1 : 0); }
  /// Bytes the runs between the first and the last take (for tests and memory accounting).
  [[nodiscard]] std::size_t stored_bytes() const { return stored_.size(); }

  /// The oldest message; the queue must not be empty.
  [[nodiscard]] const QueuedPayload& front() const {
    MCSWARM_ASSERT(size_ > 0, "front() of an empty queue");
    return front_.next;
  }

  void push_back(const QueuedPayload& message);
  void pop_front();
  void clear() {
    stored_.clear();
    size_ = 0;
    stored_runs_ = 0;
    has_back_ = false;
  }

 private:
  /// A run, decoded: `next` is its first message not yet popped (the payload and that message's tick).
  struct Run {
    QueuedPayload next;
    std::uint64_t step = 0;      // ticks between its messages (modulo 2^64)
    std::uint64_t count = 0;     // messages from `next` on
    std::uint64_t lead = 0;      // its first tick minus the previous run's last tick (modulo 2^64)
    Tick last_tick;              // the tick of its last message
    Payload previous_payload;    // the payload of the run before it, against which it is stored
  };

  /// Extends `run` by `message` if it continues it (same payload, the run's tick step).
  static bool extend(Run& run, const QueuedPayload& message);
  /// A run of `message`, which follows the run `previous`.
  static Run start_run(const QueuedPayload& message, const Run& previous);
  void store(const Run& run);
  /// Decodes and removes the first stored run, which follows the run `previous`.
  Run take_stored_run(const Run& previous);

  RingQueue<std::uint8_t> stored_;
  std::size_t size_ = 0;
  std::size_t stored_runs_ = 0;
  Run front_;             // valid while size_ > 0
  Run back_;              // valid while has_back_: the last run, when it is not the front
  bool has_back_ = false;
};

}  // namespace mcswarm
