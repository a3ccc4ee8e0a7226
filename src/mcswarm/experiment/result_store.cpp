#include "mcswarm/experiment/result_store.hpp"

#include <fmt/format.h>
#include <sqlite3.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"

namespace mcswarm {
namespace {

constexpr std::string_view kSchemaVersion = "1";
constexpr std::array<std::string_view, 5> kIdentityKeys{"schema_version", "config_text", "config_hash",
                                                        "program_version", "sweep_description"};
// Another writer (a second `mcswarm sweep` on the same file, or a reader checkpointing) holds the
// lock for at most one run's transaction, which is milliseconds; a minute means something is wrong.
constexpr int kBusyTimeoutMs = 60'000;

static_assert(kMetricColumns[0].name == "time_s", "the series primary key is (run_id, time_s)");

// --- Thin RAII wrappers over the SQLite C API; every failure becomes an Error naming the file. ---

class Database {
 public:
  // SQLITE_OPEN_NOMUTEX: a connection is used by one thread at a time (the batch runner's sink),
  // so SQLite's per-call locking would only cost time.
  Database(const std::filesystem::path& path, int flags) : path_(path) {
    const int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
    if (rc != SQLITE_OK) {
      const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
      sqlite3_close_v2(db_);
      fail("{}: cannot open the database: {}", path.string(), message);
    }
    sqlite3_extended_result_codes(db_, 1);
  }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database() { sqlite3_close_v2(db_); }

  [[nodiscard]] sqlite3* get() const { return db_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  [[noreturn]] void fail_sqlite(std::string_view what) const {
    fail("{}: SQLite error while {}: {}", path_.string(), what, sqlite3_errmsg(db_));
  }

  void exec(const std::string& sql, std::string_view what) const {
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail_sqlite(what);
  }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, std::string_view sql, std::string what) : db_(&db), what_(std::move(what)) {
    if (sqlite3_prepare_v3(db.get(), sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt_,
                           nullptr) != SQLITE_OK)
      db.fail_sqlite(fmt::format("preparing the statement for {}", what_));
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(stmt_); }

  void bind(int index, double value) { check(sqlite3_bind_double(stmt_, index, value)); }
  void bind(int index, std::int64_t value) { check(sqlite3_bind_int64(stmt_, index, value)); }
  void bind(int index, std::string_view text) {
    check(sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
  }

  /// Steps once: true if a row is available, false when done.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    last_error_ = sqlite3_extended_errcode(db_->get());
    db_->fail_sqlite(what_);
  }
  /// Steps a statement that returns no rows, then resets it for the next use.
  void run() {
    while (step()) {
    }
    reset();
  }
  /// Makes the statement ready to run again. Bindings are kept: every use binds every parameter.
  void reset() { sqlite3_reset(stmt_); }

  [[nodiscard]] double column_double(int index) const { return sqlite3_column_double(stmt_, index); }
  [[nodiscard]] std::int64_t column_int64(int index) const { return sqlite3_column_int64(stmt_, index); }
  [[nodiscard]] std::string column_text(int index) const {
    const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, index));
    return text == nullptr ? std::string()
                           : std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, index)));
  }
  /// The extended result code of the last failed step (e.g. SQLITE_CONSTRAINT_PRIMARYKEY).
  [[nodiscard]] int last_error() const { return last_error_; }

 private:
  void check(int rc) const {
    if (rc != SQLITE_OK) db_->fail_sqlite(fmt::format("binding a value for {}", what_));
  }

  const Database* db_;
  std::string what_;
  sqlite3_stmt* stmt_ = nullptr;
  int last_error_ = SQLITE_OK;
};

// --- Schema, generated from kMetricColumns so the column set is spelled once. ---

std::string_view sql_type(const MetricColumn& column) {
  return std::holds_alternative<double SecondSample::*>(column.member) ? "REAL" : "INTEGER";
}

std::string series_column_list() {
  std::string list;
  for (const MetricColumn& column : kMetricColumns) {
    if (!list.empty()) list += ", ";
    list += column.name;
  }
  return list;
}

