// FNV-1a 64: a small, fast, well-known hash for identities and fingerprints (not for security).
//
// Used for run ids in the result store (experiment/result_store.hpp) and for the golden
// fingerprints of the simulation's output (tests/sim/golden_fingerprint_test.cpp). Offset basis
// 0xcbf29ce484222325, prime 0x100000001b3 (the published FNV-1a 64 parameters).
#pragma once

#include <cstdint>
#include <string_view>

namespace mcswarm {

/// An FNV-1a 64 hash fed piece by piece.
class Fnv1a64 {
 public:
  constexpr void add_byte(std::uint8_t byte) {
    hash_ ^= byte;
    hash_ *= 0x100000001b3ULL;
  }
  constexpr void add(std::string_view text) {
    for (const char c : text) add_byte(static_cast<std::uint8_t>(c));
  }
  /// The 8 bytes of `value`, least significant first (the same on every platform).
  constexpr void add(std::uint64_t value) {
    for (int i = 0; i < 8; ++i) add_byte(static_cast<std::uint8_t>(value >> (8 * i)));
  }
  [[nodiscard]] constexpr std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

/// FNV-1a 64 of `text`.
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view text) {
  Fnv1a64 hash;
  hash.add(text);
  return hash.value();
}

}  // namespace mcswarm
