// Tests of the limits on what a config can ask for (experiment/config_limits.hpp): deep nesting,
// huge files, sizes and counts are refused with a clear error before anything is allocated, and the
// largest allowed requests still work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/experiment/toml_reader.hpp"
#include "mcswarm/world/arena_generator.hpp"
#include "mcswarm/world/raycast.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string error_of(std::string text, std::vector<std::string_view> assignments = {}) {
  ConfigSource source{std::move(text), "test.toml", {}};
  for (const std::string_view assignment : assignments) source.overrides.push_back(parse_assignment(assignment));
  return testing::failure_of([&] { parse_config(source); });
}

std::string repeated(std::string_view part, std::size_t count, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) text += separator;
    text += part;
  }
  return text;
}

TEST(ConfigLimits, DeepNestingIsRefusedBeforeTomlSeesIt) {
  // 40 000 levels once crashed the TOML parser with a stack overflow.
  const std::string header = "[" + repeated("a", 40000, ".") + "]\n";
  EXPECT_EQ(error_of(header), "test.toml:1: tables, arrays and dotted keys nested more than 32 levels deep");
  EXPECT_EQ(error_of("x = 1\n" + repeated("a", 40000, ".") + " = 1\n"),
            "test.toml:2: tables, arrays and dotted keys nested more than 32 levels deep");
  EXPECT_EQ(error_of("[[" + repeated("a", 40000, ".") + "]]\n"),
            "test.toml:1: tables, arrays and dotted keys nested more than 32 levels deep");
  EXPECT_EQ(error_of("x = " + std::string(40000, '[') + std::string(40000, ']') + "\n"),
            "test.toml:1: tables, arrays and dotted keys nested more than 32 levels deep");
  EXPECT_EQ(error_of("x = " + repeated("{a = ", 40000, "") + "1" + std::string(40000, '}') + "\n"),
            "test.toml:1: tables, arrays and dotted keys nested more than 32 levels deep");
  const std::string deep_key = error_of("", {repeated("a", 40000, ".") + "=1"});
  EXPECT_THAT(deep_key, StartsWith("--set a.a.a."));
  EXPECT_THAT(deep_key, EndsWith(": tables, arrays and dotted keys nested more than 32 levels deep"));
  EXPECT_THAT(error_of("", {"radio.mac.buffers=" + std::string(10000, '[')}), HasSubstr("nested more than 32 levels deep"));
  // Dots and brackets inside strings and comments are not nesting.
  EXPECT_EQ(error_of("# " + repeated("a", 100, ".") + "\n[[arena.obstacle_groups]]\nid_prefix = \"" +
                     repeated("[x", 100, ".") + "\"\nshape = \"cylinder\"\nradius = 0.1\n"),
            "test.toml:3: arena.obstacle_groups[0].id_prefix: is 299 characters long; at most 64 are allowed");
}

TEST(ConfigLimits, NestingScannerMeasuresTablesArraysAndKeys) {
  EXPECT_EQ(scan_toml("").depth, 0u);
  EXPECT_EQ(scan_toml("a = 1\n").depth, 1u);
  EXPECT_EQ(scan_toml("[radio.mac]\nexpiry = \"always\"\n").depth, 3u);
  EXPECT_EQ(scan_toml("[[radio.mac.buffers]]\nname = \"x\"\n").depth, 5u);
  EXPECT_EQ(scan_toml("a.b.c = [[1], [2]]\n").depth, 4u);
  EXPECT_EQ(scan_toml("a = {b = {c = 1}}\n").depth, 3u);
  EXPECT_EQ(scan_toml("a = \"[[[[.....\"\nb = '{{{{'\nc = \"\"\"\n[[[[\n\"\"\"\n").depth, 1u);
  EXPECT_EQ(scan_toml("a = 1\n\n[b.c.d.e]\n").line, 3u);
  EXPECT_EQ(scan_toml("x = [\n[\n[\n1]]]\n").depth, 3u);
  EXPECT_EQ(scan_toml("x = [{a = [{b = 1}]}]\n").depth, 5u);
  // Malformed text is measured too (toml++ then reports the error).
  EXPECT_LE(scan_toml("[a.b\nc = \"unterminated\n]]]]}}}\n").depth, 3u);
}

TEST(ConfigLimits, ScannerFindsTheFirstNonAsciiByteOutsideStringsAndComments) {
  EXPECT_FALSE(scan_toml("a = \"caf\xC3\xA9\"\nb = 'x\xC3\xA9' # \xC3\xA9\nc = \"\"\"\n\xC3\xA9\n\"\"\"\n").non_ascii);
  const auto at = scan_toml("a = 1\n[b]\n  caf\xC3\xA9 = 2\n").non_ascii;
  ASSERT_TRUE(at);
  EXPECT_EQ(at->line, 3u);
  EXPECT_EQ(at->column, 6u);
  const auto after_multiline = scan_toml("a = \"\"\"\nx\ny\"\"\" \xC3\xA9\n").non_ascii;
  ASSERT_TRUE(after_multiline);
  EXPECT_EQ(after_multiline->line, 3u);
  EXPECT_EQ(after_multiline->column, 6u);
}

