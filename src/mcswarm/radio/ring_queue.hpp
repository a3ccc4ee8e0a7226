// A FIFO queue on a ring buffer that only ever grows: the storage for MAC buffers.
//
// The reference's MAC queues have no length limit (a dwelling robot queues a message every tick),
// so a queue must be able to grow. std::deque would allocate and free a block every few hundred
// messages forever; this queue doubles its capacity when full and never shrinks, so once a run has
// reached its high-water mark, queueing and popping never touch the heap again.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

template <class T>
class RingQueue {
 public:
  explicit RingQueue(std::size_t initial_capacity = 16) : slots_(initial_capacity > 0 ? initial_capacity : 1) {}

  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }

  [[nodiscard]] const T& front() const {
    MCSWARM_ASSERT(size_ > 0, "front() of an empty queue");
    return slots_[head_];
  }
  [[nodiscard]] T& front() {
    MCSWARM_ASSERT(size_ > 0, "front() of an empty queue");
    return slots_[head_];
  }
  /// The i-th element from the front (0 = front).
  [[nodiscard]] const T& operator[](std::size_t i) const {
    MCSWARM_ASSERT(i < size_, "queue index out of range");
    return slots_[(head_ + i) % slots_.size()];
  }

  void push_back(const T& value) {
    if (size_ == slots_.size()) grow();
    slots_[(head_ + size_) % slots_.size()] = value;
    ++size_;
  }
  void pop_front() {
    MCSWARM_ASSERT(size_ > 0, "pop_front() of an empty queue");
    head_ = (head_ + 1) % slots_.size();
    --size_;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  // Unrolls the ring into a buffer twice the size, front first.
  void grow() {
    std::vector<T> bigger(slots_.size() * 2);
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = std::move(slots_[(head_ + i) % slots_.size()]);
    slots_ = std::move(bigger);
    head_ = 0;
  }

  std::vector<T> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mcswarm
