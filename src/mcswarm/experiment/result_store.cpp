#include "mcswarm/experiment/result_store.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <sstream>
#include <utility>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/result_store_claims.hpp"
#include "mcswarm/experiment/result_store_internal.hpp"
#include "mcswarm/experiment/result_store_sqlite.hpp"

namespace mcswarm {

using store_detail::Database;
using store_detail::OpenMode;
using store_detail::Statement;
using store_detail::to_sql_integer;
using store_detail::write_transaction;

namespace {

constexpr std::string_view kSchemaVersion = "2";
constexpr std::array<std::string_view, 4> kIdentityKeys{"schema_version", "config_text", "config_hash", "created_by"};

static_assert(kMetricColumns[0].name == "time_s", "the series primary key is (run_id, time_s)");

// --- Schema, generated from kMetricColumns so the column set is spelled once. ---

std::string_view sql_type(const MetricColumn& column) {
  return std::holds_alternative<double SecondSample::*>(column.member) ? "REAL" : "INTEGER";
}

std::string schema_sql() {
  std::string series = "CREATE TABLE series (run_id TEXT NOT NULL REFERENCES runs(run_id)";
  for (const MetricColumn& column : kMetricColumns)
    series += fmt::format(", {} {} NOT NULL", column.name, sql_type(column));
  series += ", PRIMARY KEY (run_id, time_s)) WITHOUT ROWID;\n";
  return "CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;\n"
         "CREATE TABLE runs (run_id TEXT PRIMARY KEY NOT NULL, policy TEXT NOT NULL, k REAL NOT NULL,"
         " seed INTEGER NOT NULL, behaviour_version INTEGER NOT NULL, program_version TEXT NOT NULL,"
         " config TEXT NOT NULL, wall_seconds REAL NOT NULL,"
         " finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));\n"
         "CREATE TABLE owners (owner TEXT PRIMARY KEY NOT NULL, host TEXT NOT NULL, machine TEXT NOT NULL,"
         " pid INTEGER NOT NULL, process_start TEXT NOT NULL, heartbeat REAL NOT NULL,"
         " started_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));\n"
         "CREATE TABLE claims (run_id TEXT PRIMARY KEY NOT NULL, owner TEXT NOT NULL,"
         " claimed_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));\n"
         "CREATE INDEX claims_by_owner ON claims (owner);\n" +
         series;
}

std::string hash_text(std::uint64_t hash) { return fmt::format("{:016x}", hash); }

std::optional<std::string> read_meta(const Database& db, std::string_view key) {
  Statement select(db, "SELECT value FROM meta WHERE key = ?", "reading the meta table");
  select.bind(1, key);
  if (!select.step()) return std::nullopt;
  return select.column_text(0);
}

std::size_t table_count(const Database& db) {
  Statement count(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table'", "reading the schema");
  count.step();
  return static_cast<std::size_t>(count.column_int64(0));
}

// PRAGMA quick_check: the b-trees, their pages and records are well formed (O(size), no index
// cross-checks). Its first few complaints go into the message.
void check_integrity(const Database& db) {
  Statement check(db, "PRAGMA quick_check(5)", "checking the database (quick_check)");
  std::vector<std::string> problems;
  while (check.step()) {
    std::string line = check.column_text(0);
    if (line != "ok") problems.push_back(std::move(line));
  }
  if (problems.empty()) return;
  std::string list;
  for (const std::string& problem : problems) list += "\n  " + problem;
  fail(
      "{} is damaged: SQLite's quick_check found{}\nIf it was copied while a sweep was writing it, copy it again "
      "together with its -wal file, or after the sweep finished; otherwise restore a backup, or remove it and run the "
      "sweep again",
      db.path().string(), list);
}

// Fails unless `db` has this program's schema.
void check_schema(const Database& db) {
  const std::string name = db.path().string();
  if (table_count(db) == 0) fail("{} is not an mcswarm result store (it has no tables)", name);
  Statement has_meta(db, "SELECT 1 FROM sqlite_schema WHERE type = 'table' AND name = 'meta'", "reading the schema");
  if (!has_meta.step()) fail("{} is not an mcswarm result store (it has no meta table)", name);
  const auto version = read_meta(db, "schema_version");
  if (!version) fail("{} is not an mcswarm result store (its meta table has no schema_version)", name);
  if (*version == "1")
    fail(
        "{} is a result store of schema version 1 (mcswarm 0.1, runs numbered by their place in the sweep); this "
        "program reads version 2 (runs identified by their config): run the sweep into a new --db, or export this "
        "one with mcswarm 0.1",
        name);
  if (*version != kSchemaVersion)
    fail("{} has result schema version {}, this program reads version {}; use an mcswarm of that schema", name,
         *version, kSchemaVersion);
}

// "line 12: the store has 'k = 0.5', this config has 'k = 0.25'" for the first differing line.
std::string first_difference(const std::string& stored, const std::string& current) {
  std::istringstream a(stored);
  std::istringstream b(current);
  std::string line_a;
  std::string line_b;
  for (std::size_t line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) return "the texts differ only in line endings";
    if (!more_a || !more_b || line_a != line_b)
      return fmt::format("line {} of the canonical config: the store has '{}', this config has '{}'", line,
                         more_a ? line_a : "(end)", more_b ? line_b : "(end)");
  }
}

void check_study(const Database& db, const StudyIdentity& identity) {
  const std::string stored_hash = read_meta(db, "config_hash").value_or("(none)");
  const std::string hash = hash_text(fnv1a64(identity.config_text));
  if (stored_hash == hash) return;
  const std::string stored_text = read_meta(db, "config_text").value_or("");
  fail(
      "{} belongs to a study with another base config (hash {}, this one {}): {}.\nA study's base config is "
      "fixed and its sweep can grow: to add runs that differ in this key, make it a sweep axis ([[sweep.axes]]); "
      "or use another --db",
      db.path().string(), stored_hash, hash, first_difference(stored_text, identity.config_text));
}

std::map<int, std::size_t> read_behaviour_versions(const Database& db) {
  Statement select(db, "SELECT behaviour_version, count(*) FROM runs GROUP BY behaviour_version",
                   "reading the behaviour versions");
  std::map<int, std::size_t> versions;
  while (select.step())
    versions[static_cast<int>(select.column_int64(0))] = static_cast<std::size_t>(select.column_int64(1));
  return versions;
}

std::string describe_versions(const std::map<int, std::size_t>& versions) {
  std::string text;
  for (const auto& [version, count] : versions) {
    if (!text.empty()) text += ", ";
    text += fmt::format("{} runs of behaviour version {}", count, version);
  }
  return text;
}

void check_versions(const Database& db, int behaviour_version) {
  const auto versions = read_behaviour_versions(db);
  std::map<int, std::size_t> others = versions;
  others.erase(behaviour_version);
  if (others.empty()) return;
  fail(
      "{} holds {}; this program computes behaviour version {}, and a study does not mix behaviour versions "
      "unless asked: use another --db, or --allow-mixed-versions to add version-{} runs beside the others (exports "
      "and plots then take both; select with --where behaviour_version=N)",
      db.path().string(), describe_versions(versions), behaviour_version, behaviour_version);
}

void create_schema(const Database& db, const StudyIdentity& identity) {
  db.exec(schema_sql(), "creating the schema");
  Statement insert(db, "INSERT INTO meta (key, value) VALUES (?, ?)", "writing the meta table");
  const std::array<std::pair<std::string_view, std::string>, 4> entries{{
      {"schema_version", std::string(kSchemaVersion)},
      {"config_text", identity.config_text},
      {"config_hash", hash_text(fnv1a64(identity.config_text))},
      {"created_by", identity.program_version},
  }};
  for (const auto& [key, value] : entries) {
    insert.bind(1, key);
    insert.bind(2, value);
    insert.run();
  }
}

bool writable(const std::filesystem::path& path) { return access(path.c_str(), W_OK) == 0; }

std::filesystem::path wal_path(const std::filesystem::path& path) { return path.string() + "-wal"; }

bool file_with_content(const std::filesystem::path& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && std::filesystem::file_size(path, error) > 0;
}

bool is_wal_mode(const Database& db) {
  Statement mode(db, "PRAGMA journal_mode", "reading the journal mode");
  return mode.step() && mode.column_text(0) == "wal";
}

// Owners are listed, but none of them is a live sweep.
bool only_dead_owners(const Database& db) {
  Statement owners(db, "SELECT machine, pid, process_start, heartbeat FROM owners", "reading the owners");
  const Claimant judge = this_process();
  const double now = unix_seconds();
  bool any = false;
  while (owners.step()) {
    any = true;
    const Claimant owner{"", owners.column_text(0), owners.column_int64(1), owners.column_text(2)};
    if (owner_is_alive(owner, owners.column_double(3), judge, now)) return false;
  }
  return any;
}

std::string copied_without_log_warning(const std::filesystem::path& path) {
  return fmt::format(
      "{} lists sweeps that were writing it but has no -wal file beside it: it was probably copied without its "
      "write-ahead log, so the runs committed after its last checkpoint are missing from this copy (a sweep on it "
      "redoes them). Copy a store together with its -wal file, or after the sweep finished",
      path.string());
}

void bind_sample(Statement& insert, int first, const SecondSample& row) {
  int index = first;
  for (const MetricColumn& column : kMetricColumns) {
    std::visit(
        [&](auto member) {
          if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
            insert.bind(index, row.*member);
          else
            insert.bind(index, to_sql_integer(row.*member, column.name));
        },
        column.member);
    ++index;
  }
}

}  // namespace

namespace store_detail {

std::string series_column_list() {
  std::string list;
  for (const MetricColumn& column : kMetricColumns) {
    if (!list.empty()) list += ", ";
    list += column.name;
  }
  return list;
}

SecondSample read_sample(const Statement& row, int first) {
  SecondSample sample;
  int index = first;
  for (const MetricColumn& column : kMetricColumns) {
    std::visit(
        [&](auto member) {
          if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
            sample.*member = row.column_double(index);
          else
            sample.*member = static_cast<std::uint64_t>(row.column_int64(index));
        },
        column.member);
    ++index;
  }
  return sample;
}

bool same_series(const std::vector<SecondSample>& a, const std::vector<SecondSample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (const MetricColumn& column : kMetricColumns) {
      const bool equal = std::visit(
          [&](auto member) {
            if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
              return std::bit_cast<std::uint64_t>(a[i].*member) == std::bit_cast<std::uint64_t>(b[i].*member);
            else
              return a[i].*member == b[i].*member;
          },
          column.member);
      if (!equal) return false;
    }
  return true;
}

}  // namespace store_detail

std::string run_id_for(std::string_view effective_config_text, int behaviour_version) {
  return hash_text(fnv1a64(fmt::format("behaviour_version = {}\n{}", behaviour_version, effective_config_text)));
}

struct ResultStore::Impl {
  Impl(const std::filesystem::path& path, OpenMode mode, const StoreOptions& options)
      : db(path, mode, options.busy_timeout) {}

