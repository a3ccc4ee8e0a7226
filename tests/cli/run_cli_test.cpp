// Tests of `mcswarm run` (apps/mcswarm/command_run.cpp): CSV output, summary, snapshots, errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "cli_runner.hpp"
#include "mcswarm/app/cohesion_policy.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(RunCli, TheHelpNamesEveryBuiltInPolicy) {
  const auto help = run_mcswarm({"run", "--help"});
  ASSERT_EQ(help.exit_code, 0);
  const auto policy = help.out.find("Cohesion policy: ");
  ASSERT_NE(policy, std::string::npos);
  const std::string line = help.out.substr(policy, help.out.find('\n', policy) - policy);
  const auto aliases = line.find("(or ");
  ASSERT_NE(aliases, std::string::npos) << line;
  for (const CohesionPolicyInfo& info : kCohesionPolicies) {
    EXPECT_THAT(line.substr(0, aliases), HasSubstr(std::string(info.name))) << line;
    EXPECT_THAT(line.substr(aliases), HasSubstr(std::string(info.alias))) << line;
  }
}

TEST(RunCli, WritesOneRowPerSecondWithAHeader) {
  const auto csv = make_temp_file("run-csv");
  const auto result = run_mcswarm({"run", "--policy", "mc", "--k", "0.5", "--seed", "2", "--duration", "20", "--out", csv.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto lines = lines_of(read_whole_file(csv));
  ASSERT_EQ(lines.size(), 21u);
  EXPECT_EQ(lines[0],
            "time_s,coverage,coverage_union,hi_fraction,messages_sent,messages_confirmed,messages_expired,false_occupied");
  EXPECT_THAT(lines[1], StartsWith("1,"));
  EXPECT_THAT(lines[20], StartsWith("20,"));
  EXPECT_THAT(result.out, HasSubstr("policy mixed, k 0.5, seed 2, 20 s simulated"));
  EXPECT_THAT(result.out, HasSubstr("time in HI:"));
}

TEST(RunCli, SameSeedSameBytes) {
  const auto a = make_temp_file("run-a");
  const auto b = make_temp_file("run-b");
  ASSERT_EQ(run_mcswarm({"run", "--seed", "4", "--duration", "30", "--out", a.string(), "-q"}).exit_code, 0);
  ASSERT_EQ(run_mcswarm({"run", "--seed", "4", "--duration", "30", "--out", b.string(), "-q"}).exit_code, 0);
  EXPECT_EQ(read_whole_file(a), read_whole_file(b));
}

TEST(RunCli, SnapshotDrawsTheMapAndWritesItsCells) {
  const auto svg = make_temp_file("snapshot-svg");
  const auto csv = make_temp_file("snapshot-csv");
  const auto result = run_mcswarm({"run", "--duration", "10", "--snapshot", "5", "--robot", "3", "--svg", svg.string(),
                                   "--map-csv", csv.string(), "-q"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string picture = read_whole_file(svg);
  EXPECT_THAT(picture, StartsWith("<svg"));
  EXPECT_THAT(picture, HasSubstr("node3"));
  const auto cells = lines_of(read_whole_file(csv));
  ASSERT_EQ(cells.size(), 1u + 61u * 61u);
  EXPECT_EQ(cells[0], "cx,cy,status");
}

TEST(RunCli, BadInputIsAClearError) {
  auto result = run_mcswarm({"run", "--policy", "lots", "--duration", "1"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("explorer.cohesion"));
  result = run_mcswarm({"run", "--k", "-1"});
  EXPECT_NE(result.exit_code, 0);
  result = run_mcswarm({"run", "--set", "radio.link.k=0"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("radio.link.k: 0 is out of range: must be > 0"));
  result = run_mcswarm({"run", "--set", "experiment.sead=3"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("unknown key 'experiment.sead'"));
  result = run_mcswarm({"run", "--duration", "5", "--snapshot", "9", "--svg", "/tmp/x.svg"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("after the end of the run"));
  result = run_mcswarm({"run", "--duration", "5", "--robot", "10", "--snapshot", "1", "--svg", "/tmp/x.svg"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("--robot 10 does not exist"));
  result = run_mcswarm({"run", "--config", "/nonexistent.toml"});
  EXPECT_NE(result.exit_code, 0);
  result = run_mcswarm({"run", "--duration", "1", "--out", "/proc/nonexistent-dir/x.csv"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("cannot create the folder '/proc/nonexistent-dir' for --out file"));
}

TEST(RunCli, HelpListsEveryCommand) {
  const auto result = run_mcswarm({"--help"});
  EXPECT_EQ(result.exit_code, 0);
  for (const char* command : {"reproduce", "arena", "run", "sweep", "radio", "export", "plot", "list"}) {
    EXPECT_THAT(result.out, HasSubstr(command)) << command;
  }
  const auto run_help = run_mcswarm({"run", "--help"});
  EXPECT_EQ(run_help.exit_code, 0);
  for (const char* option : {"--config", "--policy", "--k", "--seed", "--duration", "--set", "--out", "--snapshot", "--svg"}) {
    EXPECT_THAT(run_help.out, HasSubstr(option)) << option;
  }
}

}  // namespace
}  // namespace mcswarm::test
