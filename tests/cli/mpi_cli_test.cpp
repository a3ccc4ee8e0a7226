// Tests of `mpirun -n 3 mcswarm sweep --mpi` on this machine (oversubscribed, allowed as root as CI
// runs): the export equals a one-thread sweep's byte for byte; a job killed with SIGKILL mid-study
// (mpirun alone, or every process of the job) and started again ends with every run exactly once.
// Built only when MPI is (MCSWARM_MPIEXEC is the mpiexec CMake found).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "cli_runner.hpp"
#include "process_support.hpp"
#include "../test_support.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

#ifdef MCSWARM_MPIEXEC

// 2 policies x 9 seeds: 18 runs, short.
constexpr const char* kStudy = R"([experiment]
duration_s = 60
[[sweep.axes]]
key = "explorer.cohesion"
values = ["none", "mixed"]
[[sweep.axes]]
key = "experiment.seed"
range = [1, 9]
)";
constexpr std::int64_t kRuns = 18;

// Under AddressSanitizer the ranks run without leak detection: OpenMPI 4.1 leaves allocations of
// its dynamically loaded components behind at MPI_Finalize (LeakSanitizer reports them with
// unknown frames, so no suppression can name them). Memory errors and undefined behaviour are
// still fatal.
#if MCSWARM_SANITIZED  // the sanitize preset (any compiler)
constexpr const char* kRankEnvironment = "env ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 ";
#else
constexpr const char* kRankEnvironment = "";
#endif

std::string mpirun(int ranks, const std::filesystem::path& config, const std::filesystem::path& db,
                   const std::string& more = "") {
  return std::string(kRankEnvironment) + MCSWARM_MPIEXEC + " -n " + std::to_string(ranks) +
         " --oversubscribe --allow-run-as-root " +
         shell_quote(MCSWARM_CLI_PATH) + " sweep --mpi --jobs 1 --config " + shell_quote(config.string()) + " --db " +
         shell_quote(db.string()) + " " + more;
}

std::filesystem::path study_in(const std::filesystem::path& dir) {
  std::ofstream(dir / "study.toml") << kStudy;
  return dir / "study.toml";
}