  // Prepared once per connection: write_run is called for every run of a study.
  void prepare_writes() {
    find_run.emplace(db, "SELECT behaviour_version, config FROM runs WHERE run_id = ?",
                     "looking up a run");
    insert_run.emplace(db,
                       "INSERT INTO runs (run_id, policy, k, seed, behaviour_version, program_version, config, "
                       "wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                       "writing a run");
    std::string placeholders = "?";
    for (std::size_t i = 0; i < kMetricColumns.size(); ++i) placeholders += ", ?";
    insert_sample.emplace(db,
                          fmt::format("INSERT INTO series (run_id, {}) VALUES ({})", store_detail::series_column_list(),
                                      placeholders),
                          "writing a run's series");
    delete_claim.emplace(db, "DELETE FROM claims WHERE run_id = ?", "removing a run's claim");
  }

  Database db;  // declared first: destroyed after the statements
  std::optional<Statement> find_run;
  std::optional<Statement> insert_run;
  std::optional<Statement> insert_sample;
  std::optional<Statement> delete_claim;
};

ResultStore::ResultStore(std::filesystem::path path, std::unique_ptr<Impl> impl)
    : path_(std::move(path)), impl_(std::move(impl)) {}
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::open_study(const std::filesystem::path& path, const StudyIdentity& identity,
                                    const StoreOptions& options) {
  std::error_code error;
  const bool exists = std::filesystem::exists(path, error);
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  if (exists ? !writable(path) : !writable(folder))
    fail_runtime(
        "{}: the store is read-only ({} is not writable): a sweep must write to it; `mcswarm export` and `mcswarm "
        "plot` can read it where it is, or copy it to writable storage",
        path.string(), exists ? path.string() : folder.string());
  const bool had_log = std::filesystem::exists(wal_path(path), error);

  auto impl = std::make_unique<Impl>(path, OpenMode::kReadWriteCreate, options);
  const Database& db = impl->db;
  if (sqlite3_db_readonly(db.get(), "main") == 1)
    fail_runtime("{}: the store is read-only (SQLite opened it read-only): a sweep must write to it", path.string());
  // synchronous = NORMAL: see "Durability" in the header.
  db.exec("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL", "setting pragmas");
  const bool empty = table_count(db) == 0;
  if (!empty && options.check_integrity) check_integrity(db);
  // WAL: readers (export, plots, other sweeps) never block the writer. If the file system cannot do
  // WAL, SQLite keeps a rollback journal, which is just as atomic; so the answer is not checked.
  db.exec("PRAGMA journal_mode = WAL", "enabling the write-ahead log");

  ResultStore store(path, std::move(impl));
  store.identity_ = identity;
  // IMMEDIATE takes the write lock first, so two processes creating the same file cannot both
  // create the schema; the schema and the identity appear together or not at all.
  write_transaction(db, "opening the store", [&] {
    if (table_count(db) == 0) {
      create_schema(db, identity);
      return;
    }
    check_schema(db);
    check_study(db, identity);
    if (!options.allow_mixed_versions) check_versions(db, identity.behaviour_version);
    // A writer that died leaves its -wal file beside the store, and a live one has it open: dead
    // owners without a -wal file are those of an original this file was copied from. (Their
    // claims are taken over like any dead owner's: experiment/result_store_claims.hpp.)
    if (!had_log && is_wal_mode(db) && only_dead_owners(db)) store.warnings_.push_back(copied_without_log_warning(path));
  });
  store.impl_->prepare_writes();
  return store;
}

ResultStore ResultStore::open_existing(const std::filesystem::path& path, const StoreOptions& options) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) fail("{}: no such result store", path.string());
  const std::filesystem::path folder = path.parent_path().empty() ? "." : path.parent_path();
  const bool had_log = std::filesystem::exists(wal_path(path), error);
  // A reader of a WAL store needs to write its -shm file; on read-only media it cannot, and reads
  // the file as it is (immutable), which is complete when no -wal file with content is beside it.
  OpenMode mode = OpenMode::kReadWrite;
  if (!writable(path) || !writable(folder)) {
    if (file_with_content(wal_path(path)))
      fail_runtime(
          "{} is on read-only storage with a write-ahead log ({}) that was never checkpointed: copy both files to "
          "writable storage and read them there",
          path.string(), wal_path(path).string());
    mode = OpenMode::kImmutable;
  }
  auto impl = std::make_unique<Impl>(path, mode, options);
  const Database& db = impl->db;
  if (options.check_integrity) check_integrity(db);
  check_schema(db);
  ResultStore store(path, std::move(impl));
  if (!had_log && is_wal_mode(db) && only_dead_owners(db)) store.warnings_.push_back(copied_without_log_warning(path));
  return store;
}

