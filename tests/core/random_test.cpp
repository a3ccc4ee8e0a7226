// Tests of core/random.hpp: determinism, independence of keys, and the bits-to-number mapping.
#include "mcswarm/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace mcswarm {
namespace {

TEST(CounterUniform, SameKeySameValue) {
  const auto key = stream_key(7, StreamKind::kLinkDelivery, 100, 2, 3);
  EXPECT_EQ(counter_uniform(key), counter_uniform(stream_key(7, StreamKind::kLinkDelivery, 100, 2, 3)));
}

TEST(CounterUniform, EveryKeyPartMatters) {
  const double base = counter_uniform(stream_key(7, StreamKind::kLinkDelivery, 100, 2, 3));
  EXPECT_NE(base, counter_uniform(stream_key(8, StreamKind::kLinkDelivery, 100, 2, 3)));
  EXPECT_NE(base, counter_uniform(stream_key(7, StreamKind::kMacProtocol, 100, 2, 3)));
  EXPECT_NE(base, counter_uniform(stream_key(7, StreamKind::kLinkDelivery, 101, 2, 3)));
  EXPECT_NE(base, counter_uniform(stream_key(7, StreamKind::kLinkDelivery, 100, 3, 2)));
  EXPECT_NE(base, counter_uniform(stream_key(7, StreamKind::kLinkDelivery, 100, 2, 4)));
}

TEST(CounterUniform, MeanAndVarianceOfUniform) {
  // 100000 draws of U[0,1): mean 1/2 with standard error sqrt(1/12/n) = 0.00091; variance 1/12.
  constexpr int kDraws = 100000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = counter_uniform(stream_key(1, StreamKind::kLinkDelivery, static_cast<std::uint64_t>(i), 0, 1));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12.0 / kDraws));
  EXPECT_NEAR(sum_sq / kDraws - mean * mean, 1.0 / 12.0, 0.002);
}

// Known answers: fixed inputs and their committed outputs, computed by an independent Python
// transcription of the formulas in random.hpp (64-bit wrap-around arithmetic). A compiler, platform
// or edit that changed any of them would change every random draw of every run.

TEST(KnownAnswers, SplitMix64MatchesTheReferenceGenerator) {
  // The first outputs of the reference SplitMix64 (Steele, Lea & Flood; Vigna's splitmix64.c)
  // seeded with 1234567, as published with it and in other implementations' test suites.
  RandomStream stream(1234567);
  EXPECT_EQ(stream.next_u64(), 6457827717110365317ULL);
  EXPECT_EQ(stream.next_u64(), 3203168211198807973ULL);
  EXPECT_EQ(stream.next_u64(), 9817491932198370423ULL);
  EXPECT_EQ(stream.next_u64(), 4593380528125082431ULL);
  EXPECT_EQ(stream.next_u64(), 16408922859458223821ULL);
}

TEST(KnownAnswers, Mix64) {
  EXPECT_EQ(mix64(0), 0ULL);
  EXPECT_EQ(mix64(1), 0x5692161d100b05e5ULL);
  EXPECT_EQ(mix64(0x9e3779b97f4a7c15ULL), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(mix64(~0ULL), 0xb4d055fcf2cbbd7bULL);
}

TEST(KnownAnswers, StreamKeys) {
  // One key per stream kind and the keys the medium uses, at typical and extreme indices.
  EXPECT_EQ(stream_key(1, StreamKind::kLinkDelivery, 0, 0, 1), 0x7716bf8ebd2e8b64ULL);
  EXPECT_EQ(stream_key(1, StreamKind::kLinkDelivery, 119999, 9, 8), 0x686faf7cca945a80ULL);
  EXPECT_EQ(stream_key(100, StreamKind::kMacProtocol, 3), 0xa212ebdda41edcb0ULL);
  EXPECT_EQ(stream_key(2023, StreamKind::kController, 7), 0x2815e22a0feabd94ULL);
  EXPECT_EQ(stream_key(0, StreamKind::kNodePlacement), 0xf880324fb5983bfeULL);
  EXPECT_EQ(stream_key(~0ULL, StreamKind::kLinkDelivery, ~0ULL, ~0ULL, ~0ULL), 0xee4fee62c9f6e423ULL);
}

TEST(KnownAnswers, Draws) {
  EXPECT_EQ(counter_uniform(stream_key(1, StreamKind::kLinkDelivery, 100, 2, 3)), 0x1.7f312b75bfb10p-3);
  RandomStream stream(42, StreamKind::kController, 3);
  EXPECT_EQ(stream.below(10), 5U);
  EXPECT_EQ(stream.below(1000003), 763034U);
  EXPECT_EQ(stream.uniform(-1.0, 1.0), -0x1.b58385b618c4ap-1);
}

TEST(BitsToUnitInterval, ExtremesAreZeroAndJustBelowOne) {
  EXPECT_EQ(bits_to_unit_interval(0), 0.0);
  EXPECT_EQ(bits_to_unit_interval(~0ULL), 1.0 - 0x1.0p-53);
}

TEST(RandomStream, ReproducibleFromSeedKindAndIndex) {
  RandomStream a(42, StreamKind::kController, 3);
  RandomStream b(42, StreamKind::kController, 3);
  RandomStream c(42, StreamKind::kController, 4);
  for (int i = 0; i < 100; ++i) {
    const auto va = a.next_u64();
    EXPECT_EQ(va, b.next_u64());
    EXPECT_NE(va, c.next_u64());
  }
}

TEST(RandomStream, BelowCoversRangeWithoutLeavingIt) {
  RandomStream stream(1, StreamKind::kNodePlacement);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 2000; ++i) {
    const auto v = stream.below(7);
    ASSERT_LT(v, 7u);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 7u);
}

}  // namespace
}  // namespace mcswarm
