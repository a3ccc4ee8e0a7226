// Tests of reading configs (experiment/config.cpp and the key table): the built-in config, strict
// errors and where they are located, overrides of any TOML value, the choices and their
// alternatives, sweep axes.
#include "mcswarm/experiment/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string error_of(const ConfigSource& source, std::span<const Assignment> run = {}) {
  return testing::failure_of([&] { parse_config(source, run); });
}

ConfigSource with_text(std::string text) { return {std::move(text), "test.toml", {}}; }

ConfigSource builtin_with(std::initializer_list<std::string_view> assignments) {
  ConfigSource source = builtin_config_source();
  for (const std::string_view text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

std::string file_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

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
  EXPECT_EQ(builtin_config_text(), file_text(MCSWARM_SOURCE_DIR "/configs/paper.toml"));
}

TEST(Config, TheOldSpelledOutPaperConfigMeansTheSameRuns) {
  // tests/testdata/paper_spelled_out.toml is configs/paper.toml as it was when it wrote every key
  // out; the built-in config now leaves them at their defaults.
  const ConfigSource spelled_out{file_text(MCSWARM_TESTDATA_DIR "/paper_spelled_out.toml"), "spelled_out.toml", {}};
  EXPECT_EQ(effective_config_text(spelled_out, {}), effective_config_text(builtin_config_source(), {}));
  EXPECT_EQ(config_show_text(spelled_out).substr(config_show_text(spelled_out).find("\n\n")),
            config_show_text(builtin_config_source()).substr(config_show_text(builtin_config_source()).find("\n\n")));
}

TEST(Config, EmptyDocumentGivesTheDefaults) {
  const ExperimentConfig config = parse_config(with_text(""));
  EXPECT_EQ(config.duration, seconds_to_ticks(1200));
  EXPECT_TRUE(config.sweep.empty());
}

TEST(Config, UnknownKeyNamesFileLineAndPathAndSuggestsTheNearest) {
  EXPECT_EQ(error_of(with_text("[experiment]\nseed = 3\ndurration_s = 10\n")),
            "test.toml:3: unknown key 'experiment.durration_s' (did you mean 'duration_s'?); valid keys in "
            "[experiment]: duration_s, seed");
  EXPECT_THAT(error_of(with_text("[radio]\nlinks = 1\n")),
              HasSubstr("unknown key 'radio.links' (did you mean 'link'?); valid keys in [radio]: link, mac"));
  EXPECT_THAT(error_of(with_text("[[radio.mac.buffers]]\nname = \"position\"\nttl = 80\n")),
              HasSubstr("test.toml:3: unknown key 'radio.mac.buffers[0].ttl'"));
  EXPECT_THAT(error_of(with_text("[radioo]\n")), HasSubstr("unknown key 'radioo' (did you mean 'radio'?); valid keys at "
                                                             "the top level: experiment, arena, radio, explorer, radio_experiment, sweep"));
  // Far from every key: no suggestion, but the list.
  EXPECT_EQ(error_of(with_text("[experiment]\nfrobnicate = 1\n")),
            "test.toml:2: unknown key 'experiment.frobnicate'; valid keys in [experiment]: duration_s, seed");
}

TEST(Config, WrongTypeNamesTheKeyAndBothTypes) {
  EXPECT_EQ(error_of(with_text("[experiment]\nduration_s = \"long\"\n")),
            "test.toml:2: experiment.duration_s: expected an integer, got a string");
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = true\n")), "test.toml:2: radio.link.k: expected a number, got a boolean");
  EXPECT_EQ(error_of(with_text("radio = 3\n")), "test.toml:1: radio: expected a table, got an integer");
  EXPECT_EQ(error_of(with_text("[arena]\nrobot_count = 10.0\n")),
            "test.toml:2: arena.robot_count: expected an integer, got a floating-point number");
}

TEST(Config, OutOfRangeNamesTheKeyAndTheRangeCompactly) {
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = -1\n")), "test.toml:2: radio.link.k: -1 is out of range: must be > 0");
  EXPECT_EQ(error_of(with_text("[radio.link]\npdr_max = 1.5\n")),
            "test.toml:2: radio.link.pdr_max: 1.5 is out of range: must be in (0, 1]");
  EXPECT_EQ(error_of(with_text("[arena]\nrobot_count = 1025\n")),
            "test.toml:2: arena.robot_count: 1025 is out of range: must be in [1, 1024]");
  EXPECT_EQ(error_of(with_text("[experiment]\nduration_s = 0\n")),
            "test.toml:2: experiment.duration_s: 0 is out of range: must be in [1, 1000000]");
  EXPECT_EQ(error_of(with_text("[arena]\nhalf_extent = 1e300\n")),
            "test.toml:2: arena.half_extent: 1e+300 is out of range: must be in (0, 50]");
}

TEST(Config, NonFiniteNumbersAreRefusedEverywhere) {
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = nan\n")), "test.toml:2: radio.link.k: nan is not allowed: must be a finite number");
  EXPECT_EQ(error_of(with_text("[explorer]\ndiagonal_penalty = inf\n")),
            "test.toml:2: explorer.diagonal_penalty: inf is not allowed: must be a finite number");
  EXPECT_THAT(error_of(with_text("[explorer]\nseparation = [1, 2, 3, inf, 5, 6, 7]\n")),
              HasSubstr("explorer.separation: element 3 must be a finite number >= 0"));
  EXPECT_THAT(error_of(with_text("[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [0.5, -inf]\n")),
              HasSubstr("sweep values must be finite numbers"));
  EXPECT_EQ(error_of(with_text("[radio.link]\nk = 5e-324\n")),
            "test.toml:2: radio.link.k: 5e-324 is too small: 1/k must be finite");
}

TEST(Config, IntegersThatDoNotFitAreRefusedNotWrapped) {
  EXPECT_THAT(error_of(with_text("[arena.robot_count]\n")), HasSubstr("arena.robot_count: expected an integer"));
  EXPECT_EQ(error_of(with_text("[[arena.obstacle_groups]]\nid_prefix = \"a\"\nradius = 1.0\nshape = \"cylinder\"\n"
                               "max_count = 2147483648\n")),
            "test.toml:5: arena.obstacle_groups[0].max_count: 2147483648 is out of range: must be in [0, 10000]");
  EXPECT_THAT(error_of(with_text("[experiment]\nseed = 18446744073709551615\n")), HasSubstr("test.toml:2:"));
  EXPECT_EQ(error_of(builtin_with({"experiment.seed=18446744073709551615"})),
            "--set experiment.seed=18446744073709551615: experiment.seed: 18446744073709551615 is out of range: "
            "integers must be in [-9223372036854775808, 9223372036854775807]");
  EXPECT_EQ(parse_config(builtin_with({"experiment.seed=9223372036854775807"})).seed, 9223372036854775807u);
}

TEST(Config, BadChoicesListTheValidOnesAndTheNearest) {
  EXPECT_EQ(error_of(with_text("[explorer]\ncohesion = \"mxied\"\n")),
            "test.toml:2: explorer.cohesion: 'mxied' is not one of: none, constant, half, mixed, predictive (did you mean "
            "'mixed'?) (see `mcswarm list`)");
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

// Runs are stored and plotted under link_k: a bursty link with the paper's k in its good state is
// a run at that k, a model without a k is one at 0.
TEST(Config, TheLinkKOfEveryModel) {
  EXPECT_DOUBLE_EQ(link_k(parse_config(with_text("[radio.link]\nmodel = \"gilbert-elliott\"\nk = 0.5\n")).link), 0.5);
  EXPECT_DOUBLE_EQ(link_k(parse_config(with_text("[radio.link]\nmodel = \"perfect\"\n")).link), 0.0);
}

TEST(Config, KeysOfAlternativesNotSelectedAreIgnoredAndOthersStillUnknown) {
  const auto config = parse_config(with_text("[radio.link]\nmodel = \"perfect\"\nk = 0.5\nrange = 3.0\n"));
  EXPECT_EQ(config.link.name(), "perfect");
  EXPECT_THAT(error_of(with_text("[radio.link]\nmodel = \"perfect\"\nrang = 3.0\n")),
              HasSubstr("test.toml:3: unknown key 'radio.link.rang' (did you mean 'range'?)"));
  const auto disc = parse_config(with_text("[radio.link]\nmodel = \"unit-disc\"\nrange = 1.5\nk = 0.5\n"));
  EXPECT_EQ(disc.link.name(), "unit-disc");
  EXPECT_DOUBLE_EQ(std::get<UnitDiscLink>(disc.link.alternative()).range, 1.5);
}

TEST(Config, SetSwitchesEveryAlternativeFromTheBuiltInConfig) {
  EXPECT_EQ(parse_config(builtin_with({"radio.link.model=perfect"})).link.name(), "perfect");
  const auto disc = parse_config(builtin_with({"radio.link.model=unit-disc", "radio.link.range=1.25"}));
  EXPECT_DOUBLE_EQ(std::get<UnitDiscLink>(disc.link.alternative()).range, 1.25);
  EXPECT_EQ(parse_config(builtin_with({"radio.link.model=paper"})).link.name(), "paper");

  const auto naive = parse_config(builtin_with({"radio.mac.protocol=naive-broadcast"}));
  ASSERT_TRUE(std::holds_alternative<NaiveBroadcastSettings>(naive.mac));
  EXPECT_EQ(std::get<NaiveBroadcastSettings>(naive.mac).buffers, (std::vector<std::string>{"position", "coverage"}));
  // The mixed-criticality buffers of a full config are read as names by the naive protocol.
  const ConfigSource spelled_out{file_text(MCSWARM_TESTDATA_DIR "/paper_spelled_out.toml"), "spelled_out.toml",
                                 {parse_assignment("radio.mac.protocol=naive-broadcast")}};
  EXPECT_EQ(std::get<NaiveBroadcastSettings>(parse_config(spelled_out).mac).buffers,
            (std::vector<std::string>{"position", "coverage"}));
  EXPECT_TRUE(std::holds_alternative<MixedCriticalitySettings>(
      parse_config(builtin_with({"radio.mac.protocol=mixed-criticality"})).mac));

  EXPECT_TRUE(std::holds_alternative<NoCohesion>(parse_config(builtin_with({"explorer.cohesion=none"})).cohesion));
  EXPECT_TRUE(std::holds_alternative<ConstantCohesion>(parse_config(builtin_with({"explorer.cohesion=cc"})).cohesion));
  EXPECT_TRUE(std::holds_alternative<HalfCohesion>(parse_config(builtin_with({"explorer.cohesion=half"})).cohesion));
  EXPECT_TRUE(
      std::holds_alternative<MixedCriticalityCohesion>(parse_config(builtin_with({"explorer.cohesion=mixed"})).cohesion));
}

TEST(Config, CohesionParametersAreKeysWithPerPolicyDefaults) {
  EXPECT_DOUBLE_EQ(std::get<ConstantCohesion>(parse_config(builtin_with({"explorer.cohesion=constant"})).cohesion).coefficient, 8.0);
  EXPECT_DOUBLE_EQ(std::get<HalfCohesion>(parse_config(builtin_with({"explorer.cohesion=half"})).cohesion).coefficient, 1.0);
  EXPECT_DOUBLE_EQ(std::get<MixedCriticalityCohesion>(parse_config(builtin_with({})).cohesion).coefficient, 8.0);
  const auto constant = parse_config(builtin_with({"explorer.cohesion=constant", "explorer.constant_coefficient=2.5"}));
  EXPECT_DOUBLE_EQ(std::get<ConstantCohesion>(constant.cohesion).coefficient, 2.5);
  const auto mixed = parse_config(builtin_with({"explorer.mixed_coefficient=4", "explorer.mixed_window_ticks=50"}));
  EXPECT_DOUBLE_EQ(std::get<MixedCriticalityCohesion>(mixed.cohesion).coefficient, 4.0);
  EXPECT_EQ(std::get<MixedCriticalityCohesion>(mixed.cohesion).window, Ticks(50));
  // A sweep over policies from a file that sets the mixed keys leaves the half policy its own default.
  const auto half = parse_config(builtin_with({"explorer.mixed_coefficient=4", "explorer.cohesion=half"}));
  EXPECT_DOUBLE_EQ(std::get<HalfCohesion>(half.cohesion).coefficient, 1.0);
}

TEST(Config, SetTakesAnyTomlValueTablesAndArraysIncluded) {
  const auto buffers = parse_config(builtin_with(
      {R"(radio.mac.buffers=[{name="position", criticality="hi", ttl_ticks=40, target_acks=9}, {name="coverage"}])"}));
  const auto& mac = std::get<MixedCriticalitySettings>(buffers.mac);
  ASSERT_EQ(mac.buffers.size(), 2u);
  EXPECT_EQ(mac.buffers[0].ttl, Ticks(40));
  EXPECT_EQ(mac.buffers[1].criticality, Criticality::kLo);
  EXPECT_EQ(parse_config(builtin_with({R"(radio.link={model="unit-disc", range=2.5})"})).link.name(), "unit-disc");
  EXPECT_EQ(parse_config(builtin_with({R"(explorer.separation=[1, 2, 3, 4, 5, 6, 7])"})).explorer.separation,
            (SeparationPenalties{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(std::get<MixedCriticalitySettings>(parse_config(builtin_with({"radio.mac.expiry=\"always\""})).mac).expiry,
            ExpiryPolicy::kAlways);
  // One value only: a newline cannot smuggle in a second assignment.
  EXPECT_THAT(error_of(builtin_with({"experiment.seed=3\nexperiment.duration_s = 5"})),
              HasSubstr("the value must be one TOML value"));
  EXPECT_THAT(error_of(builtin_with({"radio.link.k=[1, 2"})), HasSubstr("--set radio.link.k=[1, 2: [1, 2 is not a TOML value"));
}

TEST(Config, ErrorsAreBlamedOnWhereTheValueCameFrom) {
  ConfigSource source = builtin_config_source();
  source.overrides.emplace_back("radio.link.k", "-1", "--k -1");
  EXPECT_EQ(error_of(source), "--k -1: radio.link.k: -1 is out of range: must be > 0");
  EXPECT_EQ(error_of(builtin_with({"radio.link.k=-1"})), "--set radio.link.k=-1: radio.link.k: -1 is out of range: must be > 0");
  EXPECT_EQ(error_of(builtin_with({"experiment.typo=1"})),
            "--set experiment.typo=1: unknown key 'experiment.typo'; valid keys in [experiment]: duration_s, seed");
  EXPECT_EQ(error_of(builtin_with({"radio.link.k.x=1"})), "--set radio.link.k.x=1: radio.link.k: expected a number, got a table");
  EXPECT_THAT(error_of(builtin_with({"radio link=1"})), StartsWith("--set radio link=1: 'radio link' is not a key path"));
  const std::vector<Assignment> run = {{"radio.link.k", -0.5}};
  EXPECT_EQ(error_of(builtin_config_source(), run),
            "sweep value radio.link.k=-0.5: radio.link.k: -0.5 is out of range: must be > 0");
  // A check of several keys names where each of them came from.
  EXPECT_EQ(error_of(with_text("[arena]\nhalf_extent = 2.0\n")),
            "test.toml:2: arena.cluster_centre_limit + max(arena.robot_offset_limit, arena.robot_retry_offset_limit) "
            "= 2.9 m must be less than arena.half_extent = 2 m, or robots could start outside the walls");
  ConfigSource both = with_text("[arena]\nhalf_extent = 2.0\n");
  both.overrides.push_back(parse_assignment("arena.cluster_centre_limit=1.5"));
  EXPECT_THAT(error_of(both), StartsWith("--set arena.cluster_centre_limit=1.5, test.toml:2: arena.cluster_centre_limit"));
  EXPECT_THAT(error_of(builtin_with({"arena.robot_count=1"})),
              StartsWith("<built-in paper.toml> with --set arena.robot_count=1: radio.mac: the mixed-criticality MAC needs "
                         "2..1024 nodes, not 1"));
}

TEST(Config, ThePredictivePolicyTakesItsThresholdAndCoefficient) {
  const auto config = parse_config(
      builtin_with({"explorer.cohesion=predictive", "explorer.predictive_threshold=0.002", "explorer.predictive_coefficient=3"}));
  ASSERT_TRUE(std::holds_alternative<PredictiveCohesion>(config.cohesion));
  EXPECT_EQ(std::get<PredictiveCohesion>(config.cohesion).threshold, 0.002);
  EXPECT_EQ(std::get<PredictiveCohesion>(config.cohesion).coefficient, 3.0);
  EXPECT_EQ(std::get<PredictiveCohesion>(parse_config(builtin_with({"explorer.cohesion=pc"})).cohesion).threshold, 0.01);
  EXPECT_THAT(error_of(builtin_with({"explorer.cohesion=predictive", "explorer.predictive_threshold=1.5"})),
              HasSubstr("explorer.predictive_threshold: 1.5 is out of range: must be in [0, 1]"));
}

TEST(Config, InvalidTomlIsReportedWithItsPosition) {
  EXPECT_THAT(error_of(with_text("[experiment\n")), HasSubstr("test.toml:1:"));
}

TEST(Config, OverridesApplyInOrderAndRunAssignmentsLast) {
  ConfigSource source = builtin_config_source();
  source.overrides = {{"explorer.cohesion", std::string("nc")}, {"radio.link.k", 1.0}, {"experiment.seed", std::int64_t{7}}};
  const auto config = parse_config(source);
  EXPECT_TRUE(std::holds_alternative<NoCohesion>(config.cohesion));
  EXPECT_DOUBLE_EQ(link_k(config.link), 1.0);
  EXPECT_EQ(config.seed, 7u);
  const std::vector<Assignment> run = {{"experiment.seed", std::int64_t{9}}};
  EXPECT_EQ(parse_config(source, run).seed, 9u);
}

TEST(Config, SweepAxesKeepTheirOrderAndNameRealKeys) {
  const auto config = parse_config(with_text(
      "[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [1.0, 0.5]\n"
      "[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [3, 5]\n"));
  ASSERT_EQ(config.sweep.size(), 2u);
  EXPECT_EQ(config.sweep[0].values, (std::vector<SweepValue>{1.0, 0.5}));
  EXPECT_EQ(config.sweep[1].values, (std::vector<SweepValue>{std::int64_t{3}, std::int64_t{4}, std::int64_t{5}}));
  EXPECT_THAT(error_of(with_text("[[sweep.axes]]\nkey = \"experiment.seed\"\n")), HasSubstr("give either values"));
  EXPECT_THAT(error_of(with_text("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [5, 3]\n")),
              HasSubstr("last (3) is below first (5)"));
  EXPECT_EQ(error_of(with_text("[[sweep.axes]]\nkey = \"radio.link.kk\"\nvalues = [1.0]\n")),
            "test.toml:2: sweep.axes[0].key: 'radio.link.kk' is not a config key (did you mean 'radio.link.k'?) (any key "
            "of docs/config.md outside arrays of tables can be swept)");
}

TEST(Config, ASweepOverLinkModelsSelectsEachModel) {
  const ConfigSource source = with_text(
      "[radio.link]\nk = 0.5\nrange = 1.5\n"
      "[[sweep.axes]]\nkey = \"radio.link.model\"\nvalues = [\"paper\", \"perfect\", \"unit-disc\"]\n");
  const ExperimentConfig config = parse_config(source);
  const std::vector<RunSpec> runs = expand_sweep(config.sweep);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(parse_config(source, runs[0].assignments).link.name(), "paper");
  EXPECT_DOUBLE_EQ(link_k(parse_config(source, runs[0].assignments).link), 0.5);
  EXPECT_EQ(parse_config(source, runs[1].assignments).link.name(), "perfect");
  EXPECT_EQ(parse_config(source, runs[2].assignments).link.name(), "unit-disc");
  EXPECT_DOUBLE_EQ(std::get<UnitDiscLink>(parse_config(source, runs[2].assignments).link.alternative()).range, 1.5);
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
              HasSubstr("radio.mac.buffers[0].ttl_ticks: expected a number of ticks in [1, 1000000000000] or \"never\""));
  EXPECT_THAT(error_of(with_text("[[radio.mac.buffers]]\ncriticality = \"hi\"\n")),
              HasSubstr("test.toml:1: radio.mac.buffers[0].name: is required"));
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

TEST(Config, AssignmentsFromTheCommandLineKeepTheirText) {
  const Override parsed = parse_assignment("radio.link.k=0.5");
  EXPECT_EQ(parsed.key, "radio.link.k");
  EXPECT_EQ(parsed.value_text, "0.5");
  EXPECT_EQ(parsed.origin, "--set radio.link.k=0.5");
  EXPECT_EQ(parse_assignment("radio.mac.buffers=[{name = \"a=b\"}]").value_text, "[{name = \"a=b\"}]");
  EXPECT_EQ(Override("experiment.seed", SweepValue{std::int64_t{4}}).value_text, "4");
  EXPECT_EQ(Override("explorer.cohesion", SweepValue{std::string("mixed")}).value_text, "\"mixed\"");
  EXPECT_EQ(testing::failure_of([] { (void)parse_assignment("no-equals-sign"); }),
            "--set no-equals-sign: expected key.path=value, e.g. --set radio.link.k=0.5");
  EXPECT_THROW(parse_assignment("=3"), Error);
}

TEST(Config, MissingOrUnreadableFilesAreNamed) {
  EXPECT_EQ(testing::failure_of([] { read_config_file("/nonexistent/paper.toml"); }),
            "cannot read config file '/nonexistent/paper.toml': no such file");
  EXPECT_EQ(testing::failure_of([] { read_config_file("/"); }), "cannot read config file '/': it is a directory");
}

}  // namespace
}  // namespace mcswarm
