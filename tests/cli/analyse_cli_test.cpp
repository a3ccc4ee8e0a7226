// Tests of `mcswarm analyse` (apps/mcswarm/command_analyse.cpp), run as a program: the tables
// for a loss-free network, the JSON document, --find (the spacing it returns has the threshold as
// its miss probability), the bounds with the injector, --simulate, and flags that do not fit.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using test::run_mcswarm;

std::filesystem::path perfect_config() {
  const auto path = test::make_temp_file("mcswarm-analyse-perfect");
  std::ofstream(path) << "[radio.link]\nmodel = \"perfect\"\n";
  return path;
}

TEST(AnalyseCli, PerfectLinksGiveTheExactLatencies) {
  const auto config = perfect_config();
  const auto result = run_mcswarm({"analyse", "--config", config.string()});
  std::filesystem::remove(config);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Node j waits j ticks (node 0: 10) and is confirmed one round later: 11..20, mean 15.5.
  EXPECT_THAT(result.out, HasSubstr("10 nodes (line, 0.5 m apart), link perfect"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("position +hi +80 +9 +100 +80 +0 +1.00000 +0.00000 +0.00000 +0.00000 +0.000 +15.50 +15 +20 +20 +20"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("coverage +hi +never +9 +100 +- +- +1.00000 .* +25.50 +25 +30 +30 +30"));
  EXPECT_THAT(result.out, HasSubstr("Network: HI fraction 0.00000"));
  // Loss-free: the bounds with F = 0 are the same 20 and 30 ticks from the worst phase.
  EXPECT_THAT(result.out, ::testing::ContainsRegex("position +LO +0 +20 +yes +20 +6"));
}

TEST(AnalyseCli, JsonHasTheDistributions) {
  const auto result = run_mcswarm({"analyse", "--nodes", "10", "--spacing", "0.4", "--k", "0.25", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  const auto& buffers = json["analysis"]["buffers"];
  ASSERT_EQ(buffers.size(), 2u);
  double total = buffers[0]["expired"].get<double>() + buffers[0]["flushed"].get<double>() + buffers[0]["refused"].get<double>() +
                 buffers[0]["unbounded"].get<double>();
  for (const auto& p : buffers[0]["latency_pmf"]) total += p.get<double>();
  EXPECT_NEAR(total, 1.0, 1e-8);
  EXPECT_EQ(json["analysis"]["nodes"].size(), 10u);
  EXPECT_EQ(json["analysis"]["nodes"][4]["method"], "exact");
  EXPECT_TRUE(json["analysis"]["exact"].get<bool>());
  EXPECT_GT(json["analysis"]["hi_fraction"].get<double>(), 0.0);
  EXPECT_EQ(json["bounds"]["rows"][0]["response_ticks"], 20);
  EXPECT_EQ(json["bounds"]["rows"][0]["injector_ticks"], 20);
}

double worst_position_miss(const nlohmann::json& analysis) {
  double worst = 0.0;
  for (const auto& node : analysis["nodes"]) worst = std::max(worst, node["buffers"][0]["miss_probability"].get<double>());
  return worst;
}

TEST(AnalyseCli, FindMaxSpacingReturnsASpacingAtTheThreshold) {
  const auto found = run_mcswarm({"analyse", "--find", "max-spacing", "--deadline", "80", "--miss", "1e-3", "--k", "0.5", "--json"});
  ASSERT_EQ(found.exit_code, 0) << found.err;
  const auto f = nlohmann::json::parse(found.out)["find"];
  const double spacing = f["value"].get<double>();
  EXPECT_GT(spacing, 0.05);
  EXPECT_LT(spacing, 0.5);
  // Analysing the network at that spacing again: the worst node's miss probability is at the
  // threshold (within the 1e-4 relative tolerance of the search) and above it just beyond.
  const std::string at_spacing = fmt::format("{:.17g}", spacing);
  const auto at = run_mcswarm({"analyse", "--k", "0.5", "--spacing", at_spacing, "--json"});
  ASSERT_EQ(at.exit_code, 0) << at.err;
  const double miss = worst_position_miss(nlohmann::json::parse(at.out)["analysis"]);
  EXPECT_LE(miss, 1e-3);
  EXPECT_GT(miss, 0.999e-3);
  const std::string beyond_spacing = fmt::format("{:.17g}", f["above"].get<double>());
  const auto beyond = run_mcswarm({"analyse", "--k", "0.5", "--spacing", beyond_spacing, "--json"});
  EXPECT_GT(worst_position_miss(nlohmann::json::parse(beyond.out)["analysis"]), 1e-3);
}

TEST(AnalyseCli, FindMaxKIsTheWeakestRadioThatMeetsTheDeadline) {
  const auto result = run_mcswarm({"analyse", "--find", "min-k", "--spacing", "0.3", "--miss", "0.01"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("a larger k is a weaker radio: the weakest radio that meets the deadline has k = "));
}

TEST(AnalyseCli, SimulateComparesWithTheRadioExperiment) {
  const auto result = run_mcswarm({"analyse", "--spacing", "0.4", "--k", "0.25", "--simulate", "300", "--warmup", "30", "--runs", "2"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("Against the simulated protocol (the radio experiment on the same network: 2 run(s) of 300 s, seeds 1..2"));
  EXPECT_THAT(result.out, ::testing::ContainsRegex("position +[0-9]+ +0\\.0[0-9]+ +0\\.0[0-9]+ +0\\.0[0-9]+ +0\\.0[0-9]+ \\+- 0\\.0"));
  EXPECT_THAT(result.out, HasSubstr("HI fraction: analysed"));
}

TEST(AnalyseCli, CalibrateAddsTheReplicatesOfTheDesignUnderTheRules) {
  const auto result = run_mcswarm({"analyse", "--spacing", "0.4", "--k", "0.25", "--simulate", "300", "--warmup", "30", "--runs", "2",
                                   "--calibrate", "20", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto doc = nlohmann::json::parse(result.out);
  const auto& simulation = doc.at("simulation");
  EXPECT_EQ(simulation.at("calibration_replicates"), 20);
  for (const auto& b : simulation.at("buffers")) {
    const double tolerance = b.at("rules_ks_tolerance");
    EXPECT_GT(tolerance, 0.0);
    EXPECT_GE(tolerance, b.at("rules_ks_median").get<double>());
    const double p = b.at("rules_ks_p_value");
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    EXPECT_GT(b.at("rules_effective_messages").get<double>(), 0.0);
  }
  const double hi_sd = simulation.at("rules_hi_fraction").at("standard_deviation");
  EXPECT_GE(hi_sd, 0.0);
  const auto text = run_mcswarm({"analyse", "--spacing", "0.4", "--k", "0.25", "--simulate", "300", "--warmup", "30", "--runs", "2",
                                 "--calibrate", "5"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("Calibrated ('rules'): 5 replicates of the same 2 run(s)"));
  EXPECT_THAT(text.out, HasSubstr("rules tol."));
}

TEST(AnalyseCli, BadInputIsAnError) {
  const auto expect_error = [](std::initializer_list<std::string_view> args, const std::string& message) {
    const auto result = run_mcswarm(args);
    EXPECT_NE(result.exit_code, 0);
    EXPECT_THAT(result.err, HasSubstr(message));
  };
  expect_error({"analyse", "--layout", "circle", "--spacing", "1"}, "--spacing applies only to --layout line or grid");
  expect_error({"analyse", "--layout", "file"}, "--layout file needs --positions FILE");
  expect_error({"analyse", "--nodes", "5"}, "radio.mac.buffers[0].target_acks must be <= 4 (the number of other nodes), not 9");
  expect_error({"analyse", "--period", "100", "--period", "50", "--period", "20"}, "--period: give one period for every buffer or one for all (2 buffers), not 3");
  expect_error({"analyse", "--find", "max-spacing", "--layout", "circle"}, "--find max-spacing needs --layout line or grid");
  expect_error({"analyse", "--find", "max-spacing", "--miss", "2"}, "--miss must be a probability in (0, 1), not 2");
  expect_error({"analyse", "--find", "max-spacing", "--target", "nope"}, "--target 'nope' is not one of the MAC buffers");
  expect_error({"analyse", "--buffer", "a:hi:80:all:100", "--period", "5"}, "--period applies only without --buffer");
  expect_error({"analyse", "--saturated", "--simulate", "100"}, "--simulate needs periodic traffic");
  expect_error({"analyse", "--calibrate", "5"}, "--calibrate 5 needs --simulate SECONDS");
}

}  // namespace
}  // namespace mcswarm
