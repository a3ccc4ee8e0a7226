// Tests of radio/bit_field: every operation at sizes below, at and beyond one 64-bit word (the
// one-word fast paths and the first bit past them), copies that carry the words in use, and equality.
#include "mcswarm/radio/bit_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace mcswarm {
namespace {

TEST(BitField, StartsEmptyAtItsSize) {
  for (std::size_t size : {0u, 1u, 10u, 63u, 64u, 65u, 200u, 1024u}) {
    const BitField bits(size);
    EXPECT_EQ(bits.size(), size);
    EXPECT_EQ(bits.count(), 0u);
    EXPECT_FALSE(bits.any());
    EXPECT_TRUE(bits.none());
    for (std::size_t i = 0; i < size; ++i) EXPECT_FALSE(bits.test(i)) << size << " " << i;
  }
  EXPECT_EQ(BitField().size(), 0u);
}

TEST(BitField, SetTestResetAndCountAcrossWordBoundaries) {
  BitField bits(1024);
  const std::vector<std::size_t> members{0, 1, 63, 64, 65, 127, 128, 500, 1023};
  for (std::size_t i : members) bits.set(i);
  bits.set(64);  // setting twice counts once
  EXPECT_EQ(bits.count(), members.size());
  for (std::size_t i = 0; i < 1024; ++i) {
    const bool member = std::find(members.begin(), members.end(), i) != members.end();
    EXPECT_EQ(bits.test(i), member) << i;
  }
  bits.reset(64);
  bits.reset(64);
  bits.reset(2);  // not a member: no change
  EXPECT_FALSE(bits.test(64));
  EXPECT_EQ(bits.count(), members.size() - 1);
  bits.clear();
  EXPECT_TRUE(bits.none());
  EXPECT_EQ(bits.size(), 1024u);
}

TEST(BitField, OneWordFieldsAndTheFirstBitOfTheSecondWord) {
  // Up to 64 bits every operation reads the first word only; from 65 bits the others too.
  for (std::size_t size : {1u, 63u, 64u}) {
    BitField bits(size);
    bits.set(size - 1);
    EXPECT_TRUE(bits.any()) << size;
    EXPECT_EQ(bits.count(), 1u) << size;
    bits.clear();
    EXPECT_TRUE(bits.none()) << size;
  }
  BitField second_word_only(65);
  second_word_only.set(64);
  EXPECT_TRUE(second_word_only.any());
  EXPECT_EQ(second_word_only.count(), 1u);
  BitField second_word_too(65);
  second_word_too.set(64);
  EXPECT_TRUE(second_word_only.intersects(second_word_too));
  second_word_only.clear();
  EXPECT_TRUE(second_word_only.none());
  EXPECT_FALSE(second_word_only.intersects(second_word_too));

  // A one-word field against a longer one: only the common first word counts, either way round.
  BitField one_word(64);
  BitField long_field(200);
  one_word.set(0);
  long_field.set(150);
  EXPECT_FALSE(one_word.intersects(long_field));
  EXPECT_FALSE(long_field.intersects(one_word));
  long_field.set(0);
  EXPECT_TRUE(one_word.intersects(long_field));
  EXPECT_TRUE(long_field.intersects(one_word));
}

TEST(BitField, IntersectsLooksAtEveryWordInUse) {
  BitField a(300);
  BitField b(300);
  a.set(5);
  a.set(250);
  b.set(6);
  EXPECT_FALSE(a.intersects(b));
  b.set(250);
  EXPECT_TRUE(a.intersects(b));
  EXPECT_TRUE(b.intersects(a));
  // Sizes may differ: only the common words count.
  BitField small(10);
  small.set(5);
  EXPECT_TRUE(a.intersects(small));
  EXPECT_FALSE(BitField(10).intersects(a));
}

TEST(BitField, CopiesAreEqualAndIndependent) {
  for (std::size_t size : {10u, 64u, 65u, 1024u}) {
    BitField original(size);
    original.set(size - 1);
    original.set(0);
    BitField copy = original;
    EXPECT_EQ(copy, original);
    EXPECT_EQ(copy.count(), 2u);
    EXPECT_TRUE(copy.test(size - 1));
    copy.reset(size - 1);
    EXPECT_NE(copy, original);
    EXPECT_TRUE(original.test(size - 1));
    BitField assigned(3);
    assigned = original;
    EXPECT_EQ(assigned, original);
    EXPECT_EQ(assigned.size(), size);
  }
}

TEST(BitField, EqualityNeedsTheSameSizeAndBits) {
  EXPECT_EQ(BitField(70), BitField(70));
  EXPECT_NE(BitField(70), BitField(71));
  BitField a(200);
  BitField b(200);
  a.set(130);
  EXPECT_NE(a, b);
  b.set(130);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace mcswarm
