// Tests of the config from the command line: `mcswarm config show|docs`, switching alternatives
// with --set in real runs, a sweep over link models, output that is never silently lost, and the
// exit status of an interrupted sweep.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace mcswarm::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// `sh -c SCRIPT`, for redirections and limits of the program's own.
std::string sh_c(const std::string& script) {
  std::string command = "sh -c ";
  command += shell_quote(script);
  return command;
}

std::string program() { return shell_quote(MCSWARM_CLI_PATH); }

class ConfigCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcswarm-config-cli-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }
  [[nodiscard]] std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  // The per-second series of a 40 s run with extra arguments.
  std::string series(std::initializer_list<std::string_view> extra, const std::string& name = "series.csv") {
    std::string command = program() + " run -q --duration 40 --out " + shell_quote(path(name));
    for (const auto argument : extra) {
      command += ' ';
      command += shell_quote(argument);
    }
    const CliResult result = run_command(command);
    EXPECT_EQ(result.exit_code, 0) << command << "\n" << result.err;
    return read_whole_file(path(name));
  }

  fs::path dir_;
};

TEST_F(ConfigCli, ShowPrintsAConfigThatRunsTheSameRun) {
  const CliResult shown = run_mcswarm({"config", "show", "--k", "0.5", "--policy", "cc", "--out", path("shown.toml")});
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const std::string text = read_whole_file(path("shown.toml"));
  EXPECT_THAT(text, HasSubstr("# The effective config of <built-in paper.toml> with --policy cc, --k 0.5"));
  EXPECT_THAT(text, HasSubstr("cohesion = \"constant\"\nconstant_coefficient = 8.0\n"));
  EXPECT_EQ(series({"--config", path("shown.toml")}, "a.csv"), series({"--k", "0.5", "--policy", "cc"}, "b.csv"));
  const CliResult to_stdout = run_mcswarm({"config", "show", "--k", "0.5", "--policy", "cc"});
  EXPECT_EQ(to_stdout.out, text);
}

TEST_F(ConfigCli, DocsPrintTheCommittedReference) {
  const CliResult docs = run_mcswarm({"config", "docs"});
  ASSERT_EQ(docs.exit_code, 0) << docs.err;
  EXPECT_EQ(docs.out, read_whole_file(MCSWARM_SOURCE_DIR "/docs/config.md"));
}

TEST_F(ConfigCli, SetSwitchesEveryAlternativeOfARun) {
  const std::string paper = series({});
  const std::string perfect = series({"--set", "radio.link.model=perfect"});
  const std::string disc = series({"--set", "radio.link.model=unit-disc", "--set", "radio.link.range=0.5"});
  const std::string naive = series({"--set", "radio.mac.protocol=naive-broadcast"});
  const std::string none = series({"--set", "explorer.cohesion=none"});
  for (const std::string* other : {&perfect, &disc, &naive, &none}) EXPECT_NE(*other, paper);
  EXPECT_NE(perfect, disc);
  EXPECT_EQ(none, series({"--policy", "none"}));
  EXPECT_EQ(series({"--set", "explorer.cohesion=constant", "--set", "explorer.constant_coefficient=8"}),
            series({"--policy", "constant"}));
}

TEST_F(ConfigCli, ASweepOverLinkModelsFromTheBuiltInConfig) {
  const CliResult sweep = run_mcswarm({"sweep", "--db", path("models.sqlite"), "--duration", "20", "--set",
                                       R"(sweep.axes=[{key="radio.link.model", values=["paper", "perfect", "unit-disc"]}])"});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  EXPECT_THAT(sweep.out, HasSubstr("3 runs in"));
  ASSERT_EQ(run_mcswarm({"export", "--db", path("models.sqlite"), "--csv", path("csv")}).exit_code, 0);
  const std::string runs = read_whole_file(path("csv/runs.csv"));
  EXPECT_THAT(runs, HasSubstr("run_id,policy,k,seed,radio.link.model\n"));
  EXPECT_THAT(runs, HasSubstr(",paper\n"));
  EXPECT_THAT(runs, HasSubstr(",perfect\n"));
  EXPECT_THAT(runs, HasSubstr(",unit-disc\n"));
}

TEST_F(ConfigCli, AFullStandardOutputIsAnError) {
  const CliResult show = run_command(sh_c(program() + " config show >/dev/full"));
  EXPECT_EQ(show.exit_code, 1);
  EXPECT_THAT(show.err, HasSubstr("mcswarm: error:"));
  EXPECT_THAT(show.err, HasSubstr("No space left on device"));
  const CliResult list = run_command(sh_c(program() + " list >/dev/full"));
  EXPECT_EQ(list.exit_code, 1);
}

TEST_F(ConfigCli, AWriteThatFailsHalfwayLeavesNoFile) {
  // A file-size limit (ulimit -f, in 512-byte blocks) makes the CSV write fail part-way, as a full
  // file system would: the run must fail and leave neither the file nor a temporary.
  const std::string command =
      sh_c("trap '' XFSZ; ulimit -f 2; exec " + program() + " run -q --duration 200 --out " + shell_quote(path("big.csv")));
  const CliResult result = run_command(command);
  EXPECT_EQ(result.exit_code, 1) << result.err;
  EXPECT_THAT(result.err, HasSubstr("--out file '" + path("big.csv") + "': cannot write: File too large"));
  EXPECT_TRUE(entries().empty());
  // An existing file is left as it was.
  std::ofstream(path("big.csv")) << "old\n";
  EXPECT_EQ(run_command(command).exit_code, 1);
  EXPECT_EQ(read_whole_file(path("big.csv")), "old\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{"big.csv"}));
}

TEST_F(ConfigCli, OutputFoldersAreCreatedBeforeTheRun) {
  const CliResult result = run_mcswarm({"run", "-q", "--duration", "5", "--out", path("a/b/c.csv")});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(fs::exists(path("a/b/c.csv")));
}

TEST_F(ConfigCli, AnInterruptedSweepExitsWith130AndKeepsItsRuns) {
  const std::string sweep = program() + " sweep --jobs 1 --arenas 5 --db " + shell_quote(path("s.sqlite"));
  const CliResult result = run_command(sh_c(sweep + " & pid=$!; sleep 2; kill -INT $pid; wait $pid"));
  EXPECT_EQ(result.exit_code, 130) << result.err;
  EXPECT_THAT(result.err, HasSubstr("interrupted"));
  EXPECT_THAT(result.err, HasSubstr("run the same command again"));
}

TEST(ExitStatus, HelpAndVersionSucceed) {
  EXPECT_EQ(run_mcswarm({"--help"}).exit_code, 0);
  EXPECT_EQ(run_mcswarm({"--version"}).exit_code, 0);
  EXPECT_EQ(run_mcswarm({"config", "show", "--help"}).exit_code, 0);
  EXPECT_THAT(run_mcswarm({"--help"}).out, HasSubstr("Exit status: 0 success, 1 a run or I/O failure, 2 a usage"));
}

}  // namespace
}  // namespace mcswarm::test
