// BitField: a set of bits 0..size-1, size chosen at run time, stored inline.
//
// The radio keeps one bit per slot of the table (a frame's delayed-ack bits, a node's own slots) and
// one bit per node (the peers that acknowledged a message). Their number is the swarm's, from 2 to
// kCapacity = 1024, so a fixed std::bitset<64> no longer fits, and a heap-backed bitset would make
// every frame a node sends an allocation. A BitField has room for kCapacity bits in place (128
// bytes) and a size: frames and MACs stay plain values that copy with one memcpy and never touch the
// heap, and every operation, copies included, looks only at the ceil(size / 64) words in use, so
// ten nodes cost one word, as the std::bitset<64> did. To go beyond 1024 nodes, raise kCapacity
// (128 bytes of room per field per 1024 bits).
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

class BitField {
 public:
  static constexpr std::size_t kCapacity = 1024;  ///< bits

  /// No bits (size 0).
  constexpr BitField() { words_[0] = 0; }
  /// `size` bits, all 0; size <= kCapacity.
  constexpr explicit BitField(std::size_t size) : size_(static_cast<std::uint16_t>(size)) {
    MCSWARM_ASSERT(size <= kCapacity, "a BitField holds at most kCapacity bits");
    words_[0] = 0;
    for (std::size_t w = 1; w < words_in_use(); ++w) words_[w] = 0;
  }
  // Copies move only the words in use: a frame's ack bits for ten nodes cost one word, not 128 bytes.
  constexpr BitField(const BitField& other) : size_(other.size_) { copy_words(other); }
  constexpr BitField& operator=(const BitField& other) {
    size_ = other.size_;
    copy_words(other);
    return *this;
  }
  constexpr ~BitField() = default;

  [[nodiscard]] constexpr std::size_t size() const { return size_; }
  [[nodiscard]] constexpr bool test(std::size_t i) const {
    MCSWARM_ASSERT(i < size_, "bit index out of range");
    return ((words_[i >> 6] >> (i & 63)) & 1U) != 0;
  }
  constexpr void set(std::size_t i) {
    MCSWARM_ASSERT(i < size_, "bit index out of range");
    words_[i >> 6] |= std::uint64_t{1} << (i & 63);
  }
  constexpr void reset(std::size_t i) {
    MCSWARM_ASSERT(i < size_, "bit index out of range");
    words_[i >> 6] &= ~(std::uint64_t{1} << (i & 63));
  }
  // Each operation below has a fast path for up to 64 bits (the first word, always initialised),
  // so that ten nodes cost what the std::bitset<64> cost.

  /// Every bit to 0 (the size stays).
  constexpr void clear() {
    words_[0] = 0;
    for (std::size_t w = 1; w < words_in_use(); ++w) words_[w] = 0;
  }
  [[nodiscard]] constexpr bool any() const {
    if (size_ <= 64) return words_[0] != 0;
    for (std::size_t w = 0; w < words_in_use(); ++w) {
      if (words_[w] != 0) return true;
    }
    return false;
  }
  [[nodiscard]] constexpr bool none() const { return !any(); }
  /// The number of bits set.
  [[nodiscard]] constexpr std::size_t count() const {
    if (size_ <= 64) return static_cast<std::size_t>(std::popcount(words_[0]));
    std::size_t total = 0;
    for (std::size_t w = 0; w < words_in_use(); ++w) total += static_cast<std::size_t>(std::popcount(words_[w]));
    return total;
  }
  /// Whether a bit is set in both (over the shorter of the two).
  [[nodiscard]] constexpr bool intersects(const BitField& other) const {
    // Bits beyond a field's size are 0, so with either field within one word only word 0 counts.
    if (size_ <= 64 || other.size_ <= 64) return (words_[0] & other.words_[0]) != 0;
    const std::size_t words = words_in_use() < other.words_in_use() ? words_in_use() : other.words_in_use();
    for (std::size_t w = 0; w < words; ++w) {
      if ((words_[w] & other.words_[w]) != 0) return true;
    }
    return false;
  }
  friend constexpr bool operator==(const BitField& a, const BitField& b) {
    if (a.size_ != b.size_) return false;
    for (std::size_t w = 0; w < a.words_in_use(); ++w) {
      if (a.words_[w] != b.words_[w]) return false;
    }
    return true;
  }

 private:
  [[nodiscard]] constexpr std::size_t words_in_use() const { return (static_cast<std::size_t>(size_) + 63) / 64; }
  // The first word alone unless there are more: no loop (nor memmove call) for up to 64 bits.
  constexpr void copy_words(const BitField& other) {
    words_[0] = other.words_[0];
    if (size_ > 64) {
      for (std::size_t w = 1; w < words_in_use(); ++w) words_[w] = other.words_[w];
    }
  }

  // Only the first max(1, words_in_use()) words are ever read or written, and they are always
  // initialised; the rest is room for larger sizes. Bits at or beyond `size_` are 0.
  std::array<std::uint64_t, kCapacity / 64> words_;
  std::uint16_t size_ = 0;
};

}  // namespace mcswarm
