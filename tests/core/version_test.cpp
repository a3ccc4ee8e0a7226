// Tests of core/version.hpp: the build's version is known, and the behaviour version is a version.
#include "mcswarm/core/version.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mcswarm {
namespace {

TEST(Version, TheProgramVersionComesFromTheBuild) {
  // `git describe --always --dirty` (a commit, maybe a tag and "-dirty") or the project version.
  EXPECT_THAT(std::string(program_version()),
              ::testing::MatchesRegex("([0-9a-f]{7,}|[A-Za-z0-9._-]+-[0-9]+-g[0-9a-f]{7,}|[0-9]+\\.[0-9]+\\.[0-9]+|v?[0-9][A-Za-z0-9._-]*)(-dirty)?"));
  static_assert(kBehaviourVersion >= 1);
}

}  // namespace
}  // namespace mcswarm
