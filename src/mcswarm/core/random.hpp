// Seeded random numbers that do not depend on call order, thread count or standard library.
//
// There is no global generator and nothing is seeded from the clock. Every random quantity in a run
// comes from a key built from (run seed, stream kind, up to three indices):
//
//  * `counter_uniform(key)` is a stateless draw: the same key always gives the same number. The
//    slot medium keys each delivery draw by (seed, tick, sender, receiver), so whether receiver 3 gets
//    a frame does not depend on how many draws were made before it or in which order nodes are visited.
//  * `RandomStream` is a sequential generator for consumers that need many numbers (placement of
//    static radio nodes, randomised controllers); one stream per (kind, index), never shared.
//
// Bits come from SplitMix64 (Steele, Lea & Flood 2014), whose output function is a strong 64-bit
// mixer; bits become numbers with our own arithmetic below, never std:: distributions, whose results
// differ between standard libraries.
#pragma once

#include <cstdint>

namespace mcswarm {

/// What a stream is used for. Distinct kinds give unrelated streams for the same seed and indices.
/// Append new kinds at the end: renumbering changes every result.
enum class StreamKind : std::uint64_t {
  kLinkDelivery = 1,  ///< medium: one draw per (tick, sender, receiver)
  kMacProtocol = 2,   ///< MAC protocols that randomise (backoff); index = node
  kController = 3,    ///< application controllers that randomise; index = node
  kNodePlacement = 4, ///< static node layouts for protocol-only experiments
  kShadowing = 5,     ///< log-normal shadowing knots: (link pair, knot index)
  kGilbertElliott = 6,  ///< bursty links: (link pair, sojourn index)
  kUnicastAck = 7,    ///< medium: the MAC-level ack of a unicast frame, one draw per (tick, sender, receiver)
  kFloodReception = 8,  ///< medium: flood relays, one draw per (tick, initiator, step and receiver)
  kAnalysisMonteCarlo = 9, ///< analysis/monte_carlo: link draws of the abstract protocol model; index = node
};

/// SplitMix64's output function: a bijective mix of 64 bits.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The part of `stream_key(seed, kind, a, b, c)` that does not depend on c, for loops over c (the
/// slot medium draws one key per receiver c for the same tick a and sender b).
constexpr std::uint64_t stream_key_prefix(std::uint64_t seed, StreamKind kind, std::uint64_t a = 0,
                                          std::uint64_t b = 0) {
  constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  std::uint64_t h = mix64(seed + kGolden);
  h = mix64(h ^ (static_cast<std::uint64_t>(kind) * kGolden));
  h = mix64(h ^ (a + 1) * kGolden);
  return mix64(h ^ (b + 1) * 0xc2b2ae3d27d4eb4fULL);
}

/// `stream_key(seed, kind, a, b, c)` from `stream_key_prefix(seed, kind, a, b)`.
constexpr std::uint64_t stream_key_from_prefix(std::uint64_t prefix, std::uint64_t c = 0) {
  return mix64(prefix ^ (c + 1) * 0x165667b19e3779f9ULL);
}

/// A key for (seed, kind, a, b, c). Each part is folded in with a full mix, so keys that differ in
/// any part are unrelated.
constexpr std::uint64_t stream_key(std::uint64_t seed, StreamKind kind, std::uint64_t a = 0, std::uint64_t b = 0,
                                   std::uint64_t c = 0) {
  return stream_key_from_prefix(stream_key_prefix(seed, kind, a, b), c);
}

/// The top 53 bits as a double in [0, 1), exactly representable, uniformly spaced by 2^-53.
constexpr double bits_to_unit_interval(std::uint64_t bits) {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// A stateless uniform draw in [0, 1) for a key made by `stream_key`.
constexpr double counter_uniform(std::uint64_t key) { return bits_to_unit_interval(mix64(key)); }

/// A sequential generator: SplitMix64 over a 64-bit counter starting at the key.
class RandomStream {
 public:
  constexpr explicit RandomStream(std::uint64_t key) : state_(key) {}
  RandomStream(std::uint64_t seed, StreamKind kind, std::uint64_t index = 0)
      : state_(stream_key(seed, kind, index)) {}

  constexpr std::uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix64(state_);
  }
  /// Uniform in [0, 1).
  constexpr double uniform01() { return bits_to_unit_interval(next_u64()); }
  /// Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// True with probability p.
  constexpr bool bernoulli(double p) { return uniform01() < p; }
  /// Uniform integer in [0, n), n > 0, without modulo bias (rejection on a power-of-two mask).
  constexpr std::uint64_t below(std::uint64_t n) {
    std::uint64_t mask = n - 1;
    mask |= mask >> 1;
    mask |= mask >> 2;
    mask |= mask >> 4;
    mask |= mask >> 8;
    mask |= mask >> 16;
    mask |= mask >> 32;
    for (;;) {
      const std::uint64_t candidate = next_u64() & mask;
      if (candidate < n) return candidate;
    }
  }

 private:
  std::uint64_t state_;
};

}  // namespace mcswarm
