// Tests of `mcswarm sweep`, `export` and `merge` through the program: results independent of
// --jobs, a sweep killed with SIGKILL and resumed ends with exactly the expected rows, a study
// grows by its new runs only, two sweeps on one store share the work, a sweep killed while it
// holds a claim has its run taken over, shards merged equal the whole study, mismatched configs
// are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>

#include "cli_runner.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "process_support.hpp"

namespace mcswarm::test {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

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

std::filesystem::path write_config(const std::filesystem::path& dir, const std::string& text) {
  const auto path = dir / "study.toml";
  std::ofstream(path) << text;
  return path;
}

std::string sweep_command(const std::filesystem::path& config, const std::filesystem::path& db,
                          const std::string& more = "") {
  return shell_quote(MCSWARM_CLI_PATH) + " sweep --jobs 1 --config " + shell_quote(config.string()) + " --db " +
         shell_quote(db.string()) + " " + more;
}

// "N run now" of a sweep's report.
// (Found without std::regex, which trips a false -Wmaybe-uninitialized of g++ 12 under sanitizers.)
std::size_t run_now(const std::string& out) {
  const auto suffix = out.find(" run now");
  if (suffix == std::string::npos) return 0;
  auto start = suffix;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(out[start - 1]))) --start;
  if (start == suffix) return 0;
  return std::stoul(out.substr(start, suffix - start));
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
  // runs.csv: one row per run with the resolved policy, k, seed and every config key that varies.
  const std::string runs = read_whole_file(dir / "csv1" / "runs.csv");
  // The mixed policy's own keys are columns too, empty for the runs of the other policy.
  EXPECT_THAT(runs, HasSubstr("run_id,policy,k,seed,behaviour_version,experiment.seed,explorer.cohesion,"
                              "explorer.mixed_coefficient,explorer.mixed_window_ticks\n"));
  EXPECT_THAT(runs, ::testing::ContainsRegex("\n[0-9a-f]{16},none,0.25,1,[0-9]+,1,none,,\n"));
  EXPECT_THAT(runs, ::testing::ContainsRegex("\n[0-9a-f]{16},mixed,0.25,1,[0-9]+,1,mixed,8,300\n"));
}

TEST(SweepCli, GrowingAStudyRunsOnlyTheNewRunsAndEqualsAFreshOne) {
  const auto dir = fresh_dir("sweep-grow");
  const auto config = write_config(dir, kStudy);
  const auto sweep = [&](const std::string& db, const char* arenas) {
    return run_mcswarm({"sweep", "--config", config.string(), "--db", (dir / db).string(), "--arenas", arenas,
                        "--duration", "10", "--jobs", "2"});
  };
  auto result = sweep("grown.sqlite", "2");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("4 runs in"));
  result = sweep("grown.sqlite", "4");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("8 runs in " + (dir / "grown.sqlite").string() + ": 4 were already there, 4 run now"));
  EXPECT_THAT(result.out, ContainsRegex("workers' time: [0-9.]+ % running, [0-9.]+ % storing, [0-9.]+ % handing out "
                                        "runs, [0-9.]+ % waiting for each other"));
  ASSERT_EQ(sweep("fresh.sqlite", "4").exit_code, 0);
  EXPECT_EQ(exported(dir / "grown.sqlite", dir / "grown"), exported(dir / "fresh.sqlite", dir / "fresh"));
  EXPECT_FALSE(std::filesystem::exists(dir / "grown.sqlite-wal")) << "a finished sweep leaves no write-ahead log";
}

