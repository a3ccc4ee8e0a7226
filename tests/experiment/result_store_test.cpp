#include "mcswarm/experiment/result_store.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/batch_runner.hpp"
#include "store_test_support.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using testing::failure_of;

using ::testing::HasSubstr;
using testing::synthetic_run;
using testing::TempDir;

const std::string kConfig =
    "# the paper's experiment, in miniature\n"
    "[radio.link]\n"
    "pdr_max = 0.95\n"
    "d0 = 0.5\n"
    "\n"
    "[sweep]\n"
    "seeds = 3\n";

ExperimentIdentity identity_for(const std::vector<SweepAxis>& axes, std::string config = kConfig) {
  return {std::move(config), "0.1.0", describe_sweep(axes)};
}

// One SQL count, through a connection of its own (independent of ResultStore).
std::int64_t count_rows(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::int64_t count = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) count = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return count;
}

void expect_same_series(const std::vector<SecondSample>& actual, const std::vector<SecondSample>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i)
    for (const MetricColumn& column : kMetricColumns)
      ASSERT_EQ(column_value(actual[i], column), column_value(expected[i], column)) << column.name << " row " << i;
}

TEST(Fnv1a64, TestVectors) {
  // The FNV reference vectors: the empty string hashes to the offset basis.
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  // "a": (0xcbf29ce484222325 ^ 0x61) * 0x100000001b3 mod 2^64.
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(ConfigHash, IgnoresCommentsLayoutAndKeyOrderButNotValues) {
  const std::string reordered = "[sweep]\nseeds=3\n[radio.link]\n  d0 = 0.5   # metres\npdr_max = 0.95\n";
  EXPECT_EQ(config_hash(kConfig), config_hash(reordered));
  EXPECT_NE(config_hash(kConfig), config_hash("[radio.link]\npdr_max = 0.95\nd0 = 0.25\n[sweep]\nseeds = 3\n"));
  EXPECT_EQ(canonical_config_text("b = 1\na = 'x'\n"), "a = 'x'\nb = 1");
  EXPECT_THAT(failure_of([] { (void)config_hash("k = = 1"); }), HasSubstr("config text is not valid TOML (line 1)"));
}

TEST(ResultStore, WrittenRunsReadBackExactly) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.125, 1.0}, 2);
  const auto specs = expand_sweep(axes);
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  EXPECT_TRUE(store.finished_run_ids().empty());

  RunRecord record = synthetic_run(specs[5]);
  record.series[0].coverage = 0.1 + 0.2;              // 0.30000000000000004
  record.series[1].coverage = 5e-324;                 // the smallest subnormal
  record.series[2].messages_sent = (1ULL << 62) + 1;  // needs all 63 bits
  record.wall_seconds = 0.0625;
  store.write_run(record);
  store.write_run(synthetic_run(specs[2]));

  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{2, 5}));
  const auto runs = store.load_runs();
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[1].spec, specs[5]);
  EXPECT_EQ(runs[1].policy, "constant");  // id 5 = policy 1 * 4 + k 0 * 2 + seed index 1
  EXPECT_EQ(runs[1].k, 0.125);
  EXPECT_EQ(runs[1].seed, 2U);
  EXPECT_EQ(runs[1].wall_seconds, 0.0625);
  EXPECT_THAT(runs[1].finished_at, ::testing::MatchesRegex("[0-9]{4}-[0-9]{2}-[0-9]{2}T.*Z"));
  expect_same_series(store.load_series(5), record.series);
  EXPECT_TRUE(store.load_series(7).empty());
}

TEST(ResultStore, AnySweptValueTypeRoundTrips) {
  const TempDir dir;
  const std::vector<SweepAxis> axes{
      {"a.flag", {true}}, {"a.count", {std::int64_t{-4}}}, {"a.rate", {1.5}}, {"a.name", {std::string("x, \"y\"")}}};
  const auto specs = expand_sweep(axes);
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  store.write_run(synthetic_run(specs[0], 3));
  EXPECT_EQ(store.load_runs().at(0).spec, specs[0]);
}

