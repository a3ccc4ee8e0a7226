// Tests of experiment/config.cpp: the built-in config, strict errors, overrides and sweep axes.
#include "mcswarm/experiment/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

std::string error_of(const ConfigSource& source) {
  try {
    parse_config(source);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

ConfigSource with_text(std::string text) { return {std::move(text), "test.toml", {}}; }

TEST(Config, BuiltInConfigIsThePaperExperiment) {
  const ExperimentConfig config = parse_config(builtin_config_source());
  EXPECT_EQ(config.duration, Ticks(120000));
  EXPECT_EQ(config.seed, 1u);
  EXPECT_EQ(config.arena.robot_count, 10);
  EXPECT_EQ(config.arena.obstacle_groups.size(), 4u);
  ASSERT_TRUE(std::holds_alternative<PaperLinkModel>(config.link.alternative()));
  const auto& link = std::get<PaperLinkModel>(config.link.alternative());
  EXPECT_DOUBLE_EQ(link.pdr_max, 0.95);
  EXPECT_DOUBLE_EQ(link.d0, 0.5);
  EXPECT_DOUBLE_EQ(link.dropoff_factor, 4.0);  // k = 0.25
  ASSERT_TRUE(std::holds_alternative<MixedCriticalitySettings>(config.mac));
  const auto& mac = std::get<MixedCriticalitySettings>(config.mac);
  ASSERT_EQ(mac.buffers.size(), 2u);
  EXPECT_EQ(mac.buffers[0].name, "position");
  EXPECT_EQ(mac.buffers[0].ttl, Ticks(80));
  EXPECT_EQ(mac.buffers[1].name, "coverage");
  EXPECT_FALSE(mac.buffers[1].ttl.has_value());
  EXPECT_EQ(mac.expiry, ExpiryPolicy::kHiOnly);
  EXPECT_TRUE(std::holds_alternative<MixedCriticalityCohesion>(config.cohesion));
  EXPECT_EQ(config.explorer.separation, kReferenceSeparation);
  // The sweep is the paper's: 4 policies x 4 k x 100 seeds, in that order.
  ASSERT_EQ(config.sweep.size(), 3u);
  EXPECT_EQ(config.sweep[0].key, "explorer.cohesion");
  EXPECT_EQ(config.sweep[0].values.size(), 4u);
  EXPECT_EQ(config.sweep[1].key, "radio.link.k");
  EXPECT_EQ(config.sweep[2].key, "experiment.seed");
  EXPECT_EQ(config.sweep[2].values.size(), 100u);
}

TEST(Config, BuiltInTextIsTheShippedFile) {
  std::ifstream file(MCSWARM_SOURCE_DIR "/configs/paper.toml", std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  EXPECT_EQ(builtin_config_text(), text.str());
}

TEST(Config, EmptyDocumentGivesTheDefaults) {
  const ExperimentConfig config = parse_config(with_text(""));
  EXPECT_EQ(config.duration, seconds_to_ticks(1200));
  EXPECT_TRUE(config.sweep.empty());
}

TEST(Config, UnknownKeyNamesFileLineAndPath) {
  EXPECT_EQ(error_of(with_text("[experiment]\nseed = 3\ndurration_s = 10\n")),
            "test.toml:3: unknown key 'experiment.durration_s' (known keys here: seed)");
  EXPECT_THAT(error_of(with_text("[radio]\nlinks = 1\n")), HasSubstr("unknown key 'radio.links'"));
  EXPECT_THAT(error_of(with_text("[[radio.mac.buffers]]\nname = \"position\"\nttl = 80\n")),
              HasSubstr("unknown key 'radio.mac.buffers[0].ttl'"));
}

TEST(Config, WrongTypeNamesTheKeyAndBothTypes) {
  EXPECT_EQ(error_of(with_text("[experiment]\nduration_s = \"long\"\n")),
            "test.toml:2: experiment.duration_s: expected an integer, got a string");
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = true\n")), "test.toml:2: radio.link.k: expected a number, got a boolean");
  EXPECT_EQ(error_of(with_text("radio = 3\n")), "test.toml:1: radio: expected a table, got an integer");
}

TEST(Config, OutOfRangeNamesTheKeyAndTheRange) {
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = -1\n")), "test.toml:2: radio.link.k: -1 is out of range: must be > 0");
  EXPECT_EQ(error_of(with_text("[radio.link]\npdr_max = 1.5\n")),
            "test.toml:2: radio.link.pdr_max: 1.5 is out of range: must be in (0, 1]");
  EXPECT_EQ(error_of(with_text("[arena]\nrobot_count = 100\n")),
            "test.toml:2: arena.robot_count: 100 is out of range: must be in [1, 64]");
  EXPECT_EQ(error_of(with_text("[experiment]\nduration_s = 0\n")),
            "test.toml:2: experiment.duration_s: 0 is out of range: must be in [1, 10000000]");
}

TEST(Config, BadChoicesListTheValidOnes) {
  EXPECT_THAT(error_of(with_text("[explorer]\ncohesion = \"lots\"\n")),
              HasSubstr("test.toml:2: explorer.cohesion:"));
  EXPECT_THAT(error_of(with_text("[explorer]\ncohesion = \"lots\"\n")), HasSubstr("none"));
  EXPECT_EQ(error_of(with_text("[radio.mac]\nexpiry = \"sometimes\"\n")),
            "test.toml:2: radio.mac.expiry: 'sometimes' is not one of: hi-only, always");
  EXPECT_THAT(error_of(with_text("[radio.link]\nmodel = \"fog\"\n")),
              HasSubstr("radio.link.model: 'fog' is not one of: paper, perfect, unit-disc"));
}

TEST(Config, KAndDropoffFactorAreExclusive) {
  EXPECT_THAT(error_of(with_text("[radio.link]\nk = 0.5\ndropoff_factor = 2.0\n")),
              HasSubstr("give either k or dropoff_factor"));
  const auto config = parse_config(with_text("[radio.link]\ndropoff_factor = 8.0\n"));
  EXPECT_DOUBLE_EQ(link_k(config.link), 0.125);
}

TEST(Config, OtherModelsTakeOnlyTheirOwnKeys) {
  EXPECT_THAT(error_of(with_text("[radio.link]\nmodel = \"perfect\"\nk = 0.5\n")), HasSubstr("unknown key 'radio.link.k'"));
  const auto config = parse_config(with_text("[radio.link]\nmodel = \"unit-disc\"\nrange = 1.5\n"));
  EXPECT_EQ(config.link.name(), "unit-disc");
  EXPECT_DOUBLE_EQ(std::get<UnitDiscLink>(config.link.alternative()).range, 1.5);
}

TEST(Config, ThePredictivePolicyTakesItsThreshold) {
  const auto config = parse_config(with_text("[explorer]\ncohesion = \"predictive\"\npredictive_threshold = 0.002\n"));
  ASSERT_TRUE(std::holds_alternative<PredictiveCohesion>(config.cohesion));
  EXPECT_EQ(std::get<PredictiveCohesion>(config.cohesion).threshold, 0.002);
  // Other policies accept and ignore it (one file sweeps over every policy), but it is checked.
  EXPECT_TRUE(std::holds_alternative<MixedCriticalityCohesion>(
      parse_config(with_text("[explorer]\ncohesion = \"mixed\"\npredictive_threshold = 0.5\n")).cohesion));
  EXPECT_EQ(error_of(with_text("[explorer]\ncohesion = \"pc\"\npredictive_threshold = 1.5\n")),
            "test.toml:3: explorer.predictive_threshold: 1.5 is out of range: must be in [0, 1]");
}

TEST(Config, InvalidTomlIsReportedWithItsPosition) {
  EXPECT_THAT(error_of(with_text("[experiment\n")), HasSubstr("test.toml:1:"));
}

TEST(Config, OverridesApplyInOrderAndAreCheckedLikeTheFile) {
  ConfigSource source = builtin_config_source();
  source.overrides = {{"explorer.cohesion", std::string("nc")}, {"radio.link.k", 1.0}, {"experiment.seed", std::int64_t{7}}};
  const auto config = parse_config(source);
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(config.cohesion));
  EXPECT_DOUBLE_EQ(link_k(config.link), 1.0);
  EXPECT_EQ(config.seed, 7u);
  source.overrides = {{"radio.link.k", -2.0}};
  EXPECT_THAT(error_of(source), HasSubstr("radio.link.k: -2 is out of range"));
  source.overrides = {{"experiment.typo", std::int64_t{1}}};
  EXPECT_THAT(error_of(source), HasSubstr("unknown key 'experiment.typo'"));
}

TEST(Config, RunAssignmentsComeAfterOverrides) {
  ConfigSource source = builtin_config_source();
  source.overrides = {{"experiment.seed", std::int64_t{7}}};
  const std::vector<Assignment> run = {{"experiment.seed", std::int64_t{9}}};
  EXPECT_EQ(parse_config(source, run).seed, 9u);
}

TEST(Config, SweepAxesKeepTheirOrder) {
  const auto config = parse_config(with_text(
      "[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [1.0, 0.5]\n"
      "[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [3, 5]\n"));
  ASSERT_EQ(config.sweep.size(), 2u);
  EXPECT_EQ(config.sweep[0].values, (std::vector<SweepValue>{1.0, 0.5}));
  EXPECT_EQ(config.sweep[1].values, (std::vector<SweepValue>{std::int64_t{3}, std::int64_t{4}, std::int64_t{5}}));
  EXPECT_THAT(error_of(with_text("[[sweep.axes]]\nkey = \"experiment.seed\"\n")), HasSubstr("give either values"));
  EXPECT_THAT(error_of(with_text("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [5, 3]\n")),
              HasSubstr("last (3) is below first (5)"));
}

TEST(Config, BuffersNeverExpireOrHaveATtl) {
  const auto config = parse_config(with_text(
      "[[radio.mac.buffers]]\nname = \"position\"\ncriticality = \"hi\"\nttl_ticks = 40\ntarget_acks = 9\n"
      "[[radio.mac.buffers]]\nname = \"coverage\"\ncriticality = \"lo\"\nttl_ticks = \"never\"\ntarget_acks = 3\n"));
  const auto& mac = std::get<MixedCriticalitySettings>(config.mac);
  EXPECT_EQ(mac.buffers[0].ttl, Ticks(40));
  EXPECT_EQ(mac.buffers[1].criticality, Criticality::kLo);
  EXPECT_EQ(mac.buffers[1].target_acks, 3u);
  EXPECT_THAT(error_of(with_text("[[radio.mac.buffers]]\nname = \"x\"\nttl_ticks = \"soon\"\n")),
              HasSubstr("radio.mac.buffers[0].ttl_ticks: expected a number of ticks or \"never\""));
}

TEST(Config, SeparationByNameOrByValues) {
  EXPECT_EQ(parse_config(with_text("[explorer]\nseparation = \"paper\"\n")).explorer.separation, kPaperSeparation);
  const auto config = parse_config(with_text("[explorer]\nseparation = [7, 6, 5, 4, 3, 2, 1]\n"));
  EXPECT_EQ(config.explorer.separation, (SeparationPenalties{7, 6, 5, 4, 3, 2, 1}));
  EXPECT_THAT(error_of(with_text("[explorer]\nseparation = [1, 2]\n")), HasSubstr("array of 7 penalties"));
}

TEST(Config, ResolvedTextIgnoresCommentsAndLayout) {
  const ConfigSource a = with_text("[experiment]\nseed = 3 # the seed\n\n\nduration_s = 10\n");
  const ConfigSource b = with_text("[experiment]\nduration_s = 10\nseed = 3\n");
  EXPECT_EQ(resolved_config_text(a), resolved_config_text(b));
  EXPECT_NE(resolved_config_text(a), resolved_config_text(with_text("[experiment]\nduration_s = 11\nseed = 3\n")));
}

TEST(Config, AssignmentsFromTheCommandLine) {
  EXPECT_EQ(parse_assignment("radio.link.k=0.5"), (Assignment{"radio.link.k", 0.5}));
  EXPECT_EQ(parse_assignment("experiment.seed=4"), (Assignment{"experiment.seed", std::int64_t{4}}));
  EXPECT_EQ(parse_assignment("explorer.cohesion=mixed"), (Assignment{"explorer.cohesion", std::string("mixed")}));
  EXPECT_EQ(parse_assignment("radio.mac.expiry=\"always\""), (Assignment{"radio.mac.expiry", std::string("always")}));
  EXPECT_THROW(parse_assignment("no-equals-sign"), Error);
  EXPECT_THROW(parse_assignment("=3"), Error);
}

TEST(Config, MissingFileIsNamed) {
  try {
    read_config_file("/nonexistent/paper.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "cannot read config file '/nonexistent/paper.toml'");
  }
}

}  // namespace
}  // namespace mcswarm
