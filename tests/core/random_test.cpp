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
