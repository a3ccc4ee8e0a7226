#include "mcswarm/experiment/result_store_sqlite.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <thread>

namespace mcswarm::store_detail {
namespace {

// SQLite's URI form of a path for immutable=1: '%', '?' and '#' must be percent-encoded.
std::string file_uri(const std::filesystem::path& path, std::string_view query) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#')
      uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    else
      uri += c;
  }
  return uri + "?" + std::string(query);
}

std::string seconds_text(std::chrono::milliseconds duration) {
  return fmt::format("{:g} s", static_cast<double>(duration.count()) / 1000.0);
}

}  // namespace

Database::Database(const std::filesystem::path& path, OpenMode mode, std::chrono::milliseconds busy_timeout)
    : path_(path), busy_timeout_(busy_timeout) {
  // SQLITE_OPEN_NOMUTEX: a connection is used by one thread at a time, so SQLite's per-call locking
  // would only cost time.
  int flags = SQLITE_OPEN_NOMUTEX;
  std::string name = path.string();
  switch (mode) {
    case OpenMode::kReadWriteCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case OpenMode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case OpenMode::kImmutable:
      flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
      name = file_uri(path, "immutable=1");
      break;
  }
  const int rc = sqlite3_open_v2(name.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    fail_runtime("{}: cannot open the database: {}", path.string(), message);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, static_cast<int>(std::min<std::int64_t>(busy_timeout.count(), std::numeric_limits<int>::max())));
}

Database::~Database() { sqlite3_close_v2(db_); }

void Database::fail_sqlite(std::string_view what) const {
  fail_sqlite(what, sqlite3_extended_errcode(db_), sqlite3_errmsg(db_));
}

void Database::fail_sqlite(std::string_view what, int code, const std::string& message) const {
  switch (code & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw BusyError(fmt::format(
          "{}: the database stayed locked by another process for more than {} while {} ({}); another mcswarm may "
          "be committing, checkpointing or exporting: try again, or stop the other program",
          path_.string(), seconds_text(busy_timeout_), what, message));
    case SQLITE_NOTADB:
      fail("{} is not an SQLite database (SQLite: {}); give the file a sweep wrote, or a new name", path_.string(),
           message);
    case SQLITE_CORRUPT:
      fail(
          "{} is damaged (SQLite: {} while {}). If it was copied while a sweep was writing it, copy it again "
          "together with its -wal file, or after the sweep finished; otherwise restore a backup, or remove it and "
          "run the sweep again",
          path_.string(), message, what);
    case SQLITE_READONLY:
      fail_runtime("{}: cannot write, the database is read-only ({}) while {}", path_.string(), message, what);
    case SQLITE_FULL:
      fail_runtime("{}: the disk is full ({}) while {}; nothing of the transaction was kept", path_.string(), message,
                   what);
    default:
      fail_runtime("{}: SQLite error while {}: {}", path_.string(), what, message);
  }
}

void Database::exec(const std::string& sql, std::string_view what) const {
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail_sqlite(what);
}

Statement::Statement(const Database& db, std::string_view sql, std::string what) : db_(&db), what_(std::move(what)) {
  if (sqlite3_prepare_v3(db.get(), sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt_,
                         nullptr) != SQLITE_OK)
    db.fail_sqlite(fmt::format("preparing the statement for {}", what_));
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::bind(int index, double value) { check(sqlite3_bind_double(stmt_, index, value)); }
void Statement::bind(int index, std::int64_t value) { check(sqlite3_bind_int64(stmt_, index, value)); }
void Statement::bind(int index, std::string_view text) {
  check(sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const int code = sqlite3_extended_errcode(db_->get());
  const std::string message = sqlite3_errmsg(db_->get());
  sqlite3_reset(stmt_);  // ready for the next use, e.g. after a rolled-back transaction
  db_->fail_sqlite(what_, code, message);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() { sqlite3_reset(stmt_); }

std::string Statement::column_text(int index) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, index));
  return text == nullptr ? std::string()
                         : std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, index)));
}

void Statement::check(int rc) const {
  if (rc != SQLITE_OK) db_->fail_sqlite(fmt::format("binding a value for {}", what_));
}

void write_transaction(const Database& db, std::string_view what, const std::function<void()>& body) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + db.busy_timeout();
  auto delay = std::chrono::milliseconds(10);
  for (;;) {
    try {
      db.exec("BEGIN IMMEDIATE", what);
      body();
      db.exec("COMMIT", what);
      return;
    } catch (const BusyError&) {
      sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);  // fails harmlessly if none is open
      if (Clock::now() + delay > deadline) throw;
      std::this_thread::sleep_for(delay);
      delay = std::min(delay * 2, std::chrono::milliseconds(1000));
    } catch (...) {
      sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

std::int64_t to_sql_integer(std::uint64_t value, std::string_view what) {
  if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    fail("{} {} does not fit SQLite's signed 64-bit INTEGER", what, value);
  return static_cast<std::int64_t>(value);
}

}  // namespace mcswarm::store_detail
