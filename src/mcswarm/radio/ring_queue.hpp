// A FIFO queue on a ring buffer that only ever grows: the storage of the MAC buffers (of their
// elements, or of the bytes of PayloadQueue's runs).
//
// The reference's MAC queues have no length limit (a dwelling robot queues a message every tick),
// so a queue must be able to grow. std::deque would allocate and free a block every few hundred
// messages forever; this queue doubles its capacity when full and never shrinks, so once a run has
// reached its high-water mark, queueing and popping never touch the heap again.
//
// The slots are raw memory, written only when an element is stored in them: a fresh buffer of
// twice the capacity costs resident memory only for the elements moved into it and those queued
// later, not for its empty half (a buffer filled when it was made would take a queue's memory to 3
// times its contents at each growth).
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

template <class T>
class RingQueue {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "elements are created in raw slots and never destroyed one by one");

 public:
  explicit RingQueue(std::size_t initial_capacity = 16)
      : capacity_(initial_capacity > 0 ? initial_capacity : 1), slots_(allocate(capacity_)) {}
  /// A copy with the same capacity (a copied queue keeps its high-water mark) and the same elements.
  RingQueue(const RingQueue& other) : capacity_(other.capacity_), size_(other.size_), slots_(allocate(capacity_)) {
    for (std::size_t i = 0; i < size_; ++i) std::construct_at(&slots_[i], other[i]);
  }
  RingQueue& operator=(const RingQueue& other) {
    if (this != &other) *this = RingQueue(other);
    return *this;
  }
  /// Moves leave `other` an empty queue of capacity 0, which grows to 1 at its next push.
  RingQueue(RingQueue&& other) noexcept
      : capacity_(std::exchange(other.capacity_, 0)),
        head_(std::exchange(other.head_, 0)),
        size_(std::exchange(other.size_, 0)),
        slots_(std::move(other.slots_)) {}
  RingQueue& operator=(RingQueue&& other) noexcept {
    capacity_ = std::exchange(other.capacity_, 0);
    head_ = std::exchange(other.head_, 0);
    size_ = std::exchange(other.size_, 0);
    slots_ = std::move(other.slots_);
    return *this;
  }
  ~RingQueue() = default;

  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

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
    return slots_[(head_ + i) % capacity_];
  }

  void push_back(const T& value) {
    if (size_ == capacity_) grow();
    std::construct_at(&slots_[(head_ + size_) % capacity_], value);
    ++size_;
  }
  /// Appends `values` in order (growing as often as needed first).
  void push_back(std::span<const T> values) {
    if (values.empty()) return;
    while (capacity_ - size_ < values.size()) grow();
    const std::size_t tail = (head_ + size_) % capacity_;
    const std::size_t before_wrap = std::min(values.size(), capacity_ - tail);
    std::uninitialized_copy_n(values.data(), before_wrap, &slots_[tail]);
    std::uninitialized_copy_n(values.data() + before_wrap, values.size() - before_wrap, &slots_[0]);
    size_ += values.size();
  }
  void pop_front() { pop_front(1); }
  /// Removes the first `count` elements.
  void pop_front(std::size_t count) {
    MCSWARM_ASSERT(count <= size_, "pop_front() of more elements than the queue holds");
    if (count == 0) return;
    head_ = (head_ + count) % capacity_;
    size_ -= count;
  }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

 private:
  struct Release {
    void operator()(T* slots) const { ::operator delete(slots, std::align_val_t{alignof(T)}); }
  };
  using Slots = std::unique_ptr<T[], Release>;

  /// Room for `count` elements, none of them created (and none of its pages touched).
  static Slots allocate(std::size_t count) {
    return Slots(static_cast<T*>(::operator new(count * sizeof(T), std::align_val_t{alignof(T)})));
  }

  // Unrolls the ring into a buffer twice the size (one slot for a moved-from queue), front first.
  void grow() {
    const std::size_t bigger_capacity = capacity_ > 0 ? capacity_ * 2 : 1;
    Slots bigger = allocate(bigger_capacity);
    for (std::size_t i = 0; i < size_; ++i) std::construct_at(&bigger[i], slots_[(head_ + i) % capacity_]);
    slots_ = std::move(bigger);
    capacity_ = bigger_capacity;
    head_ = 0;
  }

  std::size_t capacity_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Slots slots_;
};

}  // namespace mcswarm
