// Every bad input a user can give, across commands: a table of command lines, each with the exit
// status it must end with (README, "Exit status": 1 a run or I/O failure, 2 a usage, config or
// input error) and the parts of the message that must name the flag, key or file at fault. Nothing
// may crash, hang, allocate without bound or say "unexpected error".
//
// To add a case, add a row to kBadInputs. `{dir}` in an argument is a folder holding the files of
// kFixtures (and `{dir}/store.sqlite`, a small finished result store); add a fixture there when a
// case needs an input file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace mcswarm::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct BadInput {
  std::string name;                   ///< the test's name
  std::vector<std::string> args;      ///< after the program name; "{dir}" is the fixture folder
  int exit_code;                      ///< 1 (run or I/O failure) or 2 (usage, config or input error)
  std::vector<std::string> messages;  ///< each must appear in stderr
};

std::string repeated(std::string_view part, std::size_t count, std::string_view separator) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) text += separator;
    text += part;
  }
  return text;
}

/// Input files the cases refer to as {dir}/<name>.
const std::vector<std::pair<std::string, std::string>> kFixtures = {
    {"unknown_key.toml", "[experiment]\ndurration_s = 10\n"},
    {"bad_value.toml", "# k must be > 0\n[radio.link]\nk = -1\n"},
    {"bad_type.toml", "[arena]\nrobot_count = \"ten\"\n"},
    {"not_toml.toml", "[radio.link\nk = 0.5\n"},
    {"deep.toml", "[" + repeated("a", 40000, ".") + "]\n"},
    {"huge.toml", "# " + std::string(2 << 20, 'x') + "\n"},
    {"bad_sweep.toml", "[[sweep.axes]]\nkey = \"radio.link.kk\"\nvalues = [0.5]\n"},
    {"huge_sweep.toml", "[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [0, 9223372036854775807]\n"},
    {"huge_count.toml", "[[arena.obstacle_groups]]\nid_prefix = \"b\"\nshape = \"cylinder\"\nradius = 0.1\n"
                        "max_count = 2147483647\n"},
    {"bad_positions.csv", "x,y\n0,0\n0.3;0\n"},
    {"three_positions.csv", "0,0\n0.3,0\n0,0.4\n"},
    {"radio_bad_spacing.toml", "[radio_experiment]\nspacing = -1\n"},
    {"radio_sweep.toml", "[[sweep.axes]]\nkey = \"radio_experiment.spacing\"\nvalues = [0.5, 1.0]\n"},
};

