// Tests of the result store (experiment/result_store.hpp): runs identified by what they are, read
// back exactly, stored once, refused stores (other study, other behaviour version, damaged, not a
// store), checkpoints, copies without their -wal file, locks, exports and merges, and runs
// surviving kill -9.
#include "mcswarm/experiment/result_store.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <thread>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/result_store_claims.hpp"
#include "store_test_support.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using testing::failure_of;
using testing::identified_sweep;
using testing::store_synthetic;
using testing::synthetic_config;
using testing::synthetic_run;
using testing::synthetic_study;
using testing::TempDir;
using ::testing::HasSubstr;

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

void execute(const std::filesystem::path& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

void expect_same_series(const std::vector<SecondSample>& actual, const std::vector<SecondSample>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i)
    for (const MetricColumn& column : kMetricColumns)
      ASSERT_EQ(column_value(actual[i], column), column_value(expected[i], column)) << column.name << " row " << i;
}

ErrorKind kind_of_failure(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.kind();
  }
  ADD_FAILURE() << "no error";
  return ErrorKind::kRuntime;
}

TEST(RunIdFor, IsTheHashOfTheBehaviourVersionAndTheConfigAsSixteenHexDigits) {
  EXPECT_EQ(run_id_for("a = 1\n", 3), fmt::format("{:016x}", fnv1a64("behaviour_version = 3\na = 1\n")));
  EXPECT_THAT(run_id_for("", 1), ::testing::MatchesRegex("[0-9a-f]{16}"));
  EXPECT_NE(run_id_for("a = 1\n", 3), run_id_for("a = 1\n", 4));
  EXPECT_NE(run_id_for("a = 1\n", 3), run_id_for("a = 2\n", 3));
}

TEST(ResultStore, WrittenRunsReadBackExactly) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.125, 1.0}, 2));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  EXPECT_TRUE(store.run_ids().empty());

  RunRecord record = synthetic_run(specs[5]);
  record.series[0].coverage = 0.1 + 0.2;              // 0.30000000000000004
  record.series[1].coverage = 5e-324;                 // the smallest subnormal
  record.series[2].messages_sent = (1ULL << 62) + 1;  // needs all 63 bits
  record.wall_seconds = 0.0625;
  EXPECT_TRUE(store.write_run(record, synthetic_config(specs[5])));
  EXPECT_TRUE(store_synthetic(store, specs[2]));

  std::vector<std::string> expected_ids{specs[2].run_id, specs[5].run_id};
  std::sort(expected_ids.begin(), expected_ids.end());
  EXPECT_EQ(store.run_ids(), expected_ids);
  const auto runs = store.load_runs();
  ASSERT_EQ(runs.size(), 2U);
  const StoredRun& run = runs[0].run_id == specs[5].run_id ? runs[0] : runs[1];
  EXPECT_EQ(run.policy, "constant");  // position 5 = policy 1 * 4 + k 0 * 2 + seed index 1
  EXPECT_EQ(run.k, 0.125);
  EXPECT_EQ(run.seed, 2U);
  EXPECT_EQ(run.behaviour_version, kBehaviourVersion);
  EXPECT_EQ(run.program_version, "test");
  EXPECT_EQ(run.config_text, synthetic_config(specs[5]));
  EXPECT_EQ(run.wall_seconds, 0.0625);
  EXPECT_THAT(run.finished_at, ::testing::MatchesRegex("[0-9]{4}-[0-9]{2}-[0-9]{2}T.*Z"));
  expect_same_series(store.load_series(specs[5].run_id), record.series);
  EXPECT_TRUE(store.load_series(specs[7].run_id).empty());
}

TEST(ResultStore, ReopeningTheSameStudyKeepsTheRuns) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  {
    ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
    store_synthetic(store, specs[1], 10);
  }
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  EXPECT_EQ(store.run_ids(), (std::vector<std::string>{specs[1].run_id}));
  EXPECT_EQ(store.study_config_text(), synthetic_study().config_text);
  EXPECT_EQ(store.meta("schema_version"), "2");
  EXPECT_EQ(store.meta("created_by"), "test");
}