const store_detail::Database& ResultStore::database() const { return impl_->db; }

std::string ResultStore::study_config_text() const { return read_meta(impl_->db, "config_text").value_or(""); }

std::vector<std::string> ResultStore::run_ids() const {
  Statement select(impl_->db, "SELECT run_id FROM runs ORDER BY run_id", "reading the stored runs");
  std::vector<std::string> ids;
  while (select.step()) ids.push_back(select.column_text(0));
  return ids;
}

std::map<int, std::size_t> ResultStore::behaviour_versions() const { return read_behaviour_versions(impl_->db); }

bool ResultStore::insert_run(const StoredRun& run, const std::vector<SecondSample>& series) {
  MCSWARM_ASSERT(impl_->insert_run.has_value(), "the store was opened for reading only");
  Impl& impl = *impl_;
  const std::string expected_id = run_id_for(run.config_text, run.behaviour_version);
  if (run.run_id != expected_id)
    fail("{}: run {} does not have the id of its identity ({})", path_.string(), run.run_id, expected_id);

  Statement& find = *impl.find_run;
  find.bind(1, run.run_id);
  if (find.step()) {
    const auto version = static_cast<int>(find.column_int64(0));
    const std::string config = find.column_text(1);
    find.reset();
    if (version != run.behaviour_version || config != run.config_text)
      fail(
          "{}: run id {} is taken by another run (a 64-bit hash collision: behaviour version {} against {}, {}); "
          "this run cannot be stored in this store",
          path_.string(), run.run_id, version, run.behaviour_version, first_difference(config, run.config_text));
    impl.delete_claim->bind(1, run.run_id);
    impl.delete_claim->run();
    return false;
  }
  find.reset();

  Statement& insert = *impl.insert_run;
  insert.bind(1, run.run_id);
  insert.bind(2, run.policy);
  insert.bind(3, run.k);
  insert.bind(4, to_sql_integer(run.seed, "seed"));
  insert.bind(5, std::int64_t{run.behaviour_version});
  insert.bind(6, run.program_version);
  insert.bind(7, run.config_text);
  insert.bind(8, run.wall_seconds);
  insert.run();
  Statement& sample = *impl.insert_sample;
  sample.bind(1, run.run_id);
  for (const SecondSample& row : series) {
    bind_sample(sample, 2, row);
    sample.run();
  }
  impl.delete_claim->bind(1, run.run_id);
  impl.delete_claim->run();
  return true;
}

