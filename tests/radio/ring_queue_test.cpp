// Tests of radio/ring_queue: FIFO order across wrap-around and growth, that capacity only grows,
// that copies are independent queues with the same elements and capacity, and ranges pushed and
// popped at once.
#include "mcswarm/radio/ring_queue.hpp"

#include <gtest/gtest.h>

#include <span>
#include <vector>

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

TEST(RingQueue, PushesAndPopsRangesAcrossWrapAroundAndGrowth) {
  RingQueue<int> queue(4);
  const std::vector<int> three = {1, 2, 3};
  queue.push_back(std::span<const int>(three));
  queue.pop_front(2);
  EXPECT_EQ(queue.front(), 3);
  const std::vector<int> two = {4, 5};
  queue.push_back(std::span<const int>(two));  // wraps: 3 at slot 2, 4 and 5 at slots 3 and 0
  EXPECT_EQ(queue.capacity(), 4u);
  const std::vector<int> nine = {6, 7, 8, 9, 10, 11, 12, 13, 14};
  queue.push_back(std::span<const int>(nine));  // 12 elements: grows 4 -> 8 -> 16
  EXPECT_EQ(queue.capacity(), 16u);
  ASSERT_EQ(queue.size(), 12u);
  for (std::size_t i = 0; i < queue.size(); ++i) EXPECT_EQ(queue[i], static_cast<int>(i) + 3);
  queue.push_back(std::span<const int>());  // nothing
  queue.pop_front(0);
  EXPECT_EQ(queue.size(), 12u);
  queue.pop_front(12);
  EXPECT_TRUE(queue.empty());
  RingQueue<int> moved_from(2);
  RingQueue<int> target = std::move(moved_from);
  moved_from.push_back(std::span<const int>(three));  // NOLINT(bugprone-use-after-move): what is tested
  EXPECT_EQ(moved_from.size(), 3u);
  EXPECT_EQ(moved_from[2], 3);
}

}  // namespace
}  // namespace mcswarm
