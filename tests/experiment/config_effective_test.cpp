// Tests of the effective config text (a run's identity for the result store) and `config show`:
// the same run gives the same bytes however it is written, any change to the run changes them,
// and reading the text back gives the same settings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/radio/link_channel.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

ConfigSource text_source(std::string text) { return {std::move(text), "test.toml", {}}; }

std::string effective(const ConfigSource& source, std::vector<Assignment> run = {}) {
  return effective_config_text(source, run);
}
std::string effective(std::string text) { return effective(text_source(std::move(text))); }

ConfigSource builtin_with(std::initializer_list<std::string_view> assignments) {
  ConfigSource source = builtin_config_source();
  for (const std::string_view text : assignments) source.overrides.push_back(parse_assignment(text));
  return source;
}

TEST(EffectiveConfig, CommentsLayoutOrderAndSpelledOutDefaultsDoNotChangeIt) {
  const std::string base = effective("[radio.link]\nk = 0.5\n[experiment]\nseed = 7\n");
  EXPECT_EQ(base, effective("# a comment\n[experiment]\n\n  seed = 7   # the seed\n\n[radio.link]\nk = 0.5\n"));
  EXPECT_EQ(base, effective("experiment.seed = 7\nradio.link = {k = 0.5}\n"));
  EXPECT_EQ(base, effective("[experiment]\nseed = 7\nduration_s = 1200\n[radio.link]\nmodel = \"paper\"\nk = 0.5\n"
                            "pdr_max = 0.95\n[explorer]\ncohesion = \"mixed\"\nmixed_window_ticks = 300\n"));
  // The same value written another way: k or dropoff_factor = 1/k, an alias, an integer for a float.
  EXPECT_EQ(base, effective("[experiment]\nseed = 7\n[radio.link]\ndropoff_factor = 2.0\n"));
  EXPECT_EQ(base, effective("[experiment]\nseed = 7\n[radio.link]\nk = 0.5\n[explorer]\ncohesion = \"mc\"\n"));
  EXPECT_EQ(effective("[radio.link]\nd0 = 1\n"), effective("[radio.link]\nd0 = 1.0\n"));
  // Keys of alternatives not selected, and the sweep, are not part of the run.
  EXPECT_EQ(effective("[radio.link]\nmodel = \"perfect\"\n"), effective("[radio.link]\nmodel = \"perfect\"\nk = 0.5\nrange = 9.0\n"));
  EXPECT_EQ(effective(""), effective("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [1, 3]\n"));
  // A flag, --set, a file and a sweep's assignment saying the same thing.
  EXPECT_EQ(effective(builtin_with({"radio.link.k=0.5"})), effective(builtin_config_source(), {{"radio.link.k", 0.5}}));
  EXPECT_EQ(effective(builtin_with({"radio.link.k=0.5"})), effective("[radio.link]\nk = 0.5\n"));
  EXPECT_EQ(effective(builtin_with({"explorer.separation=[40000, 20000, 10000, 4, 1, 0.25, 0.1]"})), effective(""));
  EXPECT_EQ(effective(builtin_with({"radio.mac.slot_table=[\"1,0\", \"0 1\"]", "arena.robot_count=2",
                                    "radio.mac.buffers=[{name=\"position\", target_acks=1}, {name=\"coverage\"}]"})),
            effective(builtin_with({"radio.mac.slot_table=[\"10\", \"01\"]", "arena.robot_count=2",
                                    "radio.mac.buffers=[{name=\"position\", target_acks=1}, {name=\"coverage\"}]"})));
}

