// MT19937 as published by Matsumoto & Nishimura (mt19937ar.c), with CPython's seeding and
// number-making on top. Every constant below is from that reference; all state arithmetic is on
// uint32_t, whose wrap-around is the reference's "& 0xffffffff".
#include "mcswarm/world/python_random.hpp"

#include <algorithm>
#include <bit>
#include <vector>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {
namespace {

constexpr int kShift = 397;  // the reference M
constexpr std::uint32_t kMatrixA = 0x9908b0dfU;
constexpr std::uint32_t kUpperMask = 0x80000000U;
constexpr std::uint32_t kLowerMask = 0x7fffffffU;

}  // namespace

PythonRandom::PythonRandom(std::uint64_t seed) { this->seed(seed); }

void PythonRandom::init_genrand(std::uint32_t s) {
  state_[0] = s;
  for (int i = 1; i < kStateSize; ++i) {
    const std::uint32_t previous = state_[i - 1];
    state_[i] = 1812433253U * (previous ^ (previous >> 30)) + static_cast<std::uint32_t>(i);
  }
  index_ = kStateSize;
}

void PythonRandom::seed(std::uint64_t seed) {
  // CPython's key: the seed's 32-bit words, least significant first, as many as the value needs
  // (at least one, so seed 0 gives the key [0]).
  std::vector<std::uint32_t> key{static_cast<std::uint32_t>(seed)};
  if ((seed >> 32) != 0) key.push_back(static_cast<std::uint32_t>(seed >> 32));

  // The reference init_by_array.
  init_genrand(19650218U);
  int i = 1;
  std::size_t j = 0;
  for (std::size_t k = std::max<std::size_t>(kStateSize, key.size()); k > 0; --k) {
    const std::uint32_t previous = state_[i - 1];
    state_[i] = (state_[i] ^ ((previous ^ (previous >> 30)) * 1664525U)) + key[j] + static_cast<std::uint32_t>(j);
    ++i;
    ++j;
    if (i >= kStateSize) {
      state_[0] = state_[kStateSize - 1];
      i = 1;
    }
    if (j >= key.size()) j = 0;
  }
  for (int k = kStateSize - 1; k > 0; --k) {
    const std::uint32_t previous = state_[i - 1];
    state_[i] = (state_[i] ^ ((previous ^ (previous >> 30)) * 1566083941U)) - static_cast<std::uint32_t>(i);
    ++i;
    if (i >= kStateSize) {
      state_[0] = state_[kStateSize - 1];
      i = 1;
    }
  }
  state_[0] = 0x80000000U;  // guarantees a non-zero initial state
  index_ = kStateSize;
}

void PythonRandom::twist() {
  const auto mix = [](std::uint32_t upper_of, std::uint32_t lower_of) {
    const std::uint32_t y = (upper_of & kUpperMask) | (lower_of & kLowerMask);
    return (y >> 1) ^ ((y & 1U) != 0 ? kMatrixA : 0U);
  };
  for (int k = 0; k < kStateSize; ++k) {
    const int next = (k + 1) % kStateSize;
    const int far = (k + kShift) % kStateSize;
    state_[k] = state_[far] ^ mix(state_[k], state_[next]);
  }
  index_ = 0;
}

std::uint32_t PythonRandom::next_u32() {
  if (index_ >= kStateSize) twist();
  std::uint32_t y = state_[index_++];
  y ^= y >> 11;
  y ^= (y << 7) & 0x9d2c5680U;
  y ^= (y << 15) & 0xefc60000U;
  y ^= y >> 18;
  return y;
}

std::uint32_t PythonRandom::getrandbits(int k) {
  MCSWARM_ASSERT(k >= 0 && k <= 32, "PythonRandom::getrandbits supports 0..32 bits");
  if (k == 0) return 0;
  return next_u32() >> (32 - k);
}

double PythonRandom::random() {
  const std::uint32_t a = next_u32() >> 5;  // 27 bits
  const std::uint32_t b = next_u32() >> 6;  // 26 bits
  return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) * (1.0 / 9007199254740992.0);
}

double PythonRandom::uniform(double lo, double hi) {
  const double width = hi - lo;
  return lo + width * random();
}

std::uint32_t PythonRandom::randbelow(std::uint64_t n) {
  MCSWARM_ASSERT(n >= 1 && n <= 0xffffffffULL, "PythonRandom::randbelow needs 1 <= n < 2^32");
  // CPython takes the bit length of n, not of n - 1 (so that n = 1 works): a power of two wastes
  // half of its tries, and the arenas depend on exactly that.
  const int k = static_cast<int>(std::bit_width(n));
  std::uint32_t r = getrandbits(k);
  while (r >= n) r = getrandbits(k);
  return r;
}

std::int64_t PythonRandom::randint(std::int64_t lo, std::int64_t hi) {
  MCSWARM_ASSERT(lo <= hi, "PythonRandom::randint needs lo <= hi");
  const auto n = static_cast<std::uint64_t>(hi - lo) + 1U;
  return lo + static_cast<std::int64_t>(randbelow(n));
}

}  // namespace mcswarm