std::string schema_sql() {
  std::string series = "CREATE TABLE series (run_id INTEGER NOT NULL REFERENCES runs(run_id)";
  for (const MetricColumn& column : kMetricColumns)
    series += fmt::format(", {} {} NOT NULL", column.name, sql_type(column));
  series += ", PRIMARY KEY (run_id, time_s)) WITHOUT ROWID;\n";
  return "CREATE TABLE meta (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL) WITHOUT ROWID;\n"
         "CREATE TABLE runs (run_id INTEGER PRIMARY KEY, run_key TEXT NOT NULL UNIQUE, policy TEXT NOT NULL,"
         " k REAL NOT NULL, seed INTEGER NOT NULL, wall_seconds REAL NOT NULL,"
         " finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')));\n"
         // value has no declared type, so SQLite keeps each value's own type (integer, real, text).
         "CREATE TABLE assignments (run_id INTEGER NOT NULL REFERENCES runs(run_id), position INTEGER NOT NULL,"
         " key TEXT NOT NULL, type TEXT NOT NULL, value NOT NULL, PRIMARY KEY (run_id, position)) WITHOUT ROWID;\n" +
         series;
}

// The sample in the kMetricColumns columns of `row` that start at column `first`.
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

std::int64_t to_sql_integer(std::uint64_t value, std::string_view what) {
  if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    fail("{} {} does not fit SQLite's signed 64-bit INTEGER", what, value);
  return static_cast<std::int64_t>(value);
}

void configure(const Database& db) {
  sqlite3_busy_timeout(db.get(), kBusyTimeoutMs);
  // synchronous = NORMAL: see "Durability" in the header.
  db.exec("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL;", "setting pragmas");
}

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

// Fails unless `db` has this program's schema.
void check_schema(const Database& db) {
  Statement has_meta(db, "SELECT 1 FROM sqlite_schema WHERE type = 'table' AND name = 'meta'", "reading the schema");
  if (!has_meta.step()) fail("{} is not an mcswarm result database (it has no meta table)", db.path().string());
  const auto version = read_meta(db, "schema_version");
  if (!version) fail("{} is not an mcswarm result database (its meta table has no schema_version)", db.path().string());
  if (*version != kSchemaVersion)
    fail(
        "{} has result schema version {}, this program reads version {}; use another --db or an mcswarm of that "
        "schema",
        db.path().string(), *version, kSchemaVersion);
}

std::string hash_text(std::uint64_t hash) { return fmt::format("{:016x}", hash); }

// "line 12: database has 'k = 0.5', this config has 'k = 0.25'" for the first differing line.
std::string first_difference(const std::string& stored, const std::string& current) {
  std::istringstream a(stored);
  std::istringstream b(current);
  std::string line_a;
  std::string line_b;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(a, line_a));
    const bool more_b = static_cast<bool>(std::getline(b, line_b));
    if (!more_a && !more_b) return "no line differs";
    if (!more_a) line_a = "(end)";
    if (!more_b) line_b = "(end)";
    if (!more_a || !more_b || line_a != line_b)
      return fmt::format("line {} of the canonical config: database has '{}', this config has '{}'", line, line_a,
                         line_b);
  }
}

void check_identity(const Database& db, const ExperimentIdentity& identity, std::uint64_t hash) {
  const std::string name = db.path().string();
  const std::string stored_hash = read_meta(db, "config_hash").value_or("(none)");
  if (stored_hash != hash_text(hash)) {
    std::string detail;
    if (const auto stored_text = read_meta(db, "config_text"))
      detail = "\n  first difference: " +
               first_difference(canonical_config_text(*stored_text), canonical_config_text(identity.config_text));
    fail("{} was made by a different configuration (hash {}, this one {}); use another --db or delete it{}", name,
         stored_hash, hash_text(hash), detail);
  }
  const std::string stored_version = read_meta(db, "program_version").value_or("(none)");
  if (stored_version != identity.program_version)
    fail(
        "{} was made by mcswarm {}, this is mcswarm {}; results of two program versions must not be mixed: use "
        "another --db or delete it",
        name, stored_version, identity.program_version);
  const std::string stored_sweep = read_meta(db, "sweep_description").value_or("(none)");
  if (stored_sweep != identity.sweep_description)
    fail("{} was made by a different sweep:\n{}this one is:\n{}use another --db or delete it", name, stored_sweep,
         identity.sweep_description);
}

