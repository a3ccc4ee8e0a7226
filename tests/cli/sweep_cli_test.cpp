// Tests of `mcswarm sweep` and `mcswarm export` through the program: results independent of --jobs,
// a sweep killed with SIGKILL and resumed ends with exactly the expected rows, mismatched configs
// are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>

#include "cli_runner.hpp"
#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;

// 2 policies x 12 seeds of 200 s: 24 runs, long enough to be killed half way.
constexpr const char* kStudy = R"([experiment]
duration_s = 200
[[sweep.axes]]
key = "explorer.cohesion"
values = ["none", "mixed"]
[[sweep.axes]]
key = "experiment.seed"
range = [1, 12]
)";
constexpr std::size_t kRuns = 24;

std::filesystem::path fresh_dir(std::string_view stem) {
  auto path = make_temp_file(stem);
  std::filesystem::remove(path);
  std::filesystem::create_directories(path);
  return path;
}

std::filesystem::path write_config(const std::filesystem::path& dir, const std::string& text) {
  const auto path = dir / "study.toml";
  std::ofstream(path) << text;
  return path;
}

std::string exported(const std::filesystem::path& db, const std::filesystem::path& dir) {
  const auto result = run_mcswarm({"export", "--db", db.string(), "--csv", dir.string()});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return read_whole_file(dir / "runs.csv") + read_whole_file(dir / "series.csv");
}

TEST(SweepCli, ResultsDoNotDependOnJobs) {
  const auto dir = fresh_dir("sweep-jobs");
  const auto config = write_config(dir, kStudy);
  for (const char* jobs : {"1", "2"}) {
    const auto db = dir / (std::string("jobs") + jobs + ".sqlite");
    const auto result = run_mcswarm({"sweep", "--config", config.string(), "--db", db.string(), "--jobs", jobs,
                                     "--duration", "20"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("24 runs in"));
  }
  EXPECT_EQ(exported(dir / "jobs1.sqlite", dir / "csv1"), exported(dir / "jobs2.sqlite", dir / "csv2"));
  // runs.csv: one row per run with the resolved policy, k, seed and every swept parameter.
  const std::string runs = read_whole_file(dir / "csv1" / "runs.csv");
  EXPECT_THAT(runs, HasSubstr("run_id,policy,k,seed,behaviour_version,experiment.seed,explorer.cohesion\n"));
  EXPECT_THAT(runs, ::testing::ContainsRegex("\n[0-9a-f]{16},none,0.25,1,[0-9]+,1,none\n"));
}

TEST(SweepCli, KilledSweepResumesWithExactlyTheExpectedRows) {
  const auto dir = fresh_dir("sweep-kill");
  const auto config = write_config(dir, kStudy);
  const auto db = dir / "study.sqlite";
  const std::string command = shell_quote(MCSWARM_CLI_PATH) + " sweep --jobs 1 --config " + shell_quote(config.string()) +
                              " --db " + shell_quote(db.string());

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + command + " > /dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until some runs are stored, then kill the sweep without warning.
  std::size_t stored = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (stored < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!std::filesystem::exists(db)) continue;
    try {
      stored = ResultStore::open_existing(db, {.check_integrity = false}).run_ids().size();
    } catch (const std::exception&) {
      // The database may not have its schema yet.
    }
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed; make it longer";
  const std::size_t before_resume = ResultStore::open_existing(db).run_ids().size();
  ASSERT_GE(before_resume, 2u);
  ASSERT_LT(before_resume, kRuns);

  const auto resumed = run_command(command);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.out, HasSubstr(std::to_string(before_resume) + " were already there"));

  const ResultStore store = ResultStore::open_existing(db);
  const auto ids = store.run_ids();
  ASSERT_EQ(ids.size(), kRuns);
  for (const std::string& id : ids) EXPECT_EQ(store.load_series(id).size(), 200u) << "run " << id;
  // A third start has nothing left to do.
  EXPECT_THAT(run_command(command).out, HasSubstr("24 were already there, 0 run now"));
}

TEST(SweepCli, ADatabaseOfAnotherConfigIsRefused) {
  const auto dir = fresh_dir("sweep-mismatch");
  const auto db = dir / "study.sqlite";
  const auto config = write_config(dir, kStudy);
  ASSERT_EQ(run_mcswarm({"sweep", "--config", config.string(), "--db", db.string(), "--duration", "2"}).exit_code, 0);
  const auto result = run_mcswarm({"sweep", "--config", config.string(), "--db", db.string(), "--duration", "3"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.err, HasSubstr("belongs to a study with another base config"));
  EXPECT_THAT(result.err, HasSubstr("duration_s"));
}

TEST(SweepCli, BadArgumentsAreClearErrors) {
  auto result = run_mcswarm({"sweep"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("--db"));
  result = run_mcswarm({"export", "--db", "/nonexistent.sqlite", "--csv", "/tmp/x"});
  EXPECT_NE(result.exit_code, 0);
  result = run_mcswarm({"sweep", "--db", "/tmp/never.sqlite", "--arenas", "0"});
  EXPECT_NE(result.exit_code, 0);
}

}  // namespace
}  // namespace mcswarm::test