TEST(EffectiveConfig, EveryChangeToTheRunChangesIt) {
  const std::string base = effective(builtin_config_source());
  const std::vector<std::string_view> changes = {
      "experiment.duration_s=1199",
      "experiment.seed=2",
      "arena.robot_count=11",
      "arena.min_robot_spacing=0.31",
      "arena.half_extent=3.5",
      "arena.obstacle_groups=[]",
      R"(arena.obstacle_groups=[{id_prefix="b", shape="cylinder", radius=0.2, min_count=1, max_count=2}])",
      "radio.link.k=0.5",
      "radio.link.pdr_max=0.9",
      "radio.link.d0=0.25",
      "radio.link.model=perfect",
      "radio.link.model=unit-disc",
      "radio.mac.switch_threshold_a=6",
      "radio.mac.expiry=always",
      R"(radio.mac.slot_table=["1000000000", "0100000000", "0010000000", "0001000000", "0000100000", "0000010000", "0000001000", "0000000100", "0000000010", "0000000001"])",
      R"(radio.mac.buffers=[{name="position", criticality="hi", ttl_ticks=81, target_acks=9}, {name="coverage", criticality="hi", ttl_ticks="never", target_acks=9}])",
      "radio.mac.protocol=naive-broadcast",
      "explorer.cohesion=none",
      "explorer.cohesion=half",
      "explorer.mixed_coefficient=7.5",
      "explorer.mixed_window_ticks=301",
      "explorer.separation=paper",
      "explorer.frontier_distance=path",
      "explorer.centroid=positions",
      "explorer.empty_centroid=skip",
      "explorer.diagonal_penalty=1.5",
      "explorer.stuck_after_ticks=251",
      "explorer.steering_horizon=0.02",
      "explorer.position_expiry_ticks=99999",
  };
  std::vector<std::string> seen{base};
  for (const std::string_view change : changes) {
    const std::string text = effective(builtin_with({change}));
    EXPECT_NE(text, base) << change;
    for (std::size_t i = 1; i < seen.size(); ++i) {
      EXPECT_NE(text, seen[i]) << change << " gives the same text as another change";
    }
    seen.push_back(text);
  }
  // The alternatives' own keys count once their alternative is selected.
  EXPECT_NE(effective(builtin_with({"radio.link.model=unit-disc"})),
            effective(builtin_with({"radio.link.model=unit-disc", "radio.link.range=2.5"})));
  EXPECT_NE(effective(builtin_with({"radio.mac.protocol=naive-broadcast"})),
            effective(builtin_with({"radio.mac.protocol=naive-broadcast", "radio.mac.repeats=4"})));
  EXPECT_NE(effective(builtin_with({"explorer.cohesion=constant"})),
            effective(builtin_with({"explorer.cohesion=constant", "explorer.constant_coefficient=4"})));
}

TEST(EffectiveConfig, ReadingItBackGivesTheSameSettings) {
  const std::vector<ConfigSource> sources = {
      builtin_config_source(),
      builtin_with({"radio.link.k=0.3", "explorer.cohesion=half", "experiment.seed=12345678901"}),
      builtin_with({"radio.link.model=unit-disc", "radio.link.range=1.7", "radio.mac.protocol=naive-broadcast",
                    "radio.mac.repeats=2", "explorer.separation=[1, 2.5, 3, 4, 5, 6, 1e-7]"}),
      builtin_with({"arena.robot_count=3", R"(radio.mac.slot_table=["100", "010", "001"])",
                    R"(radio.mac.buffers=[{name="position", criticality="lo", ttl_ticks=5, target_acks=2}, {name="coverage"}])",
                    "arena.obstacle_groups=[]", "radio.link.dropoff_factor=49"}),
  };
  for (const ConfigSource& source : sources) {
    const std::string text = effective(source);
    const ConfigSource again = text_source(text);
    EXPECT_EQ(effective(again), text);
    const ExperimentConfig a = parse_config(source);
    const ExperimentConfig b = parse_config(again);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.duration, b.duration);
    EXPECT_EQ(a.link.name(), b.link.name());
    const std::vector<Vec2> pair = {{0.0, 0.0}, {1.234, 0.0}};
    const LinkEnvironment environment{.seed = 1, .node_count = 2, .scene = nullptr};
    EXPECT_EQ(a.link.make_channel(environment)->delivery_probability(Tick(0), NodeId(0), NodeId(1), pair),
              b.link.make_channel(environment)->delivery_probability(Tick(0), NodeId(0), NodeId(1), pair));
    EXPECT_EQ(mac_name(a.mac), mac_name(b.mac));
    EXPECT_EQ(a.cohesion.index(), b.cohesion.index());
    EXPECT_EQ(a.explorer.separation, b.explorer.separation);
    EXPECT_EQ(a.arena.obstacle_groups.size(), b.arena.obstacle_groups.size());
  }
  // The link model stores dropoff_factor = 1/k: the text says k when 1/k reads back exactly (k = 0.3
  // does), else dropoff_factor (1/(1/49) is not 49).
  EXPECT_THAT(effective(sources[0]), HasSubstr("\nk = 0.25\n"));
  EXPECT_THAT(effective(sources[1]), HasSubstr("\nk = 0.3\n"));
  EXPECT_THAT(effective(sources[3]), HasSubstr("\ndropoff_factor = 49.0\n"));
}