TEST(ResultStore, ReopeningWithTheSameIdentityKeepsTheRuns) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  const auto specs = expand_sweep(axes);
  {
    ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
    store.write_run(synthetic_run(specs[1], 10));
  }
  // Comments and layout do not make another configuration.
  ResultStore store =
      ResultStore::open(dir / "r.sqlite", identity_for(axes, "[sweep]\nseeds=3\n[radio.link]\nd0=0.5\npdr_max=0.95"));
  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{1}));
  EXPECT_EQ(store.meta("config_text"), kConfig);  // stored verbatim, as first written
  EXPECT_EQ(store.meta("program_version"), "0.1.0");
  EXPECT_EQ(store.meta("schema_version"), "1");
}

TEST(ResultStore, AMismatchedConfigIsRefusedWithBothHashesAndTheFirstDifference) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  { (void)ResultStore::open(dir / "results.sqlite", identity_for(axes)); }
  const std::string other = "[radio.link]\npdr_max = 0.95\nd0 = 0.25\n[sweep]\nseeds = 3\n";
  const std::string message =
      failure_of([&] { (void)ResultStore::open(dir / "results.sqlite", identity_for(axes, other)); });
  EXPECT_THAT(message, HasSubstr((dir / "results.sqlite").string() +
                                 fmt::format(" was made by a different configuration (hash {:016x}, this one {:016x}); "
                                             "use another --db or delete it",
                                             config_hash(kConfig), config_hash(other))));
  // Canonical text: "[radio.link]" is line 1 and "d0 = 0.5" line 2.
  EXPECT_THAT(message,
              HasSubstr("line 2 of the canonical config: database has 'd0 = 0.5', this config has 'd0 = 0.25'"));
  // Refusing wrote nothing: the original identity still opens.
  EXPECT_NO_THROW((void)ResultStore::open(dir / "results.sqlite", identity_for(axes)));
}

TEST(ResultStore, AnotherProgramVersionOrSweepIsRefused) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  { (void)ResultStore::open(dir / "r.sqlite", identity_for(axes)); }
  ExperimentIdentity newer = identity_for(axes);
  newer.program_version = "0.2.0";
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open(dir / "r.sqlite", newer); }),
              HasSubstr("was made by mcswarm 0.1.0, this is mcswarm 0.2.0"));
  EXPECT_THAT(
      failure_of([&] { (void)ResultStore::open(dir / "r.sqlite", identity_for(testing::paper_axes({0.5}, 3))); }),
      HasSubstr("was made by a different sweep"));
}

TEST(ResultStore, RefusesFilesThatAreNotMcswarmDatabases) {
  const TempDir dir;
  {
    std::ofstream garbage(dir / "garbage.sqlite");
    garbage << "this is not a database, it is a text file long enough to have a header............";
  }
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open(dir / "garbage.sqlite", identity_for({})); }),
              HasSubstr("garbage.sqlite: SQLite error while "));

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "other.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open(dir / "other.sqlite", identity_for({})); }),
              HasSubstr("other.sqlite is not an mcswarm result database (it has no meta table)"));

  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "missing.sqlite"); }),
              HasSubstr("missing.sqlite: no such result database"));
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.sqlite"));  // and it did not create one
  { std::ofstream empty(dir / "empty.sqlite"); }
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "empty.sqlite"); }),
              HasSubstr("empty.sqlite is not an mcswarm result database (it is empty)"));
}

TEST(ResultStore, OpenExistingReadsWhateverTheIdentity) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 1);
  {
    ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
    store.write_run(synthetic_run(expand_sweep(axes)[3], 4));
  }
  const ResultStore store = ResultStore::open_existing(dir / "r.sqlite");
  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{3}));
}