TEST(ResultStore, AStoreOfAnotherBaseConfigIsRefusedWithTheFirstDifference) {
  const TempDir dir;
  { (void)ResultStore::open_study(dir / "results.sqlite", {"a = 1\nb = 2\n", kBehaviourVersion, "test"}); }
  const auto open_other = [&] {
    (void)ResultStore::open_study(dir / "results.sqlite", {"a = 1\nb = 3\n", kBehaviourVersion, "test"});
  };
  const std::string message = failure_of(open_other);
  EXPECT_THAT(message, HasSubstr((dir / "results.sqlite").string() + " belongs to a study with another base config"));
  EXPECT_THAT(message, HasSubstr("line 2 of the canonical config: the store has 'b = 2', this config has 'b = 3'"));
  EXPECT_THAT(message, HasSubstr("make it a sweep axis"));
  EXPECT_EQ(kind_of_failure(open_other), ErrorKind::kUsage);
  // Refusing wrote nothing: the original study still opens.
  EXPECT_NO_THROW((void)ResultStore::open_study(dir / "results.sqlite", {"a = 1\nb = 2\n", kBehaviourVersion, "test"}));
}

TEST(ResultStore, RunsOfAnotherBehaviourVersionAreNotMixedUnlessAsked) {
  const TempDir dir;
  const auto axes = testing::paper_axes({0.5}, 1);
  {
    ResultStore old_store = ResultStore::open_study(dir / "r.sqlite", synthetic_study(7));
    for (const RunSpec& spec : testing::identified(expand_sweep(axes), 7)) store_synthetic(old_store, spec, 5);
  }
  const auto open_newer = [&] { (void)ResultStore::open_study(dir / "r.sqlite", synthetic_study(8)); };
  EXPECT_THAT(failure_of(open_newer),
              HasSubstr("holds 4 runs of behaviour version 7; this program computes behaviour version 8"));
  EXPECT_THAT(failure_of(open_newer), HasSubstr("--allow-mixed-versions"));
  EXPECT_EQ(kind_of_failure(open_newer), ErrorKind::kUsage);

  ResultStore mixed = ResultStore::open_study(dir / "r.sqlite", synthetic_study(8), {.allow_mixed_versions = true});
  const auto newer = testing::identified(expand_sweep(axes), 8);
  EXPECT_TRUE(store_synthetic(mixed, newer[0], 5));  // the same run under another behaviour: another id
  EXPECT_EQ(mixed.behaviour_versions(), (std::map<int, std::size_t>{{7, 4}, {8, 1}}));
}

TEST(ResultStore, RefusesFilesThatAreNotStores) {
  const TempDir dir;
  {
    std::ofstream garbage(dir / "garbage.sqlite");
    garbage << "this is not a database, it is a text file long enough to have a header............";
  }
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_study(dir / "garbage.sqlite", synthetic_study()); }),
              HasSubstr("garbage.sqlite is not an SQLite database"));
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "garbage.sqlite"); }),
              HasSubstr("garbage.sqlite is not an SQLite database"));

  execute(dir / "other.sqlite", "CREATE TABLE t (x)");
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_study(dir / "other.sqlite", synthetic_study()); }),
              HasSubstr("other.sqlite is not an mcswarm result store (it has no meta table)"));

  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "missing.sqlite"); }),
              HasSubstr("missing.sqlite: no such result store"));
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.sqlite"));  // and it did not create one
  { std::ofstream empty(dir / "empty.sqlite"); }
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "empty.sqlite"); }),
              HasSubstr("empty.sqlite is not an mcswarm result store (it has no tables)"));

  // A store of the first schema (runs numbered by their place in the sweep).
  execute(dir / "v1.sqlite",
          "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT); INSERT INTO meta VALUES ('schema_version', '1')");
  const auto open_v1 = [&] { (void)ResultStore::open_study(dir / "v1.sqlite", synthetic_study()); };
  EXPECT_THAT(failure_of(open_v1), HasSubstr("v1.sqlite is a result store of schema version 1"));
  EXPECT_THAT(failure_of(open_v1), HasSubstr("run the sweep into a new --db"));
  EXPECT_EQ(kind_of_failure(open_v1), ErrorKind::kUsage);
}