TEST(EffectiveConfig, ReadingItBackGivesTheSameRun) {
  ConfigSource source = builtin_with({"explorer.cohesion=constant", "radio.link.k=0.5", "experiment.duration_s=20",
                                      "experiment.seed=5"});
  Simulation original(parse_config(source));
  original.run();
  Simulation again(parse_config(text_source(effective(source))));
  again.run();
  ASSERT_EQ(original.series().size(), 20u);
  ASSERT_EQ(again.series().size(), 20u);
  for (std::size_t i = 0; i < original.series().size(); ++i) {
    EXPECT_EQ(metric_csv_fields(original.series()[i]), metric_csv_fields(again.series()[i])) << i;
  }
}

TEST(EffectiveConfig, HasOnlyTheSelectedAlternativesAndNoSweep) {
  const std::string text = effective(builtin_config_source());
  EXPECT_THAT(text, HasSubstr("[radio.link]\nmodel = \"paper\"\npdr_max = 0.95\nd0 = 0.5\nk = 0.25\n"));
  EXPECT_THAT(text, Not(HasSubstr("\nrange = ")));
  EXPECT_THAT(text, Not(HasSubstr("repeats")));
  EXPECT_THAT(text, Not(HasSubstr("constant_coefficient")));
  EXPECT_THAT(text, Not(HasSubstr("sweep")));
  EXPECT_THAT(text, HasSubstr("mixed_coefficient = 8.0\nmixed_window_ticks = 300\n"));
  const std::string perfect = effective(builtin_with({"radio.link.model=perfect"}));
  EXPECT_THAT(perfect, HasSubstr("[radio.link]\nmodel = \"perfect\"\n\n[radio.mac]"));
}

TEST(ConfigShow, IsTheEffectiveConfigWithTheSweepAndReadsBack) {
  const ConfigSource source = builtin_with({"radio.link.k=0.5"});
  const std::string shown = config_show_text(source);
  EXPECT_THAT(shown, HasSubstr("# The effective config of <built-in paper.toml> with --set radio.link.k=0.5"));
  EXPECT_THAT(shown, HasSubstr("[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [1, 100]\n"));
  EXPECT_THAT(shown, HasSubstr("values = [0.125, 0.25, 0.5, 1.0]"));
  EXPECT_THAT(shown, HasSubstr(effective(source)));
  // Shown, then read as a config: the same effective config, the same sweep.
  const ConfigSource again = text_source(shown);
  const auto body = [](const std::string& text) { return text.substr(text.find("\n\n")); };  // after the comment
  EXPECT_EQ(body(config_show_text(again)), body(shown));
  EXPECT_EQ(expand_sweep(parse_config(again).sweep), expand_sweep(parse_config(source).sweep));
}

}  // namespace
}  // namespace mcswarm