TEST(ResultStore, ARunIsNeverWrittenTwice) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  const auto specs = expand_sweep(axes);
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  store.write_run(synthetic_run(specs[0], 50));
  EXPECT_THAT(failure_of([&] { store.write_run(synthetic_run(specs[0], 50)); }),
              HasSubstr("run 0 (" + specs[0].key() + ") is already stored"));
  // The same key under another id is a duplicate too.
  RunSpec renumbered = specs[0];
  renumbered.run_id = 99;
  EXPECT_THROW(store.write_run(synthetic_run(renumbered, 50)), Error);
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM series"), 50);
  // The connection is still usable after the failures.
  store.write_run(synthetic_run(specs[1], 50));
  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{0, 1}));
}

TEST(ResultStore, AFailureInsideARunsTransactionLeavesNothingOfIt) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  const auto specs = expand_sweep(axes);
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));

  RunRecord repeated_second = synthetic_run(specs[2], 100);
  repeated_second.series[60].time_s = 60.0;  // a second time_s = 60: primary key violation at row 61
  EXPECT_THROW(store.write_run(repeated_second), Error);

  RunRecord not_a_number = synthetic_run(specs[3], 100);
  not_a_number.series[99].coverage = std::nan("");  // SQLite stores NaN as NULL: NOT NULL fails on the last row
  EXPECT_THAT(failure_of([&] { store.write_run(not_a_number); }),
              HasSubstr("NOT NULL constraint failed: series.coverage"));

  EXPECT_TRUE(store.finished_run_ids().empty());
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM series"), 0);
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM assignments"), 0);
}

TEST(ResultStore, UnfinishedIsTheRestInOrderAndChecksKeys) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 2);
  const auto specs = expand_sweep(axes);  // 8 runs
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  for (const std::size_t id : {1U, 4U, 7U}) store.write_run(synthetic_run(specs[id], 3));
  std::vector<std::size_t> todo;
  for (const RunSpec& spec : store.unfinished(specs)) todo.push_back(spec.run_id);
  EXPECT_EQ(todo, (std::vector<std::size_t>{0, 2, 3, 5, 6}));

  std::vector<RunSpec> changed = specs;
  changed[4].assignments[2].value = std::int64_t{42};
  EXPECT_THAT(
      failure_of([&] { (void)store.unfinished(changed); }),
      HasSubstr("holds run 4 as '" + specs[4].key() + "', but this sweep's run 4 is '" + changed[4].key() + "'"));
  changed[4] = specs[4];
  changed.resize(5);
  EXPECT_THAT(failure_of([&] { (void)store.unfinished(changed); }), HasSubstr("holds run 7 ("));
}

TEST(ResultStore, MetaEntriesAreFreeButTheIdentityIsNot) {
  const TempDir dir;
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for({}));
  EXPECT_EQ(store.meta("link.pdr_max"), std::nullopt);
  store.set_meta("link.pdr_max", "0.95");
  store.set_meta("link.pdr_max", "0.9");
  EXPECT_EQ(store.meta("link.pdr_max"), "0.9");
  EXPECT_THAT(failure_of([&] { store.set_meta("config_hash", "0"); }),
              HasSubstr("meta key 'config_hash' is part of the experiment's identity"));
}

// Parses the simple CSV the export writes (no quoted fields in these tables).
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    auto& row = rows.emplace_back();
    std::string field;
    std::istringstream fields(line);
    while (std::getline(fields, field, ',')) row.push_back(field);
    if (!line.empty() && line.back() == ',') row.emplace_back();
  }
  return rows;
}

