// Tests of core/closest_match.hpp: edit distances and which names count as near misses.
#include "mcswarm/core/closest_match.hpp"

#include <gtest/gtest.h>

#include <array>

namespace mcswarm {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("duration_s", "durration_s"), 1u);
  EXPECT_EQ(edit_distance("mixed", "mxied"), 1u);  // one swap
  EXPECT_EQ(edit_distance("seed", "sed"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("Mixed", "mixed"), 0u);  // case does not count
}

TEST(ClosestMatch, SuggestsOnlyNearMisses) {
  constexpr std::array<std::string_view, 4> kNames{"none", "constant", "half", "mixed"};
  EXPECT_EQ(closest_match("mxied", kNames), "mixed");
  EXPECT_EQ(closest_match("constnat", kNames), "constant");
  EXPECT_EQ(closest_match("MIXED", kNames), "mixed");
  EXPECT_FALSE(closest_match("frobnicate", kNames).has_value());
  EXPECT_FALSE(closest_match("mixed", kNames).has_value());  // not a miss
  EXPECT_EQ(did_you_mean("haf", kNames), " (did you mean 'half'?)");
  EXPECT_EQ(did_you_mean("zzzzzz", kNames), "");
}

}  // namespace
}  // namespace mcswarm