TEST(SweepCli, KilledSweepResumesWithExactlyTheExpectedRows) {
  const auto dir = fresh_dir("sweep-kill");
  const auto config = write_config(dir, kStudy);
  const auto db = dir / "study.sqlite";
  const std::string command = sweep_command(config, db);

  Background sweep(command);
  // Wait until some runs are stored, then kill the sweep without warning.
  ASSERT_TRUE(wait_until([&] { return query_number(db, "SELECT count(*) FROM runs") >= 2; }, 60));
  sweep.signal(SIGKILL);
  (void)sweep.wait();
  ASSERT_TRUE(sweep.signalled()) << "the sweep finished before it could be killed; make it longer";
  const auto before_resume = static_cast<std::size_t>(query_number(db, "SELECT count(*) FROM runs"));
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

TEST(SweepCli, TwoConcurrentSweepsOnOneStoreShareTheWorkAndStoreEveryRunOnce) {
  const auto dir = fresh_dir("sweep-two");
  const auto config = write_config(dir, kStudy);
  const auto db = dir / "shared.sqlite";
  Background first(sweep_command(config, db));
  Background second(sweep_command(config, db));
  const CliResult a = first.wait();
  const CliResult b = second.wait();
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  // Every run computed by exactly one of them: the two counts add up, and neither computed a run
  // the other stored.
  EXPECT_EQ(run_now(a.out) + run_now(b.out), kRuns) << a.out << b.out;
  EXPECT_GT(run_now(a.out), 0U) << "the second sweep did everything: nothing was shared";
  EXPECT_GT(run_now(b.out), 0U) << "the first sweep did everything: nothing was shared";
  EXPECT_THAT(a.out + b.out, Not(HasSubstr("computed here too")));
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM runs"), static_cast<std::int64_t>(kRuns));
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM claims"), 0);
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM owners"), 0);

  const auto alone = dir / "alone.sqlite";
  ASSERT_EQ(run_command(sweep_command(config, alone)).exit_code, 0);
  EXPECT_EQ(exported(db, dir / "shared"), exported(alone, dir / "alone"));
}

TEST(SweepCli, ASweepKilledWhileHoldingAClaimHasItsRunTakenOver) {
  const auto dir = fresh_dir("sweep-takeover");
  const auto config = write_config(dir, kStudy);
  const auto db = dir / "shared.sqlite";
  const std::string command = sweep_command(config, db, "--duration 400");
  Background victim(command);
  const std::string victim_claims =
      "SELECT run_id FROM claims WHERE owner LIKE '%:" + std::to_string(victim.pid()) + ":%'";
  ASSERT_TRUE(wait_until([&] { return query_number(db, "SELECT count(*) FROM runs") >= 1; }, 60));
  Background survivor(command);
  ASSERT_TRUE(wait_until([&] { return query_number(db, "SELECT count(DISTINCT owner) FROM claims") == 2; }, 60))
      << "the two sweeps never held claims at the same time";
  // Stop the victim (it stays alive, so its claim stays put), note its claim, then kill it. It
  // holds none in the moment between storing a run and claiming the next: then try again.
  std::vector<std::string> held;
  for (int attempt = 0; attempt < 100 && held.empty(); ++attempt) {
    victim.signal(SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the signal takes effect
    held = query_texts(db, victim_claims);
    if (held.empty()) victim.signal(SIGCONT);
  }
  ASSERT_EQ(held.size(), 1U);
  victim.signal(SIGKILL);
  (void)victim.wait();
  ASSERT_TRUE(victim.signalled());

  const CliResult result = survivor.wait();
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM runs"), static_cast<std::int64_t>(kRuns));
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM runs WHERE run_id = '" + held[0] + "'"), 1)
      << "the killed sweep's run was not taken over";
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM series"), static_cast<std::int64_t>(kRuns) * 400);
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM owners"), 0) << "the dead sweep's owner row was left";
}

TEST(SweepCli, ShardsMergedEqualTheWholeStudy) {
  const auto dir = fresh_dir("sweep-shards");
  const auto config = write_config(dir, kStudy);
  std::vector<std::string> shard_dbs;
  std::size_t runs = 0;
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    const auto db = dir / ("shard" + std::string(1, shard[0]) + ".sqlite");
    const auto result = run_mcswarm({"sweep", "--config", config.string(), "--db", db.string(), "--shard", shard,
                                     "--duration", "10", "--jobs", "2"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("8 runs in"));
    runs += run_now(result.out);
    shard_dbs.push_back(db.string());
  }
  EXPECT_EQ(runs, kRuns);
  auto merged = run_mcswarm({"merge", (dir / "merged.sqlite").string(), shard_dbs[0], shard_dbs[1], shard_dbs[2]});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_THAT(merged.out, HasSubstr("24 runs copied, 0 already there"));
  // A shard merged again is skipped, run by run.
  merged = run_mcswarm({"merge", (dir / "merged.sqlite").string(), shard_dbs[1]});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_THAT(merged.out, HasSubstr("0 runs copied, 8 already there with identical results"));

  const auto whole = dir / "whole.sqlite";
  ASSERT_EQ(run_mcswarm({"sweep", "--config", config.string(), "--db", whole.string(), "--duration", "10"}).exit_code, 0);
  EXPECT_EQ(exported(dir / "merged.sqlite", dir / "merged"), exported(whole, dir / "whole"));

  // A store of another study (other duration) does not merge.
  const auto other = dir / "other.sqlite";
  ASSERT_EQ(run_mcswarm({"sweep", "--config", config.string(), "--db", other.string(), "--duration", "3",
                         "--arenas", "1"})
                .exit_code,
            0);
  const auto refused = run_mcswarm({"merge", (dir / "merged2.sqlite").string(), shard_dbs[0], other.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("belong to different studies"));
  EXPECT_THAT(refused.err, HasSubstr("duration_s"));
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
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.err, HasSubstr("--db: File does not exist: /nonexistent.sqlite"));
  result = run_mcswarm({"sweep", "--db", "/tmp/never.sqlite", "--arenas", "0"});
  EXPECT_NE(result.exit_code, 0);
  result = run_mcswarm({"sweep", "--db", "/tmp/never.sqlite", "--shard", "4/3"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.err, HasSubstr("--shard 4/3: expected I/N with 1 <= I <= N"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/never.sqlite"));
}

}  // namespace
}  // namespace mcswarm::test
