// Tests of radio/payload_queue: the same FIFO as a plain queue of values for any payloads and ticks
// (across the byte ring's wrap-around and growth), repeats kept as runs, and the stored sizes its
// header promises.
#include "mcswarm/radio/payload_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

QueuedPayload message(std::size_t size, std::uint8_t first_byte, std::int64_t tick) {
  QueuedPayload queued{.payload = {}, .queue_tick = Tick(tick)};
  queued.payload.size = static_cast<std::uint8_t>(size);
  for (std::size_t i = 0; i < size; ++i) queued.payload.bytes[i] = static_cast<std::uint8_t>(first_byte + 37 * i);
  return queued;
}

/// `tick` moved by `delta` modulo 2^64: the test's ticks wrap around the ends of the range rather
/// than overflow.
std::int64_t wrapped(std::int64_t tick, std::uint64_t delta) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(tick) + delta);
}

/// Pops every message of `queue`, which must be `order`, and leaves it empty.
void expect_pops_in_order(PayloadQueue& queue, const std::vector<QueuedPayload>& order) {
  for (std::size_t i = 0; i < order.size(); ++i) {
    ASSERT_FALSE(queue.empty()) << "message " << i;
    ASSERT_EQ(queue.front(), order[i]) << "message " << i;
    queue.pop_front();
  }
  EXPECT_TRUE(queue.empty());
}

// Pushes and pops drawn at random, checked message by message against a std::deque: payloads of
// every size, often repeats of the last one at the same tick step (which extend a run) and sometimes
// not, ticks mostly rising by 0-2, sometimes jumping either way or to the extremes of the range.
TEST(PayloadQueue, IsTheFifoOfAPlainQueueForAnyPayloadsAndTicks) {
  constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  PayloadQueue queue(8);  // small, so that the ring wraps and grows many times
  std::deque<QueuedPayload> expected;
  RandomStream random(2024);
  const std::vector<std::int64_t> extreme_ticks = {kMin, kMax, 0, -1, kMin + 1, kMax - 1};
  std::int64_t tick = 100;
  std::int64_t step = 1;
  QueuedPayload last = message(6, 2, tick);
  std::size_t longest = 0;
  for (int draw_index = 0; draw_index < 50000; ++draw_index) {
    const std::uint64_t draw = random.next_u64();
    if (draw % 5 < 3 || expected.empty()) {
      switch ((draw >> 8) % 16) {
        case 0: tick = extreme_ticks[(draw >> 16) % extreme_ticks.size()]; break;
        case 1: tick = static_cast<std::int64_t>(draw >> 1) - (std::int64_t{1} << 62); break;
        case 2: tick = wrapped(tick, std::uint64_t{0} - (draw >> 20) % 500); break;
        case 3: step = static_cast<std::int64_t>((draw >> 20) % 3); [[fallthrough]];
        default:  // the same step as before, which continues a run of repeats
          tick = wrapped(tick, static_cast<std::uint64_t>(step));
          break;
      }
      const bool repeat = (draw >> 28) % 4 != 0;
      last = repeat ? QueuedPayload{last.payload, Tick(tick)}
                    : message(1 + (draw >> 32) % Payload::kCapacity, static_cast<std::uint8_t>(draw >> 40), tick);
      queue.push_back(last);
      expected.push_back(last);
    } else {
      queue.pop_front();
      expected.pop_front();
    }
    longest = std::max(longest, expected.size());
    ASSERT_EQ(queue.size(), expected.size()) << "draw " << draw_index;
    if (!expected.empty()) {
      ASSERT_EQ(queue.front(), expected.front()) << "draw " << draw_index;
    }
  }
  EXPECT_GT(longest, 1000u);
  EXPECT_LT(queue.runs(), queue.size());  // repeats did form runs
  while (!expected.empty()) {
    ASSERT_EQ(queue.front(), expected.front());
    queue.pop_front();
    expected.pop_front();
  }
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.runs(), 0u);
  EXPECT_EQ(queue.stored_bytes(), 0u);
}