bool ResultStore::write_run(const RunRecord& record, std::string_view config_text) {
  StoredRun run;
  run.run_id = record.spec.run_id;
  run.policy = record.policy;
  run.k = record.k;
  run.seed = record.seed;
  run.behaviour_version = identity_.behaviour_version;
  run.program_version = identity_.program_version;
  run.config_text = std::string(config_text);
  run.wall_seconds = record.wall_seconds;
  bool stored = false;
  write_transaction(impl_->db, fmt::format("storing run {}", run.run_id),
                    [&] { stored = insert_run(run, record.series); });
  return stored;
}

bool ResultStore::copy_run(const StoredRun& run, const std::vector<SecondSample>& series) {
  bool stored = false;
  write_transaction(impl_->db, fmt::format("storing run {}", run.run_id), [&] { stored = insert_run(run, series); });
  return stored;
}

void ResultStore::set_meta(std::string_view key, std::string_view value) {
  if (std::find(kIdentityKeys.begin(), kIdentityKeys.end(), key) != kIdentityKeys.end())
    fail("{}: meta key '{}' is part of the study's identity and cannot be set", path_.string(), key);
  write_transaction(impl_->db, "writing the meta table", [&] {
    Statement upsert(impl_->db,
                     "INSERT INTO meta (key, value) VALUES (?, ?) ON CONFLICT (key) DO UPDATE SET value = excluded.value",
                     "writing the meta table");
    upsert.bind(1, key);
    upsert.bind(2, value);
    upsert.run();
  });
}