// Overwrites the page at `fraction` of the file with random bytes: a damaged b-tree page.
void flip_bytes(const std::filesystem::path& path, double fraction) {
  const auto size = std::filesystem::file_size(path);
  constexpr std::size_t kPage = 4096;
  const std::size_t page = static_cast<std::size_t>(static_cast<double>(size / kPage) * fraction);
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(page * kPage));
  std::mt19937 random(42);
  for (std::size_t i = 0; i < kPage; ++i) file.put(static_cast<char>(random()));
}

TEST(ResultStore, ADamagedStoreIsRefusedBeforeItIsTrusted) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 5));
  {
    ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
    for (const RunSpec& spec : specs) store_synthetic(store, spec, 600);
    store.checkpoint();
  }
  ASSERT_GT(std::filesystem::file_size(dir / "r.sqlite"), 100U * 4096U);
  flip_bytes(dir / "r.sqlite", 0.5);
  const auto open_for_sweep = [&] { (void)ResultStore::open_study(dir / "r.sqlite", synthetic_study()); };
  EXPECT_THAT(failure_of(open_for_sweep), HasSubstr("r.sqlite is damaged"));
  EXPECT_THAT(failure_of(open_for_sweep), HasSubstr("copy it again together with its -wal file"));
  EXPECT_EQ(kind_of_failure(open_for_sweep), ErrorKind::kUsage);
  EXPECT_THAT(failure_of([&] { (void)ResultStore::open_existing(dir / "r.sqlite"); }), HasSubstr("is damaged"));
}

TEST(ResultStore, ARunIsStoredOnce) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  EXPECT_TRUE(store_synthetic(store, specs[0], 50));
  EXPECT_FALSE(store_synthetic(store, specs[0], 50));  // already there: nothing written
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM series"), 50);
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM runs"), 1);
  // A record whose id is not the hash of its identity is refused.
  RunSpec forged = specs[1];
  forged.run_id = specs[0].run_id;
  EXPECT_THAT(failure_of([&] { store.write_run(synthetic_run(forged, 50), synthetic_config(specs[1])); }),
              HasSubstr("does not have the id of its identity"));
  // The connection is still usable after the failures.
  EXPECT_TRUE(store_synthetic(store, specs[1], 50));
  EXPECT_EQ(store.run_ids().size(), 2U);
}

TEST(ResultStore, AFailureInsideARunsTransactionLeavesNothingOfIt) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());

  RunRecord repeated_second = synthetic_run(specs[2], 100);
  repeated_second.series[60].time_s = 60.0;  // a second time_s = 60: primary key violation at row 61
  EXPECT_THROW(store.write_run(repeated_second, synthetic_config(specs[2])), Error);

  RunRecord not_a_number = synthetic_run(specs[3], 100);
  not_a_number.series[99].coverage = std::nan("");  // SQLite stores NaN as NULL: NOT NULL fails on the last row
  EXPECT_THAT(failure_of([&] { store.write_run(not_a_number, synthetic_config(specs[3])); }),
              HasSubstr("NOT NULL constraint failed: series.coverage"));

  EXPECT_TRUE(store.run_ids().empty());
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM series"), 0);
}

TEST(ResultStore, MetaEntriesAreFreeButTheIdentityIsNot) {
  const TempDir dir;
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  EXPECT_EQ(store.meta("link.pdr_max"), std::nullopt);
  store.set_meta("link.pdr_max", "0.95");
  store.set_meta("link.pdr_max", "0.9");
  EXPECT_EQ(store.meta("link.pdr_max"), "0.9");
  EXPECT_THAT(failure_of([&] { store.set_meta("config_hash", "0"); }),
              HasSubstr("meta key 'config_hash' is part of the study's identity"));
}

