// Tests of `mcswarm radio` (apps/mcswarm/command_radio.cpp) and `mcswarm list`
// (apps/mcswarm/command_list.cpp), run as a program: tables, the CSV file, flags that do not fit
// together, bad files and specs, and help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using test::run_mcswarm;

TEST(RadioCli, PerfectLinksConfirmEverythingAndNeverGoHi) {
  const auto result = run_mcswarm({"radio", "--link", "perfect", "--duration", "10"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  EXPECT_THAT(result.out, StartsWith("mcswarm radio: 10 nodes, link perfect, MAC mixed-criticality, 10 s (1000 ticks)"));
  // Same arithmetic as the experiment test: position latencies 11..20 ticks, median 15.
  EXPECT_THAT(result.out, HasSubstr("15 / 20 / 20  (150 ms)"));
  EXPECT_THAT(result.out, HasSubstr("HI fraction 0.0000"));
}

TEST(RadioCli, CsvHoldsOneRowPerBuffer) {
  const auto path = test::make_temp_file("mcswarm-radio-csv");
  const auto result = run_mcswarm({"radio", "--k", "1", "--duration", "5", "--buffer", "alarm:hi:80:all:50",
                                   "--buffer", "chat:lo:never:3:20", "--buffer", "bulk:lo:never:all:200", "--csv",
                                   path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("wrote the per-buffer numbers to " + path.string()));
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  EXPECT_THAT(header, StartsWith("buffer,criticality,ttl_ticks,target_acks,period_ticks,queued"));
  std::vector<std::string> rows;
  while (std::getline(in, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_THAT(rows[0], StartsWith("alarm,hi,80,9,50,100,"));  // 10 nodes x 5 s / 0.5 s
  EXPECT_THAT(rows[1], StartsWith("chat,lo,never,3,20,"));
  // bulk: node i queues at 1 + 20 i, 201 + 20 i, 401 + 20 i (<= 500 for i <= 4): 5 x 3 + 5 x 2 = 25
  // offered, each either queued or (LO in HI) refused.
  EXPECT_THAT(rows[2], StartsWith("bulk,lo,never,9,200,"));
  std::vector<std::string> fields;
  std::stringstream row(rows[2]);
  for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
  ASSERT_GT(fields.size(), 6u);
  EXPECT_EQ(std::stoi(fields[5]) + std::stoi(fields[6]), 25);
  std::filesystem::remove(path);
}

TEST(RadioCli, CircleAndFileLayouts) {
  const auto circle = run_mcswarm({"radio", "--layout", "circle", "--radius", "2", "--nodes", "6", "--duration", "2",
                                   "--buffer", "a:hi:80:all:100"});
  ASSERT_EQ(circle.exit_code, 0) << circle.err;
  EXPECT_THAT(circle.out, HasSubstr("     3   -2.000    0.000"));  // node 3 of 6 at 180 degrees

  const auto path = test::make_temp_file("mcswarm-radio-positions");
  std::ofstream(path) << "x,y\n0,0\n0.3,0\n0,0.4\n";
  const auto file = run_mcswarm({"radio", "--positions", path.string(), "--link", "unit-disc", "--range", "0.45",
                                 "--duration", "2", "--buffer", "a:hi:never:all:100"});
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_THAT(file.out, HasSubstr("3 nodes, link unit-disc (range 0.45 m, pdr 1)"));
  std::ofstream(path) << "0,0\n0.3;0\n";
  const auto bad = run_mcswarm({"radio", "--positions", path.string()});
  EXPECT_EQ(bad.exit_code, 2);  // a malformed input file: a usage error
  EXPECT_THAT(bad.err, HasSubstr("mcswarm: error: " + path.string() + ":2: expected two numbers 'x,y'"));
  const auto mismatch = run_mcswarm({"radio", "--positions", path.string(), "--nodes", "4"});
  EXPECT_EQ(mismatch.exit_code, 2);
  std::filesystem::remove(path);
}

TEST(RadioCli, NaiveBroadcastReportsReceiversOnly) {
  const auto result = run_mcswarm({"radio", "--mac", "naive-broadcast", "--repeats", "2", "--duration", "5"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("MAC naive-broadcast"));
  EXPECT_THAT(result.out, HasSubstr("- (this MAC never confirms)"));
}

TEST(RadioCli, FlagsThatDoNotApplyAreErrors) {
  const auto expect_error = [](std::initializer_list<std::string_view> args, const std::string& message) {
    const auto result = run_mcswarm(args);
    EXPECT_NE(result.exit_code, 0);
    EXPECT_THAT(result.err, HasSubstr(message));
  };
  expect_error({"radio", "--link", "perfect", "--k", "1"}, "mcswarm: error: --k applies only to --link paper");
  expect_error({"radio", "--range", "3"}, "--range applies only to --link unit-disc");
  expect_error({"radio", "--repeats", "3"}, "--repeats applies only to --mac naive-broadcast");
  expect_error({"radio", "--mac", "naive-broadcast", "--expiry", "always"}, "--expiry applies only to --mac mixed-criticality");
  expect_error({"radio", "--layout", "circle", "--spacing", "1"}, "--spacing applies only to --layout line");
  expect_error({"radio", "--layout", "file"}, "--layout file needs --positions FILE");
  expect_error({"radio", "--k", "1", "--dropoff-factor", "2"}, "excludes");
  expect_error({"radio", "--pdr-max", "1.5"}, "--pdr-max");
  expect_error({"radio", "--buffer", "a:hi:80:9"}, "--buffer 'a:hi:80:9': expected NAME:CRIT:TTL:ACKS:PERIOD");
  expect_error({"radio", "--buffer", "a:hi:80:all:100", "--buffer", "a:lo:80:all:100"}, "\"a\" is used twice");
  expect_error({"radio", "--duration", "0"}, "--duration must be between");
  expect_error({"radio", "--nodes", "1"}, "--nodes");
}

TEST(RadioCli, HelpDocumentsEveryFlagAndTheTrafficSpec) {
  const auto result = run_mcswarm({"radio", "--help"});
  ASSERT_EQ(result.exit_code, 0);
  for (const char* flag : {"--nodes", "--layout", "--spacing", "--radius", "--positions", "--link", "--k",
                           "--dropoff-factor", "--pdr-max", "--d0", "--range", "--pdr", "--mac", "--threshold-a",
                           "--threshold-b", "--expiry", "--repeats", "--buffer", "--duration", "--seed", "--csv"}) {
    EXPECT_THAT(result.out, HasSubstr(std::string(flag) + " ")) << flag;
  }
  EXPECT_THAT(result.out, HasSubstr("NAME:CRIT:TTL:ACKS:PERIOD"));
  EXPECT_THAT(result.out, HasSubstr("position:hi:80:all:100 and coverage:hi:never:all:100"));
}

TEST(RadioCli, SameSeedSameOutput) {
  const auto a = run_mcswarm({"radio", "--k", "0.5", "--duration", "20", "--seed", "7"});
  const auto b = run_mcswarm({"radio", "--k", "0.5", "--duration", "20", "--seed", "7"});
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
}

TEST(ListCli, ListsEveryExtensionPointWithDefaults) {
  const auto result = run_mcswarm({"list"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* text : {"Link models (radio.link.model)", "paper", "pdr_max = 0.95", "d0 = 0.5 m", "k = 0.25 1/m",
                           "perfect", "unit-disc", "range = 2.0 m", "MAC protocols (radio.mac.protocol)",
                           "mixed-criticality", "switch_threshold_a = 5.0", "switch_threshold_b = 0.5",
                           "expiry = \"hi-only\"", "{name = \"position\", criticality = \"hi\", ttl_ticks = 80, target_acks = 9}",
                           "{name = \"coverage\"", "naive-broadcast", "repeats = 3",
                           "Cohesion policies (explorer.cohesion)", "mixed (mc)", "half_coefficient = 1.0"}) {
    EXPECT_THAT(result.out, HasSubstr(text)) << text;
  }
}

}  // namespace
}  // namespace mcswarm