std::optional<std::string> ResultStore::meta(std::string_view key) const { return read_meta(impl_->db, key); }

std::vector<StoredRun> ResultStore::load_runs() const {
  std::vector<StoredRun> runs;
  Statement select(impl_->db,
                   "SELECT run_id, policy, k, seed, behaviour_version, program_version, config, wall_seconds, "
                   "finished_at FROM runs ORDER BY run_id",
                   "reading the runs");
  while (select.step()) {
    StoredRun& run = runs.emplace_back();
    run.run_id = select.column_text(0);
    run.policy = select.column_text(1);
    run.k = select.column_double(2);
    run.seed = static_cast<std::uint64_t>(select.column_int64(3));
    run.behaviour_version = static_cast<int>(select.column_int64(4));
    run.program_version = select.column_text(5);
    run.config_text = select.column_text(6);
    run.wall_seconds = select.column_double(7);
    run.finished_at = select.column_text(8);
  }
  return runs;
}

std::vector<SecondSample> ResultStore::load_series(std::string_view run_id) const {
  Statement select(
      impl_->db,
      fmt::format("SELECT {} FROM series WHERE run_id = ? ORDER BY time_s", store_detail::series_column_list()),
      "reading a run's series");
  select.bind(1, run_id);
  std::vector<SecondSample> series;
  while (select.step()) series.push_back(store_detail::read_sample(select, 0));
  return series;
}