void create_schema(const Database& db, const ExperimentIdentity& identity, std::uint64_t hash) {
  db.exec(schema_sql(), "creating the schema");
  Statement insert(db, "INSERT INTO meta (key, value) VALUES (?, ?)", "writing the meta table");
  const std::array<std::pair<std::string_view, std::string>, 5> entries{{
      {"schema_version", std::string(kSchemaVersion)},
      {"config_text", identity.config_text},
      {"config_hash", hash_text(hash)},
      {"program_version", identity.program_version},
      {"sweep_description", identity.sweep_description},
  }};
  for (const auto& [key, value] : entries) {
    insert.bind(1, key);
    insert.bind(2, value);
    insert.run();
  }
}

// RFC 4180: quote a field that contains a comma, a quote or a line break.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// Writes `content` to `path` through a temporary file, so a reader never sees half a file.

}  // namespace

std::string canonical_config_text(std::string_view toml_text) {
  toml::table table;
  try {
    table = toml::parse(toml_text);
  } catch (const toml::parse_error& error) {
    fail("config text is not valid TOML (line {}): {}", error.source().begin.line, error.description());
  }
  std::ostringstream out;
  out << table;
  return out.str();
}

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t config_hash(std::string_view toml_text) { return fnv1a64(canonical_config_text(toml_text)); }

struct ResultStore::Impl {
  explicit Impl(const std::filesystem::path& path, int flags) : db(path, flags) {}

  // Prepared once per connection: write_run is called 1600 times per study.
  void prepare_writes() {
    begin.emplace(db, "BEGIN IMMEDIATE", "starting a transaction");
    commit.emplace(db, "COMMIT", "committing a run");
    rollback.emplace(db, "ROLLBACK", "rolling back a run");
    insert_run.emplace(db,
                       "INSERT INTO runs (run_id, run_key, policy, k, seed, wall_seconds) VALUES (?, ?, ?, ?, ?, ?)",
                       "writing a run");
    insert_assignment.emplace(db, "INSERT INTO assignments (run_id, position, key, type, value) VALUES (?, ?, ?, ?, ?)",
                              "writing a run's parameters");
    std::string placeholders = "?";
    for (std::size_t i = 0; i < kMetricColumns.size(); ++i) placeholders += ", ?";
    insert_sample.emplace(
        db, fmt::format("INSERT INTO series (run_id, {}) VALUES ({})", series_column_list(), placeholders),
        "writing a run's series");
  }

  Database db;  // declared first: destroyed after the statements
  std::optional<Statement> begin;
  std::optional<Statement> commit;
  std::optional<Statement> rollback;
  std::optional<Statement> insert_run;
  std::optional<Statement> insert_assignment;
  std::optional<Statement> insert_sample;
};

ResultStore::ResultStore(std::filesystem::path path, std::unique_ptr<Impl> impl)
    : path_(std::move(path)), impl_(std::move(impl)) {}
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;
ResultStore::~ResultStore() = default;

ResultStore ResultStore::open(const std::filesystem::path& path, const ExperimentIdentity& identity) {
  const std::uint64_t hash = config_hash(identity.config_text);  // before touching the file: bad TOML fails early
  auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const Database& db = impl->db;
  configure(db);
  // WAL: readers (export, plots, the kill test's poller) never block the writer. If the file system
  // cannot do WAL, SQLite keeps a rollback journal, which is just as atomic; so the answer is not checked.
  db.exec("PRAGMA journal_mode = WAL", "enabling the write-ahead log");
  // IMMEDIATE takes the write lock first, so two processes creating the same file cannot both
  // create the schema; the schema and the identity appear together or not at all.
  db.exec("BEGIN IMMEDIATE", "starting a transaction");
  try {
    if (table_count(db) == 0) {
      create_schema(db, identity, hash);
    } else {
      check_schema(db);
      check_identity(db, identity, hash);
    }
    db.exec("COMMIT", "creating the schema");
  } catch (...) {
    sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl->prepare_writes();
  return ResultStore(path, std::move(impl));
}

ResultStore ResultStore::open_existing(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) fail("{}: no such result database", path.string());
  auto impl = std::make_unique<Impl>(path, SQLITE_OPEN_READWRITE);
  configure(impl->db);
  if (table_count(impl->db) == 0) fail("{} is not an mcswarm result database (it is empty)", path.string());
  check_schema(impl->db);
  impl->prepare_writes();
  return ResultStore(path, std::move(impl));
}

std::vector<std::size_t> ResultStore::finished_run_ids() const {
  Statement select(impl_->db, "SELECT run_id FROM runs ORDER BY run_id", "reading the finished runs");
  std::vector<std::size_t> ids;
  while (select.step()) ids.push_back(static_cast<std::size_t>(select.column_int64(0)));
  return ids;
}