TEST(ResultStore, ACheckpointLeavesTheSqliteFileComplete) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 3));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  for (const RunSpec& spec : specs) store_synthetic(store, spec, 100);
  store.checkpoint();
  EXPECT_EQ(std::filesystem::file_size(dir / "r.sqlite-wal"), 0U);
  // The .sqlite file alone, copied while the store is still open, has every run.
  std::filesystem::copy_file(dir / "r.sqlite", dir / "copy.sqlite");
  const ResultStore copy = ResultStore::open_existing(dir / "copy.sqlite");
  EXPECT_EQ(copy.run_ids().size(), specs.size());
  EXPECT_TRUE(copy.warnings().empty());
}

// --- Locks held by others: waited for with a bound, then a runtime error, never a crash. ---

TEST(ResultStoreLocks, AWriteLockHeldTooLongIsARuntimeErrorAndAShortOneIsWaitedFor) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  ResultStore impatient =
      ResultStore::open_study(dir / "r.sqlite", synthetic_study(), {.busy_timeout = std::chrono::milliseconds(200)});
  ResultStore patient =
      ResultStore::open_study(dir / "r.sqlite", synthetic_study(), {.busy_timeout = std::chrono::milliseconds(10'000)});
  sqlite3* other = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "r.sqlite").c_str(), &other), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(other, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);

  const auto write = [&] { store_synthetic(impatient, specs[0], 10); };
  EXPECT_THAT(failure_of(write), HasSubstr("the database stayed locked by another process for more than 0.2 s"));
  EXPECT_EQ(kind_of_failure(write), ErrorKind::kRuntime);

  std::jthread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    sqlite3_exec(other, "COMMIT", nullptr, nullptr, nullptr);
  });
  EXPECT_TRUE(store_synthetic(patient, specs[1], 10));
  release.join();
  sqlite3_close(other);
}

// --- Copies made without the -wal file. ---

TEST(ResultStore, AStoreCopiedWithoutItsLogWhileASweepWroteItIsSaidToBeIncomplete) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 3));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  // A writer on another machine, last heard of long ago.
  execute(dir / "r.sqlite",
          "INSERT INTO owners (owner, host, machine, pid, process_start, heartbeat) VALUES ('x', 'h', 'm', 1, '1', 0)");
  store.checkpoint();  // the owner row reaches the .sqlite file; the runs below stay in the log
  for (const RunSpec& spec : specs) store_synthetic(store, spec, 100);
  std::filesystem::copy_file(dir / "r.sqlite", dir / "copy.sqlite");
  ASSERT_FALSE(std::filesystem::exists(dir / "copy.sqlite-wal"));

  const ResultStore read = ResultStore::open_existing(dir / "copy.sqlite");
  ASSERT_EQ(read.warnings().size(), 1U);
  EXPECT_THAT(read.warnings()[0], HasSubstr("copy.sqlite lists sweeps that were writing it but has no -wal file"));
  EXPECT_LT(read.run_ids().size(), specs.size());

  // A sweep on the copy says the same.
  std::filesystem::copy_file(dir / "r.sqlite", dir / "copy2.sqlite");
  EXPECT_EQ(ResultStore::open_study(dir / "copy2.sqlite", synthetic_study()).warnings().size(), 1U);

  // A store whose listed writer is alive is in use, not a copy: no warning.
  const auto in_use = dir / "in_use.sqlite";
  std::filesystem::copy_file(dir / "r.sqlite", in_use);
  const Claimant me = this_process();
  execute(in_use, fmt::format("UPDATE owners SET machine = '{}', pid = {}, process_start = '{}'", me.machine, me.pid,
                              me.process_start));
  std::filesystem::remove(in_use.string() + "-wal");
  EXPECT_TRUE(ResultStore::open_existing(in_use).warnings().empty());
}

// --- Exports. ---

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