void ResultStore::checkpoint() {
  // TRUNCATE: copy every frame back and cut the log to zero bytes. SQLITE_BUSY only means another
  // connection still reads or writes; its own close or the next checkpoint finishes the job.
  const int rc = sqlite3_wal_checkpoint_v2(impl_->db.get(), nullptr, SQLITE_CHECKPOINT_TRUNCATE, nullptr, nullptr);
  if (rc != SQLITE_OK && rc != SQLITE_BUSY && rc != SQLITE_LOCKED) impl_->db.fail_sqlite("checkpointing the store");
}

MergeOutcome merge_stores(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs,
                          const StoreOptions& options) {
  if (inputs.empty()) fail("merge: give at least one input store");
  std::vector<ResultStore> sources;
  for (const auto& input : inputs) {
    std::error_code error;
    if (std::filesystem::exists(output, error) && std::filesystem::equivalent(input, output, error))
      fail("merge: {} is both the output and an input", input.string());
    sources.push_back(ResultStore::open_existing(input, options));
  }
  // One study: the same base config everywhere.
  const std::string config = sources.front().study_config_text();
  for (const ResultStore& source : sources)
    if (source.study_config_text() != config)
      fail("merge: {} and {} belong to different studies (base configs differ: {}); only stores of one study merge",
           sources.front().path().string(), source.path().string(),
           first_difference(config, source.study_config_text()));
  // One behaviour version (unless mixing is allowed), which the output must share too.
  std::map<int, std::size_t> versions;
  for (const ResultStore& source : sources)
    for (const auto& [version, count] : source.behaviour_versions()) versions[version] += count;
  if (versions.size() > 1 && !options.allow_mixed_versions) {
    std::string detail;
    for (const ResultStore& source : sources)
      detail += fmt::format("\n  {}: {}", source.path().string(), describe_versions(source.behaviour_versions()));
    fail("merge: the inputs hold runs of different behaviour versions:{}\nmerge stores of one behaviour version, or "
         "pass --allow-mixed-versions",
         detail);
  }
  StudyIdentity identity;
  identity.config_text = config;
  identity.behaviour_version = versions.empty() ? kBehaviourVersion : versions.begin()->first;
  identity.program_version = std::string(program_version());
  ResultStore out = ResultStore::open_study(output, identity, options);

  MergeOutcome outcome;
  write_transaction(out.database(), "merging", [&] {
    outcome = {};
    for (const ResultStore& source : sources) {
      for (const StoredRun& run : source.load_runs()) {
        const std::vector<SecondSample> series = source.load_series(run.run_id);
        if (out.insert_run(run, series)) {
          ++outcome.copied;
          continue;
        }
        if (!store_detail::same_series(out.load_series(run.run_id), series))
          fail(
              "merge: run {} ({} k={} seed={}) is in {} and in another input or the output with different results; "
              "a run is deterministic, so one of the stores is wrong: nothing was merged",
              run.run_id, run.policy, run.k, run.seed, source.path().string());
        ++outcome.duplicates;
      }
      for (const std::string key : {"link.pdr_max", "link.d0"})
        if (const auto value = source.meta(key); value && !out.meta(key)) {
          Statement upsert(out.database(), "INSERT INTO meta (key, value) VALUES (?, ?)", "writing the meta table");
          upsert.bind(1, key);
          upsert.bind(2, *value);
          upsert.run();
        }
    }
  });
  out.checkpoint();
  return outcome;
}

}  // namespace mcswarm