std::vector<RunSpec> ResultStore::unfinished(const std::vector<RunSpec>& all) const {
  std::unordered_map<std::size_t, const RunSpec*> by_id;
  for (const RunSpec& spec : all) by_id.emplace(spec.run_id, &spec);
  std::unordered_set<std::size_t> stored;
  Statement select(impl_->db, "SELECT run_id, run_key FROM runs", "reading the finished runs");
  while (select.step()) {
    const auto id = static_cast<std::size_t>(select.column_int64(0));
    const std::string key = select.column_text(1);
    const auto spec = by_id.find(id);
    if (spec == by_id.end())
      fail("{} holds run {} ({}), which this sweep does not have; the sweep changed: use another --db", path_.string(),
           id, key);
    if (spec->second->key() != key)
      fail("{} holds run {} as '{}', but this sweep's run {} is '{}'; the sweep changed: use another --db",
           path_.string(), id, key, id, spec->second->key());
    stored.insert(id);
  }
  std::vector<RunSpec> todo;
  for (const RunSpec& spec : all)
    if (!stored.contains(spec.run_id)) todo.push_back(spec);
  return todo;
}

void ResultStore::write_run(const RunRecord& record) {
  Impl& impl = *impl_;
  const std::string key = record.spec.key();
  const auto run_id = to_sql_integer(record.spec.run_id, "run id");
  impl.begin->run();
  try {
    Statement& run = *impl.insert_run;
    run.bind(1, run_id);
    run.bind(2, key);
    run.bind(3, record.policy);
    run.bind(4, record.k);
    run.bind(5, to_sql_integer(record.seed, "seed"));
    run.bind(6, record.wall_seconds);
    try {
      run.run();
    } catch (const Error&) {
      const int code = run.last_error();
      run.reset();
      if (code == SQLITE_CONSTRAINT_PRIMARYKEY || code == SQLITE_CONSTRAINT_UNIQUE)
        fail("{}: run {} ({}) is already stored; a run is never written twice", path_.string(), record.spec.run_id,
             key);
      throw;
    }

    Statement& assignment = *impl.insert_assignment;
    for (std::size_t position = 0; position < record.spec.assignments.size(); ++position) {
      const Assignment& entry = record.spec.assignments[position];
      assignment.bind(1, run_id);
      assignment.bind(2, static_cast<std::int64_t>(position));
      assignment.bind(3, entry.key);
      assignment.bind(4, type_name(entry.value));
      std::visit(
          [&](const auto& value) {
            using T = std::decay_t<decltype(value)>;
            if constexpr (std::is_same_v<T, bool>)
              assignment.bind(5, std::int64_t{value ? 1 : 0});
            else if constexpr (std::is_same_v<T, std::string>)
              assignment.bind(5, std::string_view(value));
            else
              assignment.bind(5, value);
          },
          entry.value);
      assignment.run();
    }

    Statement& sample = *impl.insert_sample;
    for (const SecondSample& row : record.series) {
      sample.bind(1, run_id);
      int index = 2;
      for (const MetricColumn& column : kMetricColumns) {
        std::visit(
            [&](auto member) {
              if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
                sample.bind(index, row.*member);
              else
                sample.bind(index, to_sql_integer(row.*member, column.name));
            },
            column.member);
        ++index;
      }
      sample.run();
    }
    impl.commit->run();
  } catch (...) {
    impl.insert_run->reset();
    impl.insert_assignment->reset();
    impl.insert_sample->reset();
    sqlite3_exec(impl.db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ResultStore::set_meta(std::string_view key, std::string_view value) {
  if (std::find(kIdentityKeys.begin(), kIdentityKeys.end(), key) != kIdentityKeys.end())
    fail("{}: meta key '{}' is part of the experiment's identity and cannot be set", path_.string(), key);
  Statement upsert(impl_->db,
                   "INSERT INTO meta (key, value) VALUES (?, ?) ON CONFLICT (key) DO UPDATE SET value = excluded.value",
                   "writing the meta table");
  upsert.bind(1, key);
  upsert.bind(2, value);
  upsert.run();
}

std::optional<std::string> ResultStore::meta(std::string_view key) const { return read_meta(impl_->db, key); }

std::vector<StoredRun> ResultStore::load_runs() const {
  std::vector<StoredRun> runs;
  Statement select(impl_->db, "SELECT run_id, policy, k, seed, wall_seconds, finished_at FROM runs ORDER BY run_id",
                   "reading the runs");
  while (select.step()) {
    StoredRun& run = runs.emplace_back();
    run.spec.run_id = static_cast<std::size_t>(select.column_int64(0));
    run.policy = select.column_text(1);
    run.k = select.column_double(2);
    run.seed = static_cast<std::uint64_t>(select.column_int64(3));
    run.wall_seconds = select.column_double(4);
    run.finished_at = select.column_text(5);
  }
  // Both queries are in run_id order, so the assignments are merged in one pass.
  Statement assignments(impl_->db, "SELECT run_id, key, type, value FROM assignments ORDER BY run_id, position",
                        "reading the runs' parameters");
  auto run = runs.begin();
  while (assignments.step()) {
    const auto id = static_cast<std::size_t>(assignments.column_int64(0));
    while (run != runs.end() && run->spec.run_id < id) ++run;
    if (run == runs.end() || run->spec.run_id != id) fail("{}: parameters of a missing run {}", path_.string(), id);
    const std::string type = assignments.column_text(2);
    SweepValue value;
    if (type == "bool")
      value = assignments.column_int64(3) != 0;
    else if (type == "integer")
      value = assignments.column_int64(3);
    else if (type == "float")
      value = assignments.column_double(3);
    else if (type == "string")
      value = assignments.column_text(3);
    else
      fail("{}: run {} has a parameter of unknown type '{}'", path_.string(), id, type);
    run->spec.assignments.push_back({assignments.column_text(1), std::move(value)});
  }
  return runs;
}

std::vector<SecondSample> ResultStore::load_series(std::size_t run_id) const {
  Statement select(impl_->db,
                   fmt::format("SELECT {} FROM series WHERE run_id = ? ORDER BY time_s", series_column_list()),
                   "reading a run's series");
  select.bind(1, to_sql_integer(run_id, "run id"));
  std::vector<SecondSample> series;
  while (select.step()) series.push_back(read_sample(select, 0));
  return series;
}

void ResultStore::export_csv(const std::filesystem::path& dir) const {
  prepare_output_directory(dir, "export folder");

  // runs.csv: the swept key paths in the order they first appear (the axis order of the sweep).
  const std::vector<StoredRun> runs = load_runs();
  std::vector<std::string> keys;
  for (const StoredRun& run : runs)
    for (const Assignment& assignment : run.spec.assignments)
      if (std::find(keys.begin(), keys.end(), assignment.key) == keys.end()) keys.push_back(assignment.key);
  {
    OutputFile file(dir / "runs.csv", "export file");
    fmt::memory_buffer out;
    fmt::format_to(std::back_inserter(out), "run_id,policy,k,seed");
    for (const std::string& key : keys) fmt::format_to(std::back_inserter(out), ",{}", csv_field(key));
    out.push_back('\n');
    for (const StoredRun& run : runs) {
      fmt::format_to(std::back_inserter(out), "{},{},{},{}", run.spec.run_id, csv_field(run.policy), run.k, run.seed);
      for (const std::string& key : keys) {
        const SweepValue* value = run.spec.find(key);
        fmt::format_to(std::back_inserter(out), ",{}", value != nullptr ? csv_field(display_text(*value)) : "");
      }
      out.push_back('\n');
    }
    file.write({out.data(), out.size()});
    file.commit();
  }

  // series.csv: streamed in primary-key order, which is (run_id, time_s).
  OutputFile file(dir / "series.csv", "export file");
  fmt::memory_buffer out;
  // The metric columns are written as `mcswarm run` writes them (sim/metrics.hpp).
  fmt::format_to(std::back_inserter(out), "run_id,{}\n", metric_csv_header());
  Statement select(impl_->db,
                   fmt::format("SELECT run_id, {} FROM series ORDER BY run_id, time_s", series_column_list()),
                   "reading the series");
  while (select.step()) {
    fmt::format_to(std::back_inserter(out), "{},{}\n", select.column_int64(0),
                   metric_csv_fields(read_sample(select, 1)));
    if (out.size() > (1U << 20)) {
      file.write({out.data(), out.size()});
      out.clear();
    }
  }
  file.write({out.data(), out.size()});
  file.commit();
}

}  // namespace mcswarm