TEST(ResultStoreExport, RoundTripsWithTheConfigKeysThatDifferAsColumns) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.125, 1.0}, 2));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  std::vector<RunRecord> written;
  for (const std::size_t position : {13U, 0U, 6U}) {  // out of order on purpose
    written.push_back(synthetic_run(specs[position], 30));
    store.write_run(written.back(), synthetic_config(specs[position]));
  }
  EXPECT_EQ(store.export_csv(dir / "csv" / "nested"), 3U);

  const auto runs = parse_csv(testing::read_file(dir / "csv" / "nested" / "runs.csv"));
  ASSERT_EQ(runs.size(), 4U);
  // study.name is the same in every run: no column. The others differ, in key order.
  EXPECT_EQ(runs[0], (std::vector<std::string>{"run_id", "policy", "k", "seed", "behaviour_version", "arena.seed",
                                               "explorer.cohesion", "radio.link.k"}));
  const std::string version = std::to_string(kBehaviourVersion);
  // Sorted by policy, k, seed. Position 6 = (1, 1, 0): constant, k = 1.0 (printed "1"), seed 1.
  // Position 13 = (3, 0, 1): mixed, 0.125, seed 2.
  EXPECT_EQ(runs[1], (std::vector<std::string>{specs[6].run_id, "constant", "1", "1", version, "1", "constant", "1"}));
  EXPECT_EQ(runs[2], (std::vector<std::string>{specs[13].run_id, "mixed", "0.125", "2", version, "2", "mixed", "0.125"}));
  EXPECT_EQ(runs[3], (std::vector<std::string>{specs[0].run_id, "none", "0.125", "1", version, "1", "none", "0.125"}));

  const auto series = parse_csv(testing::read_file(dir / "csv" / "nested" / "series.csv"));
  ASSERT_EQ(series.size(), 1U + 3U * 30U);
  std::vector<std::string> header{"run_id"};
  for (const MetricColumn& column : kMetricColumns) header.emplace_back(column.name);
  EXPECT_EQ(series[0], header);
  // Read every number back and compare exactly: the text is the shortest that round-trips.
  const std::vector<const RunRecord*> in_order{&written[2], &written[0], &written[1]};  // constant, mixed, none
  for (std::size_t row = 1; row < series.size(); ++row) {
    const RunRecord& record = *in_order[(row - 1) / 30];
    const SecondSample& sample = record.series[(row - 1) % 30];
    ASSERT_EQ(series[row].size(), 1 + kMetricColumns.size());
    EXPECT_EQ(series[row][0], record.spec.run_id);
    for (std::size_t c = 0; c < kMetricColumns.size(); ++c)
      EXPECT_EQ(std::stod(series[row][c + 1]), column_value(sample, kMetricColumns[c])) << series[row][c + 1];
  }
  EXPECT_EQ(series[61][2], "0.03225806451612903");  // position 0, second 1: coverage 1 / (30 + 0 + 1)
  // Nothing but the two files is left in the folder.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "csv" / "nested"), {}), 2);
}

TEST(ResultStoreExport, QuotesTextThatNeedsIt) {
  const TempDir dir;
  const std::vector<SweepAxis> axes{{"arena.file", {std::string("a,b \"c\""), std::string("plain")}}};
  const auto specs = identified_sweep(axes);
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  for (const RunSpec& spec : specs) store_synthetic(store, spec, 1);
  store.export_csv(dir / "csv");
  const std::string runs = testing::read_file(dir / "csv" / "runs.csv");
  EXPECT_THAT(runs, HasSubstr("run_id,policy,k,seed,behaviour_version,arena.file\n"));
  EXPECT_THAT(runs, HasSubstr(",\"a,b \"\"c\"\"\"\n"));
}

class ResultStoreWhere : public ::testing::Test {
 protected:
  void SetUp() override {
    specs_ = identified_sweep(testing::paper_axes({0.25, 1.0}, 3));  // 24 runs
    store_.emplace(ResultStore::open_study(dir_ / "r.sqlite", synthetic_study()));
    for (const RunSpec& spec : specs_) store_synthetic(*store_, spec, 2);
  }
  std::size_t count(std::string_view where) { return store_->export_csv(dir_ / "csv", RunFilter::parse(where)); }
  std::string failure(std::string_view where) {
    return failure_of([&] { (void)count(where); });
  }

  TempDir dir_;
  std::vector<RunSpec> specs_;
  std::optional<ResultStore> store_;
};

