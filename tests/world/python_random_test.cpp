// Tests of world/python_random.hpp against CPython 3.11.
//
// Every expected value below was printed by the python3 (CPython 3.11.7) on the build machine, e.g.
//   python3 -c 'import random; r = random.Random(1); print([r.getrandbits(32) for _ in range(3)])'
// and pasted here; the comment on each test gives the Python expression.
#include "mcswarm/world/python_random.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace mcswarm {
namespace {

std::vector<std::uint32_t> words(PythonRandom& random, int count) {
  std::vector<std::uint32_t> out;
  for (int i = 0; i < count; ++i) out.push_back(random.getrandbits(32));
  return out;
}

// [r.getrandbits(32) for _ in range(3)] with r = random.Random(seed): checks init_by_array and the
// key CPython builds from the seed.
TEST(PythonRandom, SeedOneWordKeys) {
  PythonRandom zero(0);  // key [0]
  EXPECT_EQ(words(zero, 3), (std::vector<std::uint32_t>{3626764237U, 1654615998U, 3255389356U}));
  PythonRandom one(1);
  EXPECT_EQ(words(one, 3), (std::vector<std::uint32_t>{577090037U, 2444712010U, 3639700191U}));
  PythonRandom forty_two(42);
  EXPECT_EQ(words(forty_two, 3), (std::vector<std::uint32_t>{2746317213U, 478163327U, 107420369U}));
}

TEST(PythonRandom, SeedTwoWordKeys) {
  // 2**32 + 5 is the key [5, 1] (least significant word first).
  PythonRandom two_words(4294967301ULL);
  EXPECT_EQ(words(two_words, 3), (std::vector<std::uint32_t>{675479763U, 2085189291U, 1213270837U}));
  // 2**64 - 1 is the key [0xffffffff, 0xffffffff].
  PythonRandom largest(18446744073709551615ULL);
  EXPECT_EQ(words(largest, 3), (std::vector<std::uint32_t>{93740670U, 1068495656U, 1452108352U}));
}

TEST(PythonRandom, StateRefillsAfter624Words) {
  // r = random.Random(1); 1000 x r.getrandbits(32); r.getrandbits(32) -> 2160508093: crosses one
  // refill of the 624-word state.
  PythonRandom random(1);
  for (int i = 0; i < 1000; ++i) (void)random.getrandbits(32);
  EXPECT_EQ(random.getrandbits(32), 2160508093U);
}

TEST(PythonRandom, ReseedingRestartsTheSequence) {
  PythonRandom random(42);
  (void)words(random, 700);
  random.seed(1);
  EXPECT_EQ(random.getrandbits(32), 577090037U);
}

TEST(PythonRandom, RandomUsesTwoOutputs) {
  // The first two outputs of seed 1 are 577090037 and 2444712010:
  //   577090037 >> 5 = 18034063, 2444712010 >> 6 = 38198625,
  //   (18034063 * 2**26 + 38198625) / 2**53 = 0.13436424411240122 = random.Random(1).random().
  PythonRandom random(1);
  EXPECT_EQ(random.random(), 0.13436424411240122);
  EXPECT_EQ(random.random(), 0.8474337369372327);
  EXPECT_EQ(random.random(), 0.763774618976614);
}

TEST(PythonRandom, Uniform) {
  // r = random.Random(1); r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-0.8, 0.8)
  PythonRandom random(1);
  EXPECT_EQ(random.uniform(-2.0, 2.0), -1.4625430235503951);
  EXPECT_EQ(random.uniform(-2.0, 2.0), 1.3897349477489307);
  EXPECT_EQ(random.uniform(-0.8, 0.8), 0.42203939036258253);
  // r = random.Random(1); r.uniform(-2.1, 2.1), r.uniform(-2.1, 2.1)
  random.seed(1);
  EXPECT_EQ(random.uniform(-2.1, 2.1), -1.535670174727915);
  EXPECT_EQ(random.uniform(-2.1, 2.1), 1.4592216951363772);
}

TEST(PythonRandom, GetrandbitsTakesTheTopBits) {
  // r = random.Random(1); [r.getrandbits(k) for k in (1, 5, 9, 31, 32)]
  PythonRandom random(1);
  EXPECT_EQ(random.getrandbits(1), 0U);
  EXPECT_EQ(random.getrandbits(5), 18U);
  EXPECT_EQ(random.getrandbits(9), 433U);
  EXPECT_EQ(random.getrandbits(31), 1722851096U);
  EXPECT_EQ(random.getrandbits(32), 3280387012U);
  // getrandbits(0) is 0 and makes no draw: the next output is still the sixth.
  PythonRandom fresh(1);
  EXPECT_EQ(fresh.getrandbits(0), 0U);
  EXPECT_EQ(fresh.getrandbits(32), 577090037U);
}

TEST(PythonRandom, RandintOverHeadings) {
  // r = random.Random(1); [r.randint(0, 360) for _ in range(10)]: 9 bits a try, 361..511 redrawn.
  PythonRandom random(1);
  std::vector<std::int64_t> got;
  for (int i = 0; i < 10; ++i) got.push_back(random.randint(0, 360));
  EXPECT_EQ(got, (std::vector<std::int64_t>{68, 291, 32, 130, 60, 253, 230, 241, 333, 194}));
}

TEST(PythonRandom, RandintUsesTheBitLengthOfNNotNMinusOne) {
  // randint(1, 4) = 1 + below(4) with k = bit_length(4) = 3 bits a try. Seed 1's first twelve
  // 3-bit values ([r.getrandbits(3) for _ in range(12)]) are 1 4 6 6 6 0 2 0 3 6 3 3; rejecting
  // those >= 4 leaves 1 0 2 0 3 3 3 ..., so randint gives 2 1 3 1 4 4 4 (with k = 2 it would be
  // 1 1 ...). Python: [r.randint(1, 4) for _ in range(10)] = [2, 1, 3, 1, 4, 4, 4, 4, 2, 1].
  PythonRandom random(1);
  std::vector<std::int64_t> got;
  for (int i = 0; i < 10; ++i) got.push_back(random.randint(1, 4));
  EXPECT_EQ(got, (std::vector<std::int64_t>{2, 1, 3, 1, 4, 4, 4, 4, 2, 1}));
}

TEST(PythonRandom, RandintMixedWithRandom) {
  // r = random.Random(7); [r.randint(0, 360) for _ in range(3)], r.randint(5, 5), r.random()
  // randint(5, 5) = 5 + below(1) still draws (1 bit a try until it is 0).
  PythonRandom random(7);
  EXPECT_EQ(random.randint(0, 360), 165);
  EXPECT_EQ(random.randint(0, 360), 77);
  EXPECT_EQ(random.randint(0, 360), 202);
  EXPECT_EQ(random.randint(5, 5), 5);
  EXPECT_EQ(random.random(), 0.07243628666754276);
}

TEST(PythonRandom, RandintStaysInRangeAndHitsBothEnds) {
  PythonRandom random(3);
  bool saw_lo = false;
  bool saw_hi = false;
  for (int i = 0; i < 2000; ++i) {
    const auto v = random.randint(-2, 3);
    ASSERT_GE(v, -2);
    ASSERT_LE(v, 3);
    saw_lo = saw_lo || v == -2;
    saw_hi = saw_hi || v == 3;
  }
  EXPECT_TRUE(saw_lo);
  EXPECT_TRUE(saw_hi);
}

}  // namespace
}  // namespace mcswarm