TEST(PayloadQueue, ADwellingRobotsRepeatsAreOneRun) {
  PayloadQueue queue;
  const QueuedPayload free_cell = message(6, 2, 0);
  for (std::int64_t t = 1; t <= 100000; ++t) queue.push_back({free_cell.payload, Tick(t)});
  EXPECT_EQ(queue.size(), 100000u);
  EXPECT_EQ(queue.runs(), 1u);
  EXPECT_EQ(queue.stored_bytes(), 0u);
  for (std::int64_t t = 1; t <= 100000; ++t) {
    ASSERT_EQ(queue.front(), (QueuedPayload{free_cell.payload, Tick(t)}));
    queue.pop_front();
  }
  EXPECT_TRUE(queue.empty());
}

TEST(PayloadQueue, StoresTheRunsBetweenTheFirstAndTheLast) {
  PayloadQueue queue;
  queue.push_back(message(6, 2, 1000));
  queue.push_back(message(6, 2, 1001));  // extends the first run
  EXPECT_EQ(queue.runs(), 1u);
  queue.push_back(message(16, 1, 1001));  // a new payload: the last run
  EXPECT_EQ(queue.runs(), 2u);
  EXPECT_EQ(queue.stored_bytes(), 0u);
  // Stores the run of the 16-byte payload: count, lead, size, mask and all 16 bytes (each differs).
  queue.push_back(message(6, 3, 1002));
  EXPECT_EQ(queue.stored_bytes(), 1u + 1 + 1 + 2 + 16);
  queue.push_back(message(6, 3, 1002 + 64));  // a step of 64 ticks
  queue.push_back(message(6, 3, 1002 + 128));
  // Stores the run of three: count, lead, step (zigzag 128: two bytes), size, mask, 16 bytes.
  queue.push_back(message(6, 2, 1002));
  EXPECT_EQ(queue.stored_bytes(), 21u + 1 + 1 + 2 + 1 + 2 + 16);
  EXPECT_EQ(queue.runs(), 4u);
  EXPECT_EQ(queue.size(), 7u);
  const std::vector<QueuedPayload> order = {message(6, 2, 1000), message(6, 2, 1001),      message(16, 1, 1001),
                                            message(6, 3, 1002), message(6, 3, 1002 + 64), message(6, 3, 1002 + 128),
                                            message(6, 2, 1002)};
  expect_pops_in_order(queue, order);
}

// Position messages as some robots queue them at poor links: two every tick, differing in their
// target, each with the tick's expiry.
TEST(PayloadQueue, StoresOnlyThePayloadBytesThatDifferFromThePreviousRun) {
  PayloadQueue queue;
  std::vector<QueuedPayload> pushed;
  for (std::int64_t t = 1; t <= 1000; ++t) {
    for (std::uint8_t target : {std::uint8_t{0x1c}, std::uint8_t{0x1b}}) {
      QueuedPayload position = message(16, 1, t);
      position.payload.bytes[3] = static_cast<std::uint8_t>(t + 80);
      position.payload.bytes[12] = target;
      queue.push_back(position);
      pushed.push_back(position);
    }
  }
  EXPECT_EQ(queue.runs(), 2000u);
  // The runs between the first and the last: 999 messages with the second target, which differ from
  // the one before only in it, and 999 with the first, which differ from the one before in the
  // target and the expiry; each with a header of count, lead, size and mask.
  EXPECT_EQ(queue.stored_bytes(), 1998u * (1 + 1 + 1 + 2) + 999u * 2 + 999u * 1);
  expect_pops_in_order(queue, pushed);
}

TEST(PayloadQueue, KeepsNoBytesBeyondAPayloadsSize) {
  PayloadQueue queue;
  QueuedPayload untidy = message(3, 7, 5);
  untidy.payload.bytes[10] = 99;
  queue.push_back(untidy);
  EXPECT_EQ(queue.front(), message(3, 7, 5));
}

TEST(PayloadQueue, ClearEmptiesItAndItWorksAfterwards) {
  PayloadQueue queue(4);
  for (int i = 0; i < 100; ++i) queue.push_back(message(16, static_cast<std::uint8_t>(i), i));
  EXPECT_EQ(queue.runs(), 100u);
  queue.clear();
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.runs(), 0u);
  EXPECT_EQ(queue.stored_bytes(), 0u);
  queue.push_back(message(3, 9, -5));
  queue.push_back(message(4, 8, 7));
  EXPECT_EQ(queue.front(), message(3, 9, -5));
  queue.pop_front();
  EXPECT_EQ(queue.front(), message(4, 8, 7));
  queue.pop_front();
  EXPECT_TRUE(queue.empty());
}

}  // namespace
}  // namespace mcswarm