TEST_F(ResultStoreWhere, SelectsByShortNamesAndConfigKeys) {
  EXPECT_EQ(count("policy=mixed"), 6U);
  EXPECT_EQ(count("policy=mixed,k=0.25"), 3U);
  EXPECT_EQ(count("k=1"), 12U);    // an integer matches the float 1.0
  EXPECT_EQ(count("k=1.0"), 12U);
  EXPECT_EQ(count("seed=2,policy=none"), 2U);
  EXPECT_EQ(count("explorer.cohesion=half,arena.seed=3"), 2U);
  EXPECT_EQ(count("radio.link.k=0.25"), 12U);
  EXPECT_EQ(count("study.name=synthetic"), 24U);
  EXPECT_EQ(count(fmt::format("behaviour_version={}", kBehaviourVersion)), 24U);
  EXPECT_EQ(count("policy=frobnicate"), 0U);  // a value no run has: an empty selection
  // The columns do not depend on the selection.
  EXPECT_THAT(testing::read_file(dir_ / "csv" / "runs.csv"), HasSubstr("arena.seed,explorer.cohesion,radio.link.k\n"));
  const auto rows = parse_csv(testing::read_file(dir_ / "csv" / "runs.csv"));
  EXPECT_EQ(rows.size(), 1U);
}

TEST_F(ResultStoreWhere, ABadKeyOrValueIsAUsageErrorNamingIt) {
  EXPECT_THAT(failure("polcy=mixed"),
              HasSubstr("--where polcy=mixed: 'polcy' is neither a short name (policy, k, seed, behaviour_version) "
                        "nor a key of the stored runs' configs"));
  EXPECT_THAT(failure("radio.link=1"), HasSubstr("radio.link is a table of the config; name one of its keys"));
  EXPECT_THAT(failure("k=abc"), HasSubstr("--where k=abc: k is a number in the stored runs, and abc is a string"));
  EXPECT_THAT(failure("seed=1.5"), HasSubstr("seed is an integer in the stored runs, and 1.5 is a number"));
  EXPECT_THAT(failure("explorer.cohesion=3"), HasSubstr("explorer.cohesion is a string in the stored runs"));
  EXPECT_THAT(failure("policy"), HasSubstr("--where: 'policy' is not a condition; expected key=value"));
  EXPECT_THAT(failure("policy=mixed,"), HasSubstr("--where: '' is not a condition"));
  EXPECT_EQ(kind_of_failure([&] { (void)count("polcy=mixed"); }), ErrorKind::kUsage);
}

TEST(ResultStoreExport, AnUnwritableTargetIsARuntimeErrorAndLeavesNoFile) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  for (const RunSpec& spec : specs) store_synthetic(store, spec, 5);
  const auto into_proc = [&] { (void)store.export_csv("/proc/x"); };
  EXPECT_THAT(failure_of(into_proc), HasSubstr("cannot create export folder '/proc/x'"));
  EXPECT_EQ(kind_of_failure(into_proc), ErrorKind::kRuntime);

  // series.csv cannot replace a folder of that name: refused before anything is written, and
  // neither temporary files nor a new runs.csv are left.
  std::filesystem::create_directories(dir / "csv" / "series.csv" / "occupied");
  EXPECT_THAT(failure_of([&] { (void)store.export_csv(dir / "csv"); }), HasSubstr("series.csv' is a directory"));
  std::vector<std::string> left;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "csv")) left.push_back(entry.path().filename());
  EXPECT_EQ(left, (std::vector<std::string>{"series.csv"})) << "temporary or partial files were left";
}

// --- Merges. ---