TEST(MpiCli, ThreeRanksGiveTheExportOfOneThread) {
  const auto dir = fresh_dir("mpi-same");
  const auto config = study_in(dir);
  const CliResult mpi = run_command(mpirun(3, config, dir / "mpi.sqlite"));
  ASSERT_EQ(mpi.exit_code, 0) << mpi.out << mpi.err;
  EXPECT_THAT(mpi.out, HasSubstr("18 runs in " + (dir / "mpi.sqlite").string() + ": 0 were already there, 18 run now"));
  const CliResult one = run_mcswarm({"sweep", "--jobs", "1", "--config", config.string(), "--db", (dir / "one.sqlite").string()});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(exported(dir / "mpi.sqlite", dir / "mpi"), exported(dir / "one.sqlite", dir / "one"));

  // One rank: rank 0 runs the study itself. A second job finds everything done.
  const CliResult alone = run_command(mpirun(1, config, dir / "alone.sqlite", "--arenas 2"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_THAT(alone.out, HasSubstr("4 runs in"));
  const CliResult again = run_command(mpirun(3, config, dir / "mpi.sqlite"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.out, HasSubstr("18 were already there, 0 run now"));
}

TEST(MpiCli, ABadConfigIsReportedOnceAndEndsTheJob) {
  const auto dir = fresh_dir("mpi-bad");
  std::ofstream(dir / "bad.toml") << "[experiment]\nduration_s = -1\n";
  const CliResult result = run_command(mpirun(3, dir / "bad.toml", dir / "bad.sqlite"));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(mcswarm::testing::count_of(result.err, "experiment.duration_s"), 1U) << result.err;
}

// Starts the study, kills the job once at least `stored` runs are stored (with `kill` given the
// job), makes sure nothing of it is left, starts it again, and checks every run is there once.
void kill_and_restart(const std::string& stem, const std::function<void(Background&)>& kill) {
  const auto dir = fresh_dir(stem);
  const auto config = study_in(dir);
  const auto db = dir / "study.sqlite";
  const std::string job = mpirun(3, config, db, "--duration 300");
  {
    Background first(job);
    ASSERT_TRUE(wait_until([&] { return query_number(db, "SELECT count(*) FROM runs") >= 2; }, 120))
        << "the job stored fewer than 2 runs in 120 s";
    kill(first);
    (void)first.wait();
    ASSERT_TRUE(wait_until([&] { return first.session_members().empty(); }, 60))
        << "processes of the killed job were still running after 60 s";
  }
  const std::int64_t before = query_number(db, "SELECT count(*) FROM runs");
  ASSERT_LT(before, kRuns) << "the job finished before it was killed";

  const CliResult restarted = run_command(job);
  ASSERT_EQ(restarted.exit_code, 0) << restarted.out << restarted.err;
  EXPECT_THAT(restarted.out, HasSubstr(std::to_string(before) + " were already there"));
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM runs"), kRuns);
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM series"), kRuns * 300);
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM (SELECT run_id FROM series GROUP BY run_id HAVING count(*) != 300)"),
            0);
  EXPECT_EQ(query_number(db, "SELECT count(*) FROM claims"), 0);
}

TEST(MpiCli, AJobWhoseMpirunIsKilledCompletesWhenStartedAgain) {
  kill_and_restart("mpi-kill-mpirun", [](Background& job) { job.signal(SIGKILL); });
}

TEST(MpiCli, AJobKilledWholeCompletesWhenStartedAgain) {
  kill_and_restart("mpi-kill-all", [](Background& job) { job.kill_all(SIGKILL); });
}

// The program loads OpenMPI only for `sweep --mpi` (apps/mcswarm/mpi_module.hpp): the libraries
// the dynamic loader maps at its start (as ldd lists them) include none of OpenMPI's, while the
// MPI module next to it does link them.
TEST(MpiModule, OnlySweepMpiLoadsOpenMpi) {
  const CliResult at_start = run_command("ldd " + shell_quote(MCSWARM_CLI_PATH));
  ASSERT_EQ(at_start.exit_code, 0) << at_start.err;
  EXPECT_THAT(at_start.out, HasSubstr("libfmt"));  // the listing is there
  EXPECT_THAT(at_start.out, Not(HasSubstr("libmpi")));
  EXPECT_THAT(at_start.out, Not(HasSubstr("libopen-pal")));
  const CliResult module_needs = run_command("ldd " + shell_quote(MCSWARM_MPI_MODULE_PATH));
  EXPECT_THAT(module_needs.out, HasSubstr("libmpi")) << module_needs.err;
}

// A program whose MPI module is missing (copied on its own) says so and which file it looked for.
TEST(MpiModule, AMissingModuleIsAClearError) {
  const auto dir = fresh_dir("mpi-no-module");
  std::filesystem::copy_file(MCSWARM_CLI_PATH, dir / "mcswarm");
  const CliResult result = run_command(shell_quote((dir / "mcswarm").string()) + " sweep --mpi --db " +
                                       shell_quote((dir / "x.sqlite").string()) + " --arenas 1");
  EXPECT_EQ(result.exit_code, 1);
  const std::string module_name = std::filesystem::path(MCSWARM_MPI_MODULE_PATH).filename().string();
  EXPECT_THAT(result.err, HasSubstr("--mpi: cannot load mcswarm's MPI module " + (dir / module_name).string() + ": "));
  EXPECT_THAT(result.err, HasSubstr("No such file"));
}

#else

TEST(MpiCli, NotBuiltWithoutMpi) {
  const CliResult result = run_mcswarm({"sweep", "--mpi", "--db", "/tmp/mcswarm-no-mpi.sqlite"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.err, HasSubstr("--mpi: this mcswarm was built without MPI"));
}

#endif

}  // namespace
}  // namespace mcswarm::test
