// Tests of `mcswarm trace` and `mcswarm view` through the program: a stored run re-simulated into
// a trace reproduces its stored metrics exactly, an altered store is caught naming the first
// difference, and the viewer page is self-contained and refuses bad traces.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>

#include "cli_runner.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/trace/trace_format.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kStudy = R"([experiment]
duration_s = 20
[[sweep.axes]]
key = "explorer.cohesion"
values = ["none", "mixed"]
[[sweep.axes]]
key = "experiment.seed"
range = [4, 5]
)";

/// A store with the 4 runs of kStudy.
std::filesystem::path stored_study(const std::filesystem::path& dir) {
  std::ofstream(dir / "study.toml") << kStudy;
  const auto db = dir / "study.sqlite";
  const auto result = run_mcswarm({"sweep", "--config", (dir / "study.toml").string(), "--db", db.string(), "--jobs", "2"});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return db;
}

void execute(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  char* message = nullptr;
  EXPECT_EQ(sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK) << (message ? message : "");
  sqlite3_free(message);
  sqlite3_close(handle);
}

TEST(TraceCli, AStoredRunReproducesItsMetricsExactly) {
  const auto dir = fresh_dir("trace-cli");
  const auto db = stored_study(dir);
  const ResultStore store = ResultStore::open_existing(db);
  const std::vector<StoredRun> runs = store.load_runs();
  ASSERT_EQ(runs.size(), 4u);
  for (const StoredRun& info : {runs.front(), runs.back()}) {
    const auto trace_path = dir / (info.run_id + ".trace");
    const auto result = run_mcswarm({"trace", "--db", db.string(), "--run", info.run_id, "-o", trace_path.string()});
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_THAT(result.out, HasSubstr("reproduced: 20 samples equal the stored ones"));
    const Trace trace = read_trace_file(trace_path);
    const std::vector<SecondSample> stored = store.load_series(info.run_id);
    ASSERT_EQ(stored.size(), 20u);
    EXPECT_EQ(first_series_difference(stored, trace_samples(trace)), "");
    EXPECT_EQ(trace.header.policy, info.policy);
    EXPECT_EQ(trace.header.seed, info.seed);
    EXPECT_THAT(trace.header.config_text, HasSubstr(info.policy));
  }
}

TEST(TraceCli, AnAlteredStoreIsCaughtAtItsFirstDifference) {
  const auto dir = fresh_dir("trace-cli-altered");
  const auto db = stored_study(dir);
  std::vector<StoredRun> runs = ResultStore::open_existing(db).load_runs();
  ASSERT_EQ(runs.size(), 4u);
  const std::string altered = runs[2].run_id;
  execute(db, "UPDATE series SET coverage = coverage + 1e-9 WHERE run_id = '" + altered + "' AND time_s >= 7");
  const auto result = run_mcswarm({"trace", "--db", db.string(), "--run", altered, "-o", (dir / "t.trace").string()});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("run " + altered + " of"));
  EXPECT_THAT(result.err, HasSubstr("first at t = 7 s, coverage"));
  // The other runs are untouched and still reproduce.
  EXPECT_EQ(run_mcswarm({"trace", "--db", db.string(), "--run", runs[1].run_id, "-o", (dir / "t1.trace").string()}).exit_code, 0);
}

TEST(TraceCli, AMissingRunIsNamed) {
  const auto dir = fresh_dir("trace-cli-missing");
  const auto db = stored_study(dir);
  const auto result = run_mcswarm({"trace", "--db", db.string(), "--run", "9", "-o", (dir / "t.trace").string()});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("--run 9 is not in"));
  EXPECT_THAT(result.err, HasSubstr("it holds 4 runs"));
}

TEST(ViewCli, ThePageIsSelfContained) {
  const auto dir = fresh_dir("view-cli");
  const auto trace = dir / "run.trace";
  ASSERT_EQ(run_mcswarm({"run", "--duration", "5", "-q", "--trace", trace.string()}).exit_code, 0);
  const auto result = run_mcswarm({"view", trace.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string page = read_whole_file(dir / "run.html");
  EXPECT_THAT(page, HasSubstr("<script type=\"application/octet-stream\" data-trace=\"run.trace\">"));
  EXPECT_THAT(page, HasSubstr("<script type=\"module\">"));
  EXPECT_THAT(page, HasSubstr("class TraceError extends Error"));
  // Nothing from the network: no URLs to fetch, no module imports left, styles inline.
  EXPECT_THAT(page, Not(HasSubstr("http://")));
  EXPECT_THAT(page, Not(HasSubstr("https://")));
  EXPECT_THAT(page, Not(HasSubstr("\nimport ")));
  EXPECT_THAT(page, Not(HasSubstr("\nexport ")));
  EXPECT_THAT(page, Not(HasSubstr("<link")));
  EXPECT_THAT(page, Not(HasSubstr("/*MCSWARM_")));
}

TEST(ViewCli, BadTracesAreRefused) {
  const auto dir = fresh_dir("view-cli-bad");
  const auto csv = dir / "run.csv";
  ASSERT_EQ(run_mcswarm({"run", "--duration", "2", "-q", "--out", csv.string(), "--trace", (dir / "t.trace").string()}).exit_code, 0);
  auto result = run_mcswarm({"view", csv.string()});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("is not an mcswarm trace"));
  const std::string bytes = read_whole_file(dir / "t.trace");
  std::ofstream(dir / "cut.trace", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  result = run_mcswarm({"view", (dir / "cut.trace").string()});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("truncated"));
  const auto t = (dir / "t.trace").string();
  result = run_mcswarm({"view", t, t, t});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("one trace or two"));
  result = run_mcswarm({"view", t, "--png", "50", "--out", (dir / "f.png").string()});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_THAT(result.err, HasSubstr("outside the trace (0 .. 2 s)"));
}

}  // namespace
}  // namespace mcswarm::test
