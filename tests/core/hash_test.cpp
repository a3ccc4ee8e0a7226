// Tests of core/hash.hpp against the published FNV-1a 64 test vectors.
#include "mcswarm/core/hash.hpp"

#include <gtest/gtest.h>

namespace mcswarm {
namespace {

TEST(Fnv1a64, TestVectors) {
  // The empty string hashes to the offset basis.
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  // "a": (0xcbf29ce484222325 ^ 0x61) * 0x100000001b3 mod 2^64.
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
  static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
}

TEST(Fnv1a64, IntegersAreHashedLeastSignificantByteFirst) {
  Fnv1a64 bytes;
  for (const char c : std::string_view("\x01\x02\x03\x04\x05\x06\x07\x08", 8)) bytes.add_byte(static_cast<std::uint8_t>(c));
  Fnv1a64 integer;
  integer.add(std::uint64_t{0x0807060504030201ULL});
  EXPECT_EQ(integer.value(), bytes.value());
}

}  // namespace
}  // namespace mcswarm
