// Tests of `mcswarm radio` (apps/mcswarm/command_radio.cpp) and `mcswarm list`
// (apps/mcswarm/command_list.cpp), run as a program: tables, the CSV file, the experiment config
// (--config, --set) giving the former flags' results, the flags as shorthands for keys, other link
// models and MACs, flags that do not fit together, bad files and specs, and help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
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

// The paper's two buffers on a 10-node line at 0.5 m spacing for 300 s, as `mcswarm radio --csv`
// wrote them with its own flags and its own tick loop (mcswarm 0.1.0 at commit 0abdc5c; the same
// numbers as in tests/experiment/radio_experiment_test.cpp).
constexpr std::string_view kCsvHeader =
    "buffer,criticality,ttl_ticks,target_acks,period_ticks,queued,refused,confirmed,delivery_ratio,latency_median_ticks,"
    "latency_p95_ticks,latency_max_ticks,expired,flushed,pending,received_by_all,received_by_all_ratio,"
    "reception_latency_median_ticks,reception_latency_p95_ticks,reception_latency_max_ticks,hi_fraction,switches_to_hi,"
    "switches_to_lo,nodes,duration_ticks,seed\n";
constexpr std::string_view kPaperK025 =
    "position,hi,80,9,100,3000,0,2798,0.9326666666666666,36,78,117,199,0,3,2988,0.996,17,40,98,0.3783066666666667,135,131,10,30000,1\n"
    "coverage,hi,never,9,100,3000,0,2804,0.9346666666666666,78,5589,10089,0,0,196,2808,0.936,56,5575.500000000001,9999,0.3783066666666667,135,131,10,30000,1\n";
constexpr std::string_view kPaperK1 =
    "position,hi,80,9,100,3000,0,34,0.011333333333333334,75.5,85,85,2958,0,8,981,0.327,52,75,110,0.99465,10,0,10,30000,1\n"
    "coverage,hi,never,9,100,3000,0,65,0.021666666666666667,13095,27275.2,29291,0,0,2935,74,0.024666666666666667,11690,27331.199999999997,28485,0.99465,10,0,10,30000,1\n";

// The CSV `mcswarm radio ARGS --csv FILE` writes.
std::string radio_csv(std::vector<std::string> args) {
  const auto path = test::make_temp_file("mcswarm-radio-config-csv");
  args.insert(args.begin(), "radio");
  args.push_back("--csv");
  args.push_back(path.string());
  std::string command_line = test::shell_quote(MCSWARM_CLI_PATH);
  for (const std::string& argument : args) {
    command_line += ' ';
    command_line += test::shell_quote(argument);
  }
  const auto result = test::run_command(command_line);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  std::string csv = test::read_whole_file(path);
  std::filesystem::remove(path);
  return csv;
}

TEST(RadioCli, TheConfigGivesTheResultsOfTheFormerFlagsForThePapersBuffers) {
  for (const auto& [k, rows] : {std::pair{std::string("0.25"), kPaperK025}, std::pair{std::string("1.0"), kPaperK1}}) {
    const std::string expected = std::string(kCsvHeader) + std::string(rows);
    EXPECT_EQ(radio_csv({"--k", k, "--duration", "300"}), expected) << "flags, k " << k;
    EXPECT_EQ(radio_csv({"--set", "radio.link.k=" + k, "--set", "experiment.duration_s=300"}), expected) << "--set, k " << k;
    // Every key spelled out, in a file: the paper's topology and traffic as keys.
    const auto config = test::make_temp_file("mcswarm-radio-config");
    std::ofstream(config) << "[experiment]\nduration_s = 300\nseed = 1\n[arena]\nrobot_count = 10\n"
                             "[radio.link]\nmodel = \"paper\"\nk = " << k << "\n"
                             "[radio.mac]\nprotocol = \"mixed-criticality\"\n"
                             "[[radio.mac.buffers]]\nname = \"position\"\ncriticality = \"hi\"\nttl_ticks = 80\ntarget_acks = 9\n"
                             "[[radio.mac.buffers]]\nname = \"coverage\"\ncriticality = \"hi\"\nttl_ticks = \"never\"\ntarget_acks = 9\n"
                             "[radio_experiment]\nlayout = \"line\"\nspacing = 0.5\nperiod_ticks = [100, 100]\n";
    EXPECT_EQ(radio_csv({"--config", config.string()}), expected) << "--config, k " << k;
    std::filesystem::remove(config);
  }
}

