// PythonRandom: a port of the part of CPython 3's `random.Random` that the reference arena
// generator uses.
//
// The reference arenas were drawn by a Python script (`gen_frontier_config.py`) from
// `random.seed(seed)`, `random.uniform` and `random.randint`. To give the same seed the same arena
// without running Python, this class reproduces CPython (3.2 and later) bit for bit:
//
//  * the generator is the reference MT19937 of Matsumoto & Nishimura (624-word state, 32-bit
//    outputs with the standard tempering), seeded by their `init_by_array`;
//  * `seed(n)` builds the `init_by_array` key as CPython does for an int: the absolute value cut into
//    32-bit words, least significant word first, and the key [0] for n = 0. Callers with a negative
//    Python seed pass its magnitude (CPython seeds -n and n identically);
//  * `random()` makes a 53-bit double from two consecutive outputs;
//  * `uniform(lo, hi)` is lo + (hi - lo) * random(), with hi - lo rounded first;
//  * `randint(lo, hi)` is lo + below(hi - lo + 1), where below(n) takes k = bit length of n (of n
//    itself, not of n - 1) bits per try and rejects values >= n.
//
// This is for reproducing the reference only. Simulation randomness comes from core/random.hpp,
// whose streams do not depend on call order.
#pragma once

#include <array>
#include <cstdint>

namespace mcswarm {

class PythonRandom {
 public:
  /// As `random.Random(seed)`.
  explicit PythonRandom(std::uint64_t seed);

  /// As `random.seed(seed)` for a non-negative int seed; makes no draws.
  void seed(std::uint64_t seed);

  /// As `random.getrandbits(k)` for 0 <= k <= 32: the top k bits of one 32-bit output (no draw for
  /// k = 0).
  [[nodiscard]] std::uint32_t getrandbits(int k);

  /// As `random.random()`: a double in [0, 1) on the grid of 2^-53, from two 32-bit outputs.
  [[nodiscard]] double random();

  /// As `random.uniform(lo, hi)`: lo + (hi - lo) * random().
  [[nodiscard]] double uniform(double lo, double hi);

  /// As `random.randint(lo, hi)`: uniform over lo..hi, both ends included. Requires lo <= hi and
  /// hi - lo + 1 < 2^32 (so that one 32-bit output suffices per try).
  [[nodiscard]] std::int64_t randint(std::int64_t lo, std::int64_t hi);

 private:
  static constexpr int kStateSize = 624;

  /// The next tempered 32-bit output (genrand_uint32 of the reference code).
  std::uint32_t next_u32();
  /// Refills the state with the next 624 words (the reference "generate N words at one time").
  void twist();
  /// The reference init_genrand: fills the state from one 32-bit word.
  void init_genrand(std::uint32_t s);
  /// CPython's _randbelow for 1 <= n < 2^32.
  std::uint32_t randbelow(std::uint64_t n);

  std::array<std::uint32_t, kStateSize> state_{};
  int index_ = kStateSize;  ///< next word of state_ to temper; kStateSize means "twist first"
};

}  // namespace mcswarm