TEST(ResultStore, ExportRoundTrips) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.125, 1.0}, 2);
  const auto specs = expand_sweep(axes);
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  std::vector<RunRecord> written;
  for (const std::size_t id : {6U, 0U, 13U}) {  // out of order on purpose
    written.push_back(synthetic_run(specs[id], 30));
    store.write_run(written.back());
  }
  store.export_csv(dir / "csv" / "nested");

  const auto runs = parse_csv(testing::read_file(dir / "csv" / "nested" / "runs.csv"));
  ASSERT_EQ(runs.size(), 4U);
  EXPECT_EQ(runs[0], (std::vector<std::string>{"run_id", "policy", "k", "seed", "explorer.cohesion", "radio.link.k",
                                               "arena.seed"}));
  // Sorted by id; id = policy * 4 + k index * 2 + seed index. Run 6 = (1, 1, 0): constant, k = 1.0
  // (printed "1"), seed 1. Run 13 = (3, 0, 1): mixed, 0.125, seed 2.
  EXPECT_EQ(runs[1], (std::vector<std::string>{"0", "none", "0.125", "1", "none", "0.125", "1"}));
  EXPECT_EQ(runs[2], (std::vector<std::string>{"6", "constant", "1", "1", "constant", "1", "1"}));
  EXPECT_EQ(runs[3], (std::vector<std::string>{"13", "mixed", "0.125", "2", "mixed", "0.125", "2"}));

  const auto series = parse_csv(testing::read_file(dir / "csv" / "nested" / "series.csv"));
  ASSERT_EQ(series.size(), 1U + 3U * 30U);
  std::vector<std::string> header{"run_id"};
  for (const MetricColumn& column : kMetricColumns) header.emplace_back(column.name);
  EXPECT_EQ(series[0], header);
  // Read every number back and compare exactly: the text is the shortest that round-trips.
  const std::vector<const RunRecord*> by_id{&written[1], &written[0], &written[2]};  // ids 0, 6, 13
  for (std::size_t row = 1; row < series.size(); ++row) {
    const RunRecord& record = *by_id[(row - 1) / 30];
    const SecondSample& sample = record.series[(row - 1) % 30];
    ASSERT_EQ(series[row].size(), 1 + kMetricColumns.size());
    EXPECT_EQ(std::stoull(series[row][0]), record.spec.run_id);
    for (std::size_t c = 0; c < kMetricColumns.size(); ++c)
      EXPECT_EQ(std::stod(series[row][c + 1]), column_value(sample, kMetricColumns[c])) << series[row][c + 1];
  }
  EXPECT_EQ(series[1][2], "0.03225806451612903");  // run 0, second 1: coverage 1 / (30 + 0 + 1)
}

TEST(ResultStore, ExportQuotesTextThatNeedsIt) {
  const TempDir dir;
  const std::vector<SweepAxis> axes{{"arena.file", {std::string("a,b \"c\"")}}};
  ResultStore store = ResultStore::open(dir / "r.sqlite", identity_for(axes));
  store.write_run(synthetic_run(expand_sweep(axes)[0], 1));
  store.export_csv(dir / "csv");
  EXPECT_EQ(testing::read_file(dir / "csv" / "runs.csv"),
            "run_id,policy,k,seed,arena.file\n0,none,1,0,\"a,b \"\"c\"\"\"\n");
}

// --- Interruptions: the process dies, the results do not. ---