TEST(RadioCli, FlagsAreShorthandsForKeys) {
  const auto flags = run_mcswarm({"radio", "--nodes", "6", "--layout", "circle", "--radius", "2", "--link", "unit-disc",
                                  "--range", "3", "--mac", "naive-broadcast", "--repeats", "1", "--buffer",
                                  "a:hi:80:all:50", "--duration", "3", "--seed", "4"});
  const auto keys = run_mcswarm({"radio", "--set", "arena.robot_count=6", "--set", "radio_experiment.layout=circle",
                                 "--set", "radio_experiment.radius=2", "--set", "radio.link.model=unit-disc", "--set",
                                 "radio.link.range=3", "--set", "radio.mac.protocol=naive-broadcast", "--set",
                                 "radio.mac.repeats=1", "--set", "radio.mac.buffers=[{name = \"a\"}]", "--set",
                                 "radio_experiment.period_ticks=50", "--set", "experiment.duration_s=3", "--set",
                                 "experiment.seed=4"});
  ASSERT_EQ(flags.exit_code, 0) << flags.err;
  ASSERT_EQ(keys.exit_code, 0) << keys.err;
  EXPECT_THAT(flags.out, StartsWith("mcswarm radio: 6 nodes, link unit-disc (range 3 m, pdr 1), MAC naive-broadcast, 3 s"));
  EXPECT_EQ(flags.out, keys.out);
  // A flag and --set of the same key: --set comes last and wins, as in `run`.
  const auto both = run_mcswarm({"radio", "--k", "1", "--set", "radio.link.k=0.5", "--duration", "2"});
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_THAT(both.out, HasSubstr("k 0.5 /m"));
}

TEST(RadioCli, SetSelectsTheOtherLinkModelsAndProtocols) {
  // A measured table that is 1 at every distance is the perfect link: the exact numbers of the
  // loss-free run (RadioExperiment.LossFreeRunGivesTheExactLatencies).
  const auto trace = run_mcswarm({"radio", "--set", "radio.link.model=trace", "--set",
                                  "radio.link.points=[[0.0, 1.0], [10.0, 1.0]]", "--duration", "60"});
  ASSERT_EQ(trace.exit_code, 0) << trace.err;
  EXPECT_THAT(trace.out, StartsWith("mcswarm radio: 10 nodes, link trace, MAC mixed-criticality, 60 s"));
  EXPECT_THAT(trace.out, HasSubstr("15 / 20 / 20  (150 ms)"));
  EXPECT_THAT(trace.out, HasSubstr("HI fraction 0.0000"));

  // Log-distance: the PDR falls with the distance, so a wider line loses more.
  const auto near = run_mcswarm({"radio", "--set", "radio.link.model=log-distance", "--spacing", "0.2", "--duration", "20"});
  const auto far = run_mcswarm({"radio", "--set", "radio.link.model=log-distance", "--spacing", "2", "--duration", "20"});
  ASSERT_EQ(near.exit_code, 0) << near.err;
  ASSERT_EQ(far.exit_code, 0) << far.err;
  EXPECT_THAT(near.out, HasSubstr("link log-distance"));
  const auto hi_fraction = [](const std::string& out) {
    const auto at = out.find("HI fraction ");
    return std::stod(out.substr(at + 12, 6));
  };
  EXPECT_LT(hi_fraction(near.out), hi_fraction(far.out));

  // Flooding over perfect links: no acks, and every message reaches every peer.
  const auto flooding = run_mcswarm({"radio", "--link", "perfect", "--mac", "flooding", "--duration", "10"});
  ASSERT_EQ(flooding.exit_code, 0) << flooding.err;
  EXPECT_THAT(flooding.out, HasSubstr("MAC flooding"));
  EXPECT_THAT(flooding.out, HasSubstr("- (this MAC never confirms)"));
  EXPECT_THAT(flooding.out, HasSubstr("HI fraction 0.0000"));

  // AirTight over perfect links confirms every unicast copy: 9 per message.
  const auto airtight = run_mcswarm({"radio", "--link", "perfect", "--set", "radio.mac.protocol=airtight", "--set",
                                     "radio_experiment.period_ticks=[300, 100]", "--duration", "30"});
  ASSERT_EQ(airtight.exit_code, 0) << airtight.err;
  EXPECT_THAT(airtight.out, HasSubstr("MAC airtight"));
  EXPECT_THAT(airtight.out, HasSubstr("count unicast copies"));
}

TEST(RadioCli, ConfigShowHasTheRadioExperimentTable) {
  const auto result = run_mcswarm({"config", "show", "--set", "radio_experiment.layout=circle"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("[radio_experiment]\nlayout = \"circle\"\nradius = 1.0\nperiod_ticks = 100\n"));
}

TEST(ListCli, ListsTheNodeLayoutsOfTheRadioExperiment) {
  const auto result = run_mcswarm({"list", "--set", "radio_experiment.layout=circle", "--set", "radio_experiment.radius=3"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("Node layouts of mcswarm radio (radio_experiment.layout):\n  line "));
  EXPECT_THAT(result.out, HasSubstr("* circle "));
  EXPECT_THAT(result.out, HasSubstr("radius = 3.0 m"));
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