TEST(MergeStores, ShardsMergeIntoTheWholeAndDuplicatesAreSkipped) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5, 1.0}, 3));  // 24 runs
  {
    ResultStore whole = ResultStore::open_study(dir / "whole.sqlite", synthetic_study());
    ResultStore a = ResultStore::open_study(dir / "a.sqlite", synthetic_study());
    ResultStore b = ResultStore::open_study(dir / "b.sqlite", synthetic_study());
    a.set_meta("link.pdr_max", "0.95");
    whole.set_meta("link.pdr_max", "0.95");
    for (std::size_t i = 0; i < specs.size(); ++i) {
      store_synthetic(whole, specs[i], 20);
      store_synthetic(i % 2 == 0 ? a : b, specs[i], 20);
      if (i % 5 == 0) store_synthetic(i % 2 == 0 ? b : a, specs[i], 20);  // some runs in both shards
    }
  }
  const MergeOutcome outcome = merge_stores(dir / "merged.sqlite", {dir / "a.sqlite", dir / "b.sqlite"});
  EXPECT_EQ(outcome.copied, 24U);
  EXPECT_EQ(outcome.duplicates, 5U);
  const ResultStore merged = ResultStore::open_existing(dir / "merged.sqlite");
  merged.export_csv(dir / "merged");
  ResultStore::open_existing(dir / "whole.sqlite").export_csv(dir / "whole");
  EXPECT_EQ(testing::read_file(dir / "merged" / "runs.csv"), testing::read_file(dir / "whole" / "runs.csv"));
  EXPECT_EQ(testing::read_file(dir / "merged" / "series.csv"), testing::read_file(dir / "whole" / "series.csv"));
  EXPECT_EQ(merged.meta("link.pdr_max"), "0.95");
  // Merging again adds nothing.
  EXPECT_EQ(merge_stores(dir / "merged.sqlite", {dir / "a.sqlite"}).copied, 0U);
}

TEST(MergeStores, ConflictingResultsOtherStudiesAndOtherBehavioursAreRefusedAndNothingIsMerged) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  {
    ResultStore a = ResultStore::open_study(dir / "a.sqlite", synthetic_study());
    ResultStore b = ResultStore::open_study(dir / "b.sqlite", synthetic_study());
    for (const RunSpec& spec : specs) store_synthetic(a, spec, 10);
    RunRecord changed = synthetic_run(specs[7], 10);
    changed.series[4].coverage += 1e-12;  // a few bits of one sample
    b.write_run(changed, synthetic_config(specs[7]));
    ResultStore other = ResultStore::open_study(dir / "other.sqlite", {"study.name = \"another\"\n", kBehaviourVersion, "t"});
    ResultStore newer = ResultStore::open_study(dir / "newer.sqlite", synthetic_study(kBehaviourVersion + 1));
    store_synthetic(newer, testing::identified({specs[0]}, kBehaviourVersion + 1)[0], 10);
  }
  EXPECT_THAT(failure_of([&] { (void)merge_stores(dir / "out.sqlite", {dir / "a.sqlite", dir / "b.sqlite"}); }),
              HasSubstr("merge: run " + specs[7].run_id + " (mixed k=0.5 seed=2) is in " +
                        (dir / "b.sqlite").string() + " and in another input or the output with different results"));
  EXPECT_EQ(count_rows(dir / "out.sqlite", "SELECT count(*) FROM runs"), 0) << "a refused merge wrote runs";

  EXPECT_THAT(failure_of([&] { (void)merge_stores(dir / "out2.sqlite", {dir / "a.sqlite", dir / "other.sqlite"}); }),
              HasSubstr("belong to different studies"));
  const auto mixed = [&] { (void)merge_stores(dir / "out3.sqlite", {dir / "a.sqlite", dir / "newer.sqlite"}); };
  EXPECT_THAT(failure_of(mixed), HasSubstr("merge: the inputs hold runs of different behaviour versions"));
  EXPECT_EQ(kind_of_failure(mixed), ErrorKind::kUsage);
  EXPECT_EQ(merge_stores(dir / "out3.sqlite", {dir / "a.sqlite", dir / "newer.sqlite"}, {.allow_mixed_versions = true})
                .copied,
            9U);
  EXPECT_THAT(failure_of([&] { (void)merge_stores(dir / "a.sqlite", {dir / "a.sqlite"}); }),
              HasSubstr("is both the output and an input"));
}

// --- Interruptions: the process dies, the results do not. ---

