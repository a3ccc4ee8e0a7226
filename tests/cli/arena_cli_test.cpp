// Tests of `mcswarm arena` (apps/mcswarm/command_arena.cpp), run as a program: JSON against the
// reference generator's output, the SVG file, errors for bad arguments, help texts, determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using test::run_mcswarm;

nlohmann::json reference_entry(int seed) {
  std::ifstream in(MCSWARM_TESTDATA_DIR "/reference-arenas.json");
  const auto reference = nlohmann::json::parse(in);
  for (const auto& entry : reference.at("arenas"))
    if (entry.at("seed") == seed) return entry;
  throw std::runtime_error("no reference arena for this seed");
}

TEST(ArenaCli, JsonEqualsTheReferenceEntry) {
  const auto result = run_mcswarm({"arena", "--seed", "1", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const auto got = nlohmann::json::parse(result.out);
  const auto want = reference_entry(1);
  ASSERT_EQ(got.size(), want.size());  // seed, robots, obstacles and nothing else
  EXPECT_EQ(got.at("seed"), want.at("seed"));
  // Obstacles: the reference wrote exact doubles, so the JSON values are equal.
  EXPECT_EQ(got.at("obstacles"), want.at("obstacles"));
  // Robots: the reference printed %.15g, so positions agree to ~5e-15 m; everything else exactly.
  const auto& robots = got.at("robots");
  ASSERT_EQ(robots.size(), want.at("robots").size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& r = robots[i];
    const auto& w = want.at("robots")[i];
    ASSERT_EQ(r.size(), w.size());
    EXPECT_EQ(r.at("id"), w.at("id"));
    EXPECT_NEAR(r.at("x").get<double>(), w.at("x").get<double>(), 1e-12);
    EXPECT_NEAR(r.at("y").get<double>(), w.at("y").get<double>(), 1e-12);
    EXPECT_EQ(r.at("yaw_deg"), w.at("yaw_deg"));
  }
}

TEST(ArenaCli, JsonDoublesReadBackBitForBit) {
  const auto result = run_mcswarm({"arena", "--seed", "47", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto got = nlohmann::json::parse(result.out);
  const Arena arena = generate_arena(47);
  ASSERT_EQ(got.at("robots").size(), arena.robots.size());
  for (std::size_t i = 0; i < arena.robots.size(); ++i) {
    EXPECT_EQ(got["robots"][i].at("x").get<double>(), arena.robots[i].position.x);
    EXPECT_EQ(got["robots"][i].at("y").get<double>(), arena.robots[i].position.y);
  }
  EXPECT_EQ(got.at("obstacles").size(), arena.obstacles.size());
}

TEST(ArenaCli, TextShowsTablesAndSkippedIds) {
  const auto result = run_mcswarm({"arena", "--seed", "47"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, StartsWith("arena seed 47"));
  EXPECT_THAT(result.out, HasSubstr("wall-north"));
  EXPECT_THAT(result.out, HasSubstr("node9"));
  EXPECT_THAT(result.out, HasSubstr("box-s-2"));
  EXPECT_THAT(result.out, Not(HasSubstr("box-s-3")));  // skipped by the generator
  EXPECT_THAT(result.out, HasSubstr("box-s-4"));
  EXPECT_THAT(result.out, HasSubstr("cylinder"));
}

TEST(ArenaCli, TextGivesStartCells) {
  // Seed 1 node0 at (-1.0405, 0.9978) m: cell (lround(-10.405) + 30, lround(9.978) + 30) = (20, 40).
  const auto result = run_mcswarm({"arena", "--seed", "1"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("-1.040504   0.997845        253  (20, 40)"));
}

TEST(ArenaCli, SvgWritesThePicture) {
  const auto path = test::make_temp_file("mcswarm-arena-svg");
  const auto result = run_mcswarm({"arena", "--seed", "1", "--svg", path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string svg = test::read_whole_file(path);
  EXPECT_THAT(svg, StartsWith("<svg"));
  EXPECT_THAT(svg, HasSubstr("arena seed 1"));
  EXPECT_THAT(result.out, HasSubstr("wrote the arena picture to " + path.string()));
  std::filesystem::remove(path);
}

TEST(ArenaCli, SvgWithJsonKeepsStdoutPureJson) {
  const auto path = test::make_temp_file("mcswarm-arena-svg-json");
  const auto result = run_mcswarm({"arena", "--seed", "2", "--json", "--svg", path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(nlohmann::json::accept(result.out));
  EXPECT_THAT(result.err, HasSubstr(path.string()));
  std::filesystem::remove(path);
}

TEST(ArenaCli, UnwritableSvgIsAnError) {
  const auto result = run_mcswarm({"arena", "--seed", "1", "--svg", "/nonexistent-mcswarm-dir/a.svg"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("mcswarm: error: "));
  EXPECT_THAT(result.err, HasSubstr("/nonexistent-mcswarm-dir/a.svg"));
}

TEST(ArenaCli, BadArgumentsFailWithAMessage) {
  const auto negative = run_mcswarm({"arena", "--seed", "-3"});
  EXPECT_NE(negative.exit_code, 0);
  EXPECT_THAT(negative.err, HasSubstr("--seed"));
  EXPECT_THAT(negative.err, HasSubstr(">= 0"));

  const auto word = run_mcswarm({"arena", "--seed", "abc"});
  EXPECT_NE(word.exit_code, 0);
  EXPECT_THAT(word.err, HasSubstr("abc"));

  const auto too_big = run_mcswarm({"arena", "--seed", "18446744073709551616"});
  EXPECT_NE(too_big.exit_code, 0);
  EXPECT_THAT(too_big.err, HasSubstr("at most 18446744073709551615"));

  const auto unknown = run_mcswarm({"arena", "--seed", "1", "--no-such-flag"});
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_THAT(unknown.err, HasSubstr("--no-such-flag"));

  const auto missing = run_mcswarm({"arena"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.err, HasSubstr("--seed is required"));
}

TEST(ArenaCli, HelpTexts) {
  const auto top = run_mcswarm({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.out, HasSubstr("arena"));

  const auto arena = run_mcswarm({"arena", "--help"});
  EXPECT_EQ(arena.exit_code, 0);
  EXPECT_THAT(arena.out, HasSubstr("--seed"));
  EXPECT_THAT(arena.out, HasSubstr("--json"));
  EXPECT_THAT(arena.out, HasSubstr("--svg"));
}

TEST(ArenaCli, SameSeedSameBytes) {
  EXPECT_EQ(run_mcswarm({"arena", "--seed", "5"}).out, run_mcswarm({"arena", "--seed", "5"}).out);
  EXPECT_EQ(run_mcswarm({"arena", "--seed", "5", "--json"}).out, run_mcswarm({"arena", "--seed", "5", "--json"}).out);
  const auto first = test::make_temp_file("mcswarm-arena-a");
  const auto second = test::make_temp_file("mcswarm-arena-b");
  ASSERT_EQ(run_mcswarm({"arena", "--seed", "5", "--svg", first.string()}).exit_code, 0);
  ASSERT_EQ(run_mcswarm({"arena", "--seed", "5", "--svg", second.string()}).exit_code, 0);
  EXPECT_EQ(test::read_whole_file(first), test::read_whole_file(second));
  EXPECT_FALSE(test::read_whole_file(first).empty());
  std::filesystem::remove(first);
  std::filesystem::remove(second);
}

}  // namespace
}  // namespace mcswarm