const std::vector<BadInput> kBadInputs = {
    // Commands and flags.
    {"UnknownCommand", {"frobnicate"}, 2, {"unknown command 'frobnicate'", "the commands are: reproduce, arena, run"}},
    {"MistypedCommand", {"rnu"}, 2, {"unknown command 'rnu' (did you mean 'run'?)"}},
    {"NoCommand", {}, 2, {"'mcswarm' needs a command"}},
    {"UnknownConfigCommand", {"config", "frob"}, 2, {"unknown command 'frob' for 'mcswarm config'", "show, docs"}},
    {"MistypedFlag", {"run", "--sed", "3"}, 2, {"mcswarm run: error:", "--sed", "(did you mean '--seed'?)"}},
    {"FlagWithoutValue", {"run", "--k"}, 2, {"mcswarm run: error:", "--k"}},
    {"NegativeK", {"run", "--k", "-1"}, 2, {"--k -1: radio.link.k: -1 is out of range: must be > 0"}},
    {"KNotANumber", {"run", "--k", "abc"}, 2, {"--k abc: radio.link.k: expected a number, got a string"}},
    {"KNotFinite", {"run", "--k", "nan"}, 2, {"--k nan: radio.link.k: nan is not allowed: must be a finite number"}},
    {"SeedTooLarge", {"run", "--seed", "18446744073709551615"}, 2,
     {"--seed 18446744073709551615: experiment.seed: 18446744073709551615 is out of range"}},
    {"SeedNegative", {"run", "--seed", "-1"}, 2, {"--seed -1: experiment.seed: -1 is out of range: must be >= 0"}},
    {"SeedNotAnInteger", {"run", "--seed", "1.5"}, 2, {"--seed 1.5: experiment.seed: expected an integer"}},
    {"DurationZero", {"run", "--duration", "0"}, 2, {"--duration 0: experiment.duration_s: 0 is out of range: must be in [1, 1000000]"}},
    {"DurationOverflows", {"run", "--duration", "99999999999999999999"}, 2, {"--duration 99999999999999999999", "out of range"}},
    {"UnknownPolicy", {"run", "--policy", "lots"}, 2, {"--policy lots: explorer.cohesion: 'lots' is not one of: none, constant"}},
    {"NegativeRobot", {"run", "--robot", "-1"}, 2, {"--robot", "-1 is out of range"}},
    {"MissingRobot", {"run", "--robot", "10", "--duration", "1"}, 2, {"--robot 10 does not exist: the run has robots 0..9"}},
    {"SnapshotNan", {"run", "--snapshot", "nan", "--svg", "{dir}/x.svg"}, 2, {"--snapshot nan: expected a time in seconds >= 0"}},
    {"SnapshotAfterTheEnd", {"run", "--snapshot", "5000", "--svg", "{dir}/x.svg"}, 2, {"--snapshot 5000 is after the end of the run (1200 s)"}},
    {"SnapshotWithoutPicture", {"run", "--snapshot", "5"}, 2, {"--snapshot T needs --svg FILE or --map-csv FILE"}},
    {"TraceBlockWithoutTrace", {"run", "--trace-block", "10"}, 2, {"--trace-block needs --trace FILE"}},
    {"TraceBlockZero", {"run", "--trace", "{dir}/t.trace", "--trace-block", "0"}, 2, {"--trace-block 0: expected seconds > 0 in whole ticks"}},
    {"TraceBlockPartTick", {"run", "--trace", "{dir}/t.trace", "--trace-block", "0.005"}, 2, {"--trace-block 0.005: expected seconds > 0"}},
    {"TraceBlockHuge", {"run", "--trace", "{dir}/t.trace", "--trace-block", "1e300"}, 2, {"--trace-block 1e+300: expected seconds > 0"}},
    // Values given with --set.
    {"SetWithoutEquals", {"run", "--set", "noequals"}, 2, {"--set noequals: expected key.path=value"}},
    {"SetNotAKeyPath", {"run", "--set", "radio link=1"}, 2, {"--set radio link=1: 'radio link' is not a key path"}},
    {"SetUnknownModel", {"run", "--set", "radio.link.model=fog"}, 2, {"--set radio.link.model=fog: radio.link.model: 'fog' is not one of"}},
    {"SetUnknownKey", {"run", "--set", "experiment.durration_s=3"}, 2,
     {"--set experiment.durration_s=3: unknown key 'experiment.durration_s' (did you mean 'duration_s'?)"}},
    {"SetHugeArena", {"run", "--set", "arena.half_extent=1e300"}, 2, {"--set arena.half_extent=1e300: arena.half_extent: 1e+300 is out of range: must be in (0, 50]"}},
    {"SetLargeArena", {"run", "--set", "arena.half_extent=1000"}, 2, {"arena.half_extent: 1000 is out of range"}},
    {"SetHugeObstacleCount",
     {"run", "--set", R"(arena.obstacle_groups=[{id_prefix="a", shape="box", size_x=1, size_y=1, max_count=2147483647}])"},
     2, {"arena.obstacle_groups[0].max_count: 2147483647 is out of range: must be in [0, 10000]"}},
    {"SetBrokenValue", {"run", "--set", "radio.link.k=[1, 2"}, 2, {"--set radio.link.k=[1, 2: [1, 2 is not a TOML value"}},
    {"SetDeepKey", {"run", "--set", repeated("a", 40000, ".") + "=1"}, 2, {"nested more than 32 levels deep"}},
    {"SetTooFewRobots", {"run", "--set", "arena.robot_count=1"}, 2, {"with --set arena.robot_count=1: radio.mac", "2..1024 nodes"}},
    {"SetTargetAcksAboveRobots", {"run", "--set", "arena.robot_count=5"}, 2, {"radio.mac.buffers[0].target_acks must be <= 4"}},
    {"ShowBadValue", {"config", "show", "--set", "radio.link.k=-1"}, 2, {"--set radio.link.k=-1: radio.link.k: -1 is out of range"}},
    {"ListBadValue", {"list", "--set", "explorer.cohesion=mxied"}, 2, {"'mxied' is not one of", "(did you mean 'mixed'?)"}},
    // Config files.
    {"ConfigMissing", {"run", "--config", "/nonexistent/mine.toml"}, 2, {"cannot read config file '/nonexistent/mine.toml': no such file"}},
    {"ConfigIsAFolder", {"run", "--config", "{dir}"}, 2, {"cannot read config file '{dir}': it is a directory"}},
    {"ConfigUnknownKey", {"run", "--config", "{dir}/unknown_key.toml"}, 2,
     {"{dir}/unknown_key.toml:2: unknown key 'experiment.durration_s' (did you mean 'duration_s'?)"}},
    {"ConfigBadValue", {"run", "--config", "{dir}/bad_value.toml"}, 2, {"{dir}/bad_value.toml:3: radio.link.k: -1 is out of range"}},
    {"ConfigBadType", {"sweep", "--config", "{dir}/bad_type.toml", "--db", "{dir}/new.sqlite"}, 2,
     {"{dir}/bad_type.toml:2: arena.robot_count: expected an integer, got a string"}},
    {"ConfigNotToml", {"config", "show", "--config", "{dir}/not_toml.toml"}, 2, {"{dir}/not_toml.toml:1:", "invalid TOML"}},
    {"ConfigTooDeep", {"run", "--config", "{dir}/deep.toml"}, 2, {"{dir}/deep.toml:1: tables, arrays and dotted keys nested more than 32 levels deep"}},
    {"ConfigTooLarge", {"run", "--config", "{dir}/huge.toml"}, 2, {"config file '{dir}/huge.toml' is larger than 1048576 bytes"}},
    {"ConfigEndless", {"run", "--config", "/dev/zero"}, 2, {"config file '/dev/zero' is larger than 1048576 bytes"}},
    {"ConfigBadSweepKey", {"run", "--config", "{dir}/bad_sweep.toml"}, 2, {"{dir}/bad_sweep.toml:2: sweep.axes[0].key: 'radio.link.kk' is not a config key"}},
    {"ConfigHugeSweep", {"sweep", "--config", "{dir}/huge_sweep.toml", "--db", "{dir}/new.sqlite"}, 2, {"sweep.axes[0].range", "has more than 1000000 values"}},
    {"ConfigHugeObstacleCount", {"run", "--config", "{dir}/huge_count.toml"}, 2, {"{dir}/huge_count.toml:5: arena.obstacle_groups[0].max_count"}},
    {"PositionsFileMalformed", {"radio", "--positions", "{dir}/bad_positions.csv", "--duration", "1"}, 2, {"{dir}/bad_positions.csv"}},
    // Other commands' flags.
    {"SweepNoArenas", {"sweep", "--db", "{dir}/new.sqlite", "--arenas", "0"}, 2, {"--arenas: 0 is out of range: must be an integer in [1, 1000000]"}},
    {"SweepNegativeJobs", {"sweep", "--db", "{dir}/new.sqlite", "--jobs", "-1"}, 2, {"--jobs: -1 is out of range"}},
    {"SweepWithoutDb", {"sweep"}, 2, {"mcswarm sweep: error:", "--db is required"}},
    {"ArenaNegativeSeed", {"arena", "--seed", "-3"}, 2, {"--seed", "the seed must be >= 0"}},
    {"ArenaSeedTooLarge", {"arena", "--seed", "18446744073709551616"}, 2, {"--seed", "the seed must be at most 18446744073709551615"}},
    {"RadioTooManyNodes", {"radio", "--nodes", "1025"}, 2, {"--nodes"}},
    {"RadioNegativeSpacing", {"radio", "--spacing", "-1"}, 2, {"--spacing: -1 is out of range: must be a finite number > 0"}},
    // mcswarm radio's keys ([radio_experiment]) and the flags that set them.
    {"RadioSpacingNotANumber", {"radio", "--set", "radio_experiment.spacing=abc"}, 2,
     {"--set radio_experiment.spacing=abc: radio_experiment.spacing: expected a number, got a string"}},
    {"RadioSpacingTooLarge", {"radio", "--set", "radio_experiment.spacing=1000"}, 2,
     {"radio_experiment.spacing: 1000 is out of range: must be in (0, 50]"}},
    {"RadioPeriodZero", {"radio", "--set", "radio_experiment.period_ticks=0"}, 2,
     {"--set radio_experiment.period_ticks=0: radio_experiment.period_ticks: expected a number of ticks in [1, "}},
    {"RadioPeriodNotAnInteger", {"radio", "--set", "radio_experiment.period_ticks=\"often\""}, 2,
     {"radio_experiment.period_ticks: expected a number of ticks"}},
    {"RadioPeriodsForOtherBuffers", {"radio", "--set", "radio_experiment.period_ticks=[100, 100, 100]"}, 2,
     {"--set radio_experiment.period_ticks=[100, 100, 100]: radio_experiment.period_ticks gives 3 periods for the 2 buffers"}},
    {"RadioUnknownLayout", {"radio", "--layout", "hexagon"}, 2,
     {"--layout hexagon: radio_experiment.layout: 'hexagon' is not one of: line, grid, circle, file"}},
    {"RadioPositionsFileMissing", {"radio", "--positions", "{dir}/missing.csv"}, 2,
     {"{dir}/missing.csv: cannot open the positions file"}},
    {"RadioPositionsKeyFileMissing",
     {"radio", "--set", "radio_experiment.layout=file", "--set", "radio_experiment.positions_file={dir}/missing.csv"}, 2,
     {"--set radio_experiment.positions_file={dir}/missing.csv: radio_experiment.positions_file: {dir}/missing.csv: cannot open"}},
    {"RadioPositionsAndNodesDisagree", {"radio", "--positions", "{dir}/three_positions.csv", "--nodes", "4", "--buffer", "a:hi:80:all:100"}, 2,
     {"--positions {dir}/three_positions.csv, --nodes 4: radio_experiment.positions_file '{dir}/three_positions.csv' has 3 positions, but arena.robot_count is 4"}},
    {"RadioConfigBadSpacing", {"radio", "--config", "{dir}/radio_bad_spacing.toml"}, 2,
     {"{dir}/radio_bad_spacing.toml:2: radio_experiment.spacing: -1 is out of range: must be in (0, 50]"}},
    {"RadioDurationNotWhole", {"radio", "--duration", "0.5"}, 2, {"--duration must be between 1 and 1000000 whole seconds"}},
    {"RadioObstacleModel", {"radio", "--link", "obstacle"}, 2,
     {"--link obstacle: radio.link.model = \"obstacle\" has nothing to attenuate in mcswarm radio"}},
    {"RadioUnknownMac", {"radio", "--mac", "aloha"}, 2, {"--mac aloha: radio.mac.protocol: 'aloha' is not one of"}},
    {"RadioBufferForAirTight", {"radio", "--mac", "airtight", "--buffer", "a:hi:80:all:100"}, 2,
     {"--buffer applies only to --mac mixed-criticality, naive-broadcast or flooding"}},
    {"RadioAcksAboveNodes", {"radio", "--nodes", "4", "--buffer", "a:hi:80:5:100"}, 2,
     {"--buffer 'a:hi:80:5:100': ACKS 5 is more than the 3 other nodes could give"}},
    {"RadioNodesBelowTheBuffersAcks", {"radio", "--nodes", "5"}, 2, {"with --nodes 5: radio.mac.buffers[0].target_acks must be <= 4"}},
    {"SweepOverARadioKey", {"sweep", "--config", "{dir}/radio_sweep.toml", "--db", "{dir}/new.sqlite"}, 2,
     {"{dir}/radio_sweep.toml:2: sweep.axes[0].key: 'radio_experiment.spacing' is a key of mcswarm radio"}},
    {"ExportMissingStore", {"export", "--db", "/nonexistent/store.sqlite", "--csv", "{dir}/csv"}, 2, {"--db", "/nonexistent/store.sqlite"}},
    // Outputs that cannot be written: I/O failures (1), found before any work.
    {"RunOutInUnwritablePlace", {"run", "--out", "/proc/x/y.csv"}, 1, {"cannot create the folder '/proc/x' for --out file '/proc/x/y.csv'"}},
    {"RunOutIsAFolder", {"run", "--out", "{dir}"}, 2, {"--out file '{dir}' is a directory"}},
    {"RunOutFull", {"run", "--duration", "2", "--out", "/dev/full", "-q"}, 1, {"--out file '/dev/full': cannot write: No space left on device"}},
    {"RunSvgUnwritable", {"run", "--snapshot", "1", "--svg", "/proc/x/a.svg"}, 1, {"for --svg file '/proc/x/a.svg'"}},
    {"RunMapCsvFull", {"run", "--duration", "2", "--snapshot", "1", "--map-csv", "/dev/full", "-q"}, 1, {"'/dev/full': cannot write: No space left on device"}},
    {"RunTraceFull", {"run", "--duration", "2", "--trace", "/dev/full", "-q"}, 1, {"trace file '/dev/full': cannot write: No space left on device"}},
    {"RadioCsvFull", {"radio", "--duration", "1", "--csv", "/dev/full"}, 1, {"--csv file '/dev/full': cannot write: No space left on device"}},
    {"ShowOutFull", {"config", "show", "--out", "/dev/full"}, 1, {"--out file '/dev/full': cannot write: No space left on device"}},
    {"DocsOutFull", {"config", "docs", "--out", "/dev/full"}, 1, {"--out file '/dev/full': cannot write: No space left on device"}},
    {"ArenaSvgFull", {"arena", "--seed", "1", "--svg", "/dev/full"}, 1, {"'/dev/full': cannot write: No space left on device"}},
    {"ExportCsvUnwritable", {"export", "--db", "{dir}/store.sqlite", "--csv", "/proc/x"}, 1, {"--csv folder '/proc/x'"}},
    {"PlotOutUnwritable", {"plot", "--db", "{dir}/store.sqlite", "--out", "/proc/x"}, 1, {"--out folder '/proc/x'"}},
    {"ReproduceOutUnwritable", {"reproduce", "--out", "/proc/x", "--arenas", "1"}, 1, {"--out folder '/proc/x'"}},
};