// The real thing: a child process sweeps into the database and is killed with SIGKILL while it
// works (after it stored at least 2 runs, so most likely while writing or computing another).
// Resuming must end with exactly the expected runs, each with all its rows, and nothing twice.
TEST(ResultStoreInterruption, ResumeAfterKillNineEndsWithExactlyTheExpectedRows) {
  const TempDir dir;
  const auto db = dir / "kill.sqlite";
  const auto axes = testing::paper_axes({0.125, 0.25}, 5);
  const auto specs = expand_sweep(axes);  // 4 x 2 x 5 = 40 runs of 1200 seconds
  const ExperimentIdentity identity = identity_for(axes);
  { (void)ResultStore::open(db, identity); }  // create it before forking, so the parent can poll it

  const auto slow_run = [](const RunSpec& spec) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a sweep long enough to be caught mid-way
    return synthetic_run(spec);
  };
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: sweep until killed. No gtest here; a nonzero exit tells the parent something failed.
    try {
      ResultStore store = ResultStore::open(db, identity);
      run_batch(specs, {.jobs = 2}, slow_run, [&](const RunRecord& record) { store.write_run(record); });
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::size_t seen = 0;
  while (seen < 2 && std::chrono::steady_clock::now() < deadline) {
    seen = ResultStore::open_existing(db).finished_run_ids().size();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_GE(seen, 2U) << "the child stored fewer than 2 runs in 30 s";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the child was not killed mid-sweep (exit status " << status << "), so this test tested nothing";

  // After the kill: every run present is complete, and no row belongs to an absent run.
  std::vector<std::size_t> survivors;
  {
    const ResultStore store = ResultStore::open(db, identity);
    survivors = store.finished_run_ids();
  }
  ASSERT_GE(survivors.size(), 2U);
  ASSERT_LT(survivors.size(), specs.size()) << "the child finished before it was killed";
  const auto n = static_cast<std::int64_t>(survivors.size());
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series"), 1200 * n);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM assignments"), 3 * n);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series WHERE run_id NOT IN (SELECT run_id FROM runs)"), 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM (SELECT run_id FROM series GROUP BY run_id HAVING count(*) != 1200)"),
            0);

  // Resume, as a restarted `mcswarm sweep` does.
  {
    ResultStore store = ResultStore::open(db, identity);
    const auto todo = store.unfinished(specs);
    EXPECT_EQ(todo.size(), specs.size() - survivors.size());
    const BatchOutcome outcome =
        run_batch(todo, {.jobs = 2}, slow_run, [&](const RunRecord& record) { store.write_run(record); });
    EXPECT_EQ(outcome.finished, todo.size());
    EXPECT_TRUE(store.unfinished(specs).empty());
  }

  const ResultStore store = ResultStore::open_existing(db);
  std::vector<std::size_t> all(specs.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  EXPECT_EQ(store.finished_run_ids(), all);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), 40);
  EXPECT_EQ(count_rows(db, "SELECT count(DISTINCT run_key) FROM runs"), 40);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series"), 40 * 1200);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM assignments"), 40 * 3);
  for (const RunSpec& spec : specs) expect_same_series(store.load_series(spec.run_id), synthetic_run(spec).series);
}

// Deterministic: a process dies inside a run's transaction, after part of the run reached the
// file (the page cache is one page, so SQLite spills uncommitted pages into the write-ahead log).
// The run must be absent afterwards, and writable.
TEST(ResultStoreInterruption, ARunWhoseTransactionWasNotCommittedIsAbsent) {
  const TempDir dir;
  const auto db = dir / "uncommitted.sqlite";
  const auto axes = testing::paper_axes({0.5}, 2);
  const auto specs = expand_sweep(axes);
  const ExperimentIdentity identity = identity_for(axes);
  {
    ResultStore store = ResultStore::open(db, identity);
    store.write_run(synthetic_run(specs[0]));
  }  // closing checkpoints the log into the database file and removes it

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    sqlite3* connection = nullptr;
    if (sqlite3_open(db.c_str(), &connection) != SQLITE_OK) _exit(3);
    std::string sql =
        "PRAGMA cache_size = 1; BEGIN IMMEDIATE;"
        "INSERT INTO runs (run_id, run_key, policy, k, seed, wall_seconds) VALUES (7, 'x', 'mixed', 0.5, 2, 0);";
    for (int s = 1; s <= 1200; ++s)
      sql += fmt::format("INSERT INTO series VALUES (7, {}, 0.5, 0.5, 0, 1, 1, 0, 0);", s);
    if (sqlite3_exec(connection, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) _exit(4);
    raise(SIGKILL);  // dies with the transaction open
    _exit(5);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child exit status " << status;
  const auto wal = std::filesystem::path(db.string() + "-wal");
  ASSERT_TRUE(std::filesystem::exists(wal));
  EXPECT_GT(std::filesystem::file_size(wal), 0U) << "nothing of the uncommitted run reached the disk";

  ResultStore store = ResultStore::open(db, identity);
  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{0}));
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series WHERE run_id = 7"), 0);
  store.write_run(synthetic_run(specs[7]));
  EXPECT_EQ(store.finished_run_ids(), (std::vector<std::size_t>{0, 7}));
}

}  // namespace
}  // namespace mcswarm
