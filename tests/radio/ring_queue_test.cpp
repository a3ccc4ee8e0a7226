// Tests of radio/ring_queue: FIFO order across wrap-around and growth, that capacity only grows, and
// that copies are independent queues with the same elements and capacity.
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

TEST(RingQueue, ACopyHasTheSameElementsAndCapacityAndIsIndependent) {
  RingQueue<int> queue(4);
  for (int i = 0; i < 6; ++i) queue.push_back(i);  // grown to 8
  queue.pop_front();
  queue.pop_front();
  for (int i = 6; i < 10; ++i) queue.push_back(i);  // wrapped: 2..9 over the end of the ring
  RingQueue<int> copy = queue;
  ASSERT_EQ(copy.size(), 8u);
  EXPECT_EQ(copy.capacity(), 8u);
  for (std::size_t i = 0; i < copy.size(); ++i) EXPECT_EQ(copy[i], static_cast<int>(i) + 2);
  copy.pop_front();
  copy.push_back(10);
  EXPECT_EQ(queue.front(), 2);  // the original is untouched
  EXPECT_EQ(queue[7], 9);
  RingQueue<int> assigned(1);
  assigned = copy;
  EXPECT_EQ(assigned.front(), 3);
  EXPECT_EQ(assigned[7], 10);
  RingQueue<int> moved = std::move(assigned);
  EXPECT_EQ(moved.size(), 8u);
  EXPECT_EQ(moved.front(), 3);
  // The moved-from queue is an empty queue that still works.
  EXPECT_TRUE(assigned.empty());  // NOLINT(bugprone-use-after-move): what is tested
  assigned.push_back(11);
  assigned.push_back(12);
  EXPECT_EQ(assigned.front(), 11);
  EXPECT_EQ(assigned[1], 12);
  moved = std::move(assigned);
  EXPECT_EQ(moved.size(), 2u);
  EXPECT_EQ(moved[1], 12);
}

}  // namespace
}  // namespace mcswarm
