// Tests of radio/ring_queue: FIFO order across wrap-around and growth, and that capacity only grows.
#include "mcswarm/radio/ring_queue.hpp"

#include <gtest/gtest.h>

namespace mcswarm {
namespace {

TEST(RingQueue, FifoOrderAcrossWrapAroundAndGrowth) {
  RingQueue<int> queue(4);
  int next_in = 0;
  int next_out = 0;
  // Interleave pushes and pops so that the ring wraps before it has to grow (3 in, 2 out, ...).
  for (int round = 0; round < 50; ++round) {
    for (int i = 0; i < 3; ++i) queue.push_back(next_in++);
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(queue.front(), next_out++);
      queue.pop_front();
    }
  }
  ASSERT_EQ(queue.size(), 50u);
  for (std::size_t i = 0; i < queue.size(); ++i) EXPECT_EQ(queue[i], next_out + static_cast<int>(i));
  while (!queue.empty()) {
    EXPECT_EQ(queue.front(), next_out++);
    queue.pop_front();
  }
  EXPECT_EQ(next_out, next_in);
}

TEST(RingQueue, CapacityDoublesWhenFullAndNeverShrinks) {
  RingQueue<int> queue(2);
  EXPECT_EQ(queue.capacity(), 2u);
  for (int i = 0; i < 5; ++i) queue.push_back(i);
  EXPECT_EQ(queue.capacity(), 8u);  // 2 -> 4 -> 8
  queue.clear();
  EXPECT_TRUE(queue.empty());
  EXPECT_EQ(queue.capacity(), 8u);
  queue.push_back(7);
  EXPECT_EQ(queue.front(), 7);
}

}  // namespace
}  // namespace mcswarm