// The real thing: a child process sweeps into the store and is killed with SIGKILL while it works
// (after it stored at least 2 runs, so most likely while writing or computing another). Resuming
// must end with exactly the expected runs, each with all its rows, and nothing twice.
TEST(ResultStoreInterruption, ResumeAfterKillNineEndsWithExactlyTheExpectedRows) {
  const TempDir dir;
  const auto db = dir / "kill.sqlite";
  const auto specs = identified_sweep(testing::paper_axes({0.125, 0.25}, 5));  // 40 runs of 1200 seconds
  { (void)ResultStore::open_study(db, synthetic_study()); }  // create it before forking, so the parent can poll it

  const auto slow_run = [](const RunSpec& spec) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a sweep long enough to be caught mid-way
    return synthetic_run(spec);
  };
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: sweep until killed. No gtest here; a nonzero exit tells the parent something failed.
    try {
      ResultStore store = ResultStore::open_study(db, synthetic_study());
      run_batch(specs, {.jobs = 2}, slow_run,
                [&](const RunRecord& record) { store.write_run(record, synthetic_config(record.spec)); });
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  std::size_t seen = 0;
  while (seen < 2 && std::chrono::steady_clock::now() < deadline) {
    seen = ResultStore::open_existing(db, {.check_integrity = false}).run_ids().size();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_GE(seen, 2U) << "the child stored fewer than 2 runs in 30 s";
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
      << "the child was not killed mid-sweep (exit status " << status << "), so this test tested nothing";

  // After the kill: every run present is complete, and no row belongs to an absent run.
  const std::size_t survivors = ResultStore::open_study(db, synthetic_study()).run_ids().size();
  ASSERT_GE(survivors, 2U);
  ASSERT_LT(survivors, specs.size()) << "the child finished before it was killed";
  const auto n = static_cast<std::int64_t>(survivors);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series"), 1200 * n);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series WHERE run_id NOT IN (SELECT run_id FROM runs)"), 0);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM (SELECT run_id FROM series GROUP BY run_id HAVING count(*) != 1200)"),
            0);

  // Resume, as a restarted `mcswarm sweep` does: store whatever is missing.
  {
    ResultStore store = ResultStore::open_study(db, synthetic_study());
    std::size_t stored = 0;
    for (const RunSpec& spec : specs) stored += store_synthetic(store, spec) ? 1 : 0;
    EXPECT_EQ(stored, specs.size() - survivors);
  }
  const ResultStore store = ResultStore::open_existing(db);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), 40);
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series"), 40 * 1200);
  for (const RunSpec& spec : specs) expect_same_series(store.load_series(spec.run_id), synthetic_run(spec).series);
}

// Deterministic: a process dies inside a run's transaction, after part of the run reached the
// file (the page cache is one page, so SQLite spills uncommitted pages into the write-ahead log).
// The run must be absent afterwards, and writable.
TEST(ResultStoreInterruption, ARunWhoseTransactionWasNotCommittedIsAbsent) {
  const TempDir dir;
  const auto db = dir / "uncommitted.sqlite";
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));
  {
    ResultStore store = ResultStore::open_study(db, synthetic_study());
    store_synthetic(store, specs[0]);
  }  // closing checkpoints the log into the database file and removes it

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    sqlite3* connection = nullptr;
    if (sqlite3_open(db.c_str(), &connection) != SQLITE_OK) _exit(3);
    std::string sql =
        "PRAGMA cache_size = 1; BEGIN IMMEDIATE;"
        "INSERT INTO runs (run_id, policy, k, seed, behaviour_version, program_version, config, wall_seconds) "
        "VALUES ('x', 'mixed', 0.5, 2, 1, 't', 'c', 0);";
    for (int s = 1; s <= 1200; ++s) sql += fmt::format("INSERT INTO series VALUES ('x', {}, 0.5, 0.5, 0, 1, 1, 0, 0);", s);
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

  ResultStore store = ResultStore::open_study(db, synthetic_study());
  EXPECT_EQ(store.run_ids(), (std::vector<std::string>{specs[0].run_id}));
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM series WHERE run_id = 'x'"), 0);
  EXPECT_TRUE(store_synthetic(store, specs[7]));
  EXPECT_EQ(store.run_ids().size(), 2U);
}

}  // namespace
}  // namespace mcswarm