TEST(ConfigLimits, OversizedConfigsAreRefused) {
  const std::string big = "# " + std::string(kMaxConfigBytes, 'x') + "\n";
  EXPECT_EQ(error_of(big), fmt::format("test.toml: the config is {} bytes; at most {} are read (a config is a few "
                                       "kilobytes)",
                                       big.size(), kMaxConfigBytes));
  EXPECT_EQ(testing::failure_of([] { read_config_file("/dev/zero"); }),
            "config file '/dev/zero' is larger than 1048576 bytes (a config is a few kilobytes)");
}

TEST(ConfigLimits, SizesAndCountsAreBounded) {
  EXPECT_THAT(error_of("[arena]\nhalf_extent = 1e4\n"), HasSubstr("arena.half_extent: 10000 is out of range: must be in (0, 50]"));
  EXPECT_THAT(error_of("[arena]\nhalf_extent = 1e9\n"), HasSubstr("must be in (0, 50]"));
  EXPECT_THAT(error_of("", {"arena.half_extent=1000"}), HasSubstr("--set arena.half_extent=1000: arena.half_extent"));
  EXPECT_THAT(error_of("[arena]\nwall_thickness = 100.0\n"), HasSubstr("must be in (0, 1]"));
  EXPECT_THAT(error_of("[arena]\nrobot_count = 1000000000\n"), HasSubstr("must be in [1, 1024]"));
  EXPECT_THAT(error_of("[arena]\nmax_robot_retries = 2147483647\n"), HasSubstr("must be in [0, 10000]"));
  EXPECT_THAT(error_of("[arena]\nobstacle_max_redraws = 2147483647\n"), HasSubstr("must be in [0, 10000]"));
  EXPECT_THAT(error_of("[[arena.obstacle_groups]]\nid_prefix = \"b\"\nsize_x = 1e6\nsize_y = 1\n"),
              HasSubstr("arena.obstacle_groups[0].size_x: 1000000 is out of range: must be in (0, 10]"));
  EXPECT_THAT(error_of("[[arena.obstacle_groups]]\nid_prefix = \"b\"\nsize_x = 1\nsize_y = 1\nmax_count = 2147483647\n"),
              HasSubstr("max_count: 2147483647 is out of range: must be in [0, 10000]"));
  // Ten thousand per group is allowed, but not more than ten thousand in all (the generator's cost
  // grows with the square of the total).
  EXPECT_THAT(error_of("[[arena.obstacle_groups]]\nid_prefix = \"a\"\nshape = \"cylinder\"\nradius = 0.01\nmax_count = 6000\n"
                       "[[arena.obstacle_groups]]\nid_prefix = \"b\"\nshape = \"cylinder\"\nradius = 0.01\nmax_count = 6000\n"),
              HasSubstr("the groups' max_count add up to 12000 obstacles; at most 10000 are allowed"));
  EXPECT_THAT(error_of("[experiment]\nduration_s = 10000000\n"), HasSubstr("must be in [1, 1000000]"));
  EXPECT_THAT(error_of("[explorer]\nposition_expiry_ticks = 9223372036854775807\n"), HasSubstr("must be in [0, 1000000000000]"));
  std::string buffers;
  for (int i = 0; i < 300; ++i) buffers += fmt::format("[[radio.mac.buffers]]\nname = \"b{}\"\n", i);
  EXPECT_THAT(error_of(buffers), HasSubstr("radio.mac.buffers: 300 tables; at most 255 are allowed"));
  EXPECT_THAT(error_of("[radio.mac]\nslot_table = [" + repeated("\"1\"", 1025, ", ") + "]\n"),
              HasSubstr("radio.mac.slot_table: 1025 rows; at most 1024 (one per node)"));
}

TEST(ConfigLimits, SweepsAreBoundedBeforeTheyAreExpanded) {
  EXPECT_THAT(error_of("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [1, 9223372036854775807]\n"),
              HasSubstr("1..9223372036854775807 has more than 1000000 values"));
  EXPECT_THAT(error_of("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [-9223372036854775808, 9223372036854775807]\n"),
              HasSubstr("has more than 1000000 values"));
  EXPECT_THAT(error_of("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [1, 1000]\n"
                       "[[sweep.axes]]\nkey = \"radio.link.pdr_max\"\nrange = [1, 1001]\n"),
              HasSubstr("the sweep has more than 1000000 runs (at axis 'radio.link.pdr_max')"));
  std::string axes;
  for (int i = 0; i < 17; ++i) axes += "[[sweep.axes]]\nkey = \"experiment.seed\"\nvalues = [1]\n";
  EXPECT_THAT(error_of(axes), HasSubstr("sweep.axes: 17 tables; at most 16 are allowed"));
}

TEST(ConfigLimits, TheLargestAllowedArenaStillBuildsItsScene) {
  ConfigSource source{"[arena]\nhalf_extent = 50.0\nwall_thickness = 1.0\n", "test.toml", {}};
  const ExperimentConfig config = parse_config(source);
  const Arena arena = generate_arena(1, config.arena);
  const StaticScene scene(arena);
  EXPECT_EQ(arena.walls.size(), 4u);
  EXPECT_GE(scene.shapes().size(), 4u);
  EXPECT_FALSE(scene.shapes_near({49.45, 0.0}, 0.1).empty());  // the east wall's inner face is at 49.5 m
}

}  // namespace
}  // namespace mcswarm
