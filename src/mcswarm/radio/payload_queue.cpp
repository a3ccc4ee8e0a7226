#include "mcswarm/radio/payload_queue.hpp"

#include <array>
#include <bit>
#include <span>

namespace mcswarm {
namespace {

// A 64-bit number in 7-bit groups, least significant first, the top bit of a byte saying that
// another follows (at most 10 bytes); differences in zigzag form first (0, -1, 1, -2, ... -> 0, 1,
// 2, 3, ...), so that small differences of either sign take one byte.
constexpr std::size_t kMaxVarintBytes = 10;
// A run's payload is stored as the bytes in which it differs from the previous run's, with a 16-bit
// mask of which bytes those are.
static_assert(Payload::kCapacity <= 16, "the mask of changed payload bytes has 16 bits");
constexpr std::size_t kMaxRunBytes = 3 * kMaxVarintBytes + 1 + 2 + Payload::kCapacity;

std::uint64_t zigzag(std::uint64_t difference) {
  return (difference << 1) ^ static_cast<std::uint64_t>(std::bit_cast<std::int64_t>(difference) >> 63);
}

std::uint64_t unzigzag(std::uint64_t encoded) { return (encoded >> 1) ^ (~(encoded & 1) + 1); }

std::uint64_t difference(Tick later, Tick earlier) {
  return static_cast<std::uint64_t>(later.count()) - static_cast<std::uint64_t>(earlier.count());
}

Tick advanced(Tick tick, std::uint64_t difference) {
  return Tick(static_cast<std::int64_t>(static_cast<std::uint64_t>(tick.count()) + difference));
}

void put_varint(std::uint64_t value, std::span<std::uint8_t> out, std::size_t& length) {
  while (value >= 0x80) {
    out[length++] = static_cast<std::uint8_t>(value | 0x80);
    value >>= 7;
  }
  out[length++] = static_cast<std::uint8_t>(value);
}

std::uint64_t get_varint(const RingQueue<std::uint8_t>& bytes, std::size_t& length) {
  std::uint64_t value = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t byte = bytes[length++];
    value |= static_cast<std::uint64_t>(byte & 0x7f) << shift;
    if ((byte & 0x80) == 0) return value;
  }
}

}  // namespace

bool PayloadQueue::extend(Run& run, const QueuedPayload& message) {
  if (message.payload != run.next.payload) return false;
  const std::uint64_t step = difference(message.queue_tick, run.last_tick);
  if (run.count > 1 && step != run.step) return false;
  run.step = step;
  ++run.count;
  run.last_tick = message.queue_tick;
  return true;
}

PayloadQueue::Run PayloadQueue::start_run(const QueuedPayload& message, const Run& previous) {
  return Run{.next = message,
             .step = 0,
             .count = 1,
             .lead = difference(message.queue_tick, previous.last_tick),
             .last_tick = message.queue_tick,
             .previous_payload = previous.next.payload};
}

void PayloadQueue::push_back(const QueuedPayload& message) {
  MCSWARM_ASSERT(message.payload.size <= Payload::kCapacity, "payload size beyond the payload's capacity");
  QueuedPayload kept{.payload = {}, .queue_tick = message.queue_tick};  // without bytes beyond the size
  kept.payload.size = message.payload.size;
  for (std::size_t i = 0; i < kept.payload.size; ++i) kept.payload.bytes[i] = message.payload.bytes[i];

  ++size_;
  if (size_ == 1) {
    front_ = Run{.next = kept, .step = 0, .count = 1, .lead = 0, .last_tick = kept.queue_tick, .previous_payload = {}};
    return;
  }
  Run& last = has_back_ ? back_ : front_;
  if (extend(last, kept)) return;
  Run next = start_run(kept, last);
  if (has_back_) store(back_);
  back_ = next;
  has_back_ = true;
}

void PayloadQueue::pop_front() {
  MCSWARM_ASSERT(size_ > 0, "pop_front() of an empty queue");
  --size_;
  if (--front_.count > 0) {
    front_.next.queue_tick = advanced(front_.next.queue_tick, front_.step);
  } else if (stored_runs_ > 0) {
    front_ = take_stored_run(front_);
  } else if (has_back_) {
    front_ = back_;
    has_back_ = false;
  }
}

void PayloadQueue::store(const Run& run) {
  std::array<std::uint8_t, kMaxRunBytes> bytes{};
  std::size_t length = 0;
  put_varint(run.count, bytes, length);
  put_varint(zigzag(run.lead), bytes, length);
  if (run.count > 1) put_varint(zigzag(run.step), bytes, length);
  bytes[length++] = run.next.payload.size;
  const std::size_t mask_at = length;
  length += 2;
  std::uint16_t changed = 0;
  for (std::size_t i = 0; i < Payload::kCapacity; ++i) {
    if (run.next.payload.bytes[i] == run.previous_payload.bytes[i]) continue;
    changed = static_cast<std::uint16_t>(changed | (1u << i));
    bytes[length++] = run.next.payload.bytes[i];
  }
  bytes[mask_at] = static_cast<std::uint8_t>(changed & 0xff);
  bytes[mask_at + 1] = static_cast<std::uint8_t>(changed >> 8);
  stored_.push_back(std::span<const std::uint8_t>(bytes.data(), length));
  ++stored_runs_;
}

PayloadQueue::Run PayloadQueue::take_stored_run(const Run& previous) {
  Run run;
  std::size_t length = 0;
  run.count = get_varint(stored_, length);
  run.lead = unzigzag(get_varint(stored_, length));
  run.step = run.count > 1 ? unzigzag(get_varint(stored_, length)) : 0;
  run.previous_payload = previous.next.payload;
  run.next.payload = previous.next.payload;
  run.next.payload.size = stored_[length++];
  const auto changed = static_cast<std::uint16_t>(stored_[length] | (stored_[length + 1] << 8));
  length += 2;
  for (std::size_t i = 0; i < Payload::kCapacity; ++i) {
    if ((changed >> i) & 1u) run.next.payload.bytes[i] = stored_[length++];
  }
  stored_.pop_front(length);
  --stored_runs_;
  run.next.queue_tick = advanced(previous.last_tick, run.lead);
  run.last_tick = advanced(run.next.queue_tick, run.step * (run.count - 1));
  return run;
}

}  // namespace mcswarm