class BadInputCli : public ::testing::TestWithParam<BadInput> {
 public:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("mcswarm-bad-inputs-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const auto& [name, text] : kFixtures) std::ofstream(dir_ / name, std::ios::binary) << text;
    const auto store = run_mcswarm({"sweep", "--db", (dir_ / "store.sqlite").string(), "--arenas", "1", "--duration", "1"});
    ASSERT_EQ(store.exit_code, 0) << store.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

 protected:
  static std::string expand(const std::string& text) {
    std::string out = text;
    for (auto at = out.find("{dir}"); at != std::string::npos; at = out.find("{dir}", at)) {
      out.replace(at, 5, dir_.string());
    }
    return out;
  }
  static inline fs::path dir_;
};

TEST_P(BadInputCli, FailsWithItsStatusAndAMessageNamingTheCulprit) {
  const BadInput& input = GetParam();
  std::string command_line = shell_quote(MCSWARM_CLI_PATH);
  for (const std::string& argument : input.args) {
    command_line += ' ';
    command_line += shell_quote(expand(argument));
  }
  const CliResult result = run_command(command_line);
  EXPECT_EQ(result.exit_code, input.exit_code) << result.err;
  for (const std::string& message : input.messages) EXPECT_THAT(result.err, HasSubstr(expand(message)));
  EXPECT_THAT(result.err, Not(HasSubstr("unexpected")));
  EXPECT_THAT(result.err, Not(HasSubstr("internal error")));
  EXPECT_LT(result.err.size(), 2000u) << "messages stay short (no 309-digit numbers, no key lists of huge inputs)";
  EXPECT_EQ(result.err.rfind("mcswarm", 0), 0u) << "every message starts with mcswarm";
  // Nothing half-written is left next to an output.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(BadInputTable, HasAtLeastFortyCases) { EXPECT_GE(kBadInputs.size(), 40u); }

INSTANTIATE_TEST_SUITE_P(Table, BadInputCli, ::testing::ValuesIn(kBadInputs),
                         [](const ::testing::TestParamInfo<BadInput>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace mcswarm::test
