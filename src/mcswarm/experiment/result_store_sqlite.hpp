// Thin RAII wrappers over SQLite's C API for the result store (result_store*.cpp only).
//
// Every failure becomes an mcswarm::Error that names the file and what was being done, with the
// kind the CLI turns into an exit status (core/error.hpp):
//   - the file is not a database, or is damaged (SQLITE_NOTADB, SQLITE_CORRUPT): a bad input file,
//     kUsage, with a hint about copies made without their -wal file;
//   - another process keeps the database locked (SQLITE_BUSY, SQLITE_LOCKED) longer than the busy
//     timeout: kRuntime, as a BusyError, which `Transaction::run` retries with a bounded backoff;
//   - anything else (a full disk, an I/O error, read-only media, a constraint): kRuntime.
//
// Locks: SQLite's busy handler already waits (with growing sleeps) up to the busy timeout whenever
// a lock is taken; the few cases it does not cover (a write lock held while a checkpoint or a WAL
// recovery runs) surface as BusyError and are retried at the level of the whole transaction.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "mcswarm/core/error.hpp"

namespace mcswarm::store_detail {

/// An SQLite error caused by another connection holding a lock; the transaction may be retried.
class BusyError : public Error {
 public:
  explicit BusyError(const std::string& message) : Error(message, ErrorKind::kRuntime) {}
};

/// How a database file is opened.
enum class OpenMode {
  kReadWriteCreate,  ///< sweeps and merges: create the file if missing
  kReadWrite,        ///< readers of an existing file on writable storage: never write, but as the last
                     ///< connection to close, checkpoint and remove the -wal and -shm files
  kImmutable,        ///< readers of a file on read-only media: no locks, no -shm (SQLite's immutable=1)
};

class Database {
 public:
  Database(const std::filesystem::path& path, OpenMode mode, std::chrono::milliseconds busy_timeout);
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  [[nodiscard]] sqlite3* get() const { return db_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::chrono::milliseconds busy_timeout() const { return busy_timeout_; }

  /// Throws the Error that the connection's last failure means (see the header comment).
  [[noreturn]] void fail_sqlite(std::string_view what) const;
  /// The same for a failure whose (extended) code and message were taken earlier.
  [[noreturn]] void fail_sqlite(std::string_view what, int code, const std::string& message) const;

  /// Runs SQL that returns no rows.
  void exec(const std::string& sql, std::string_view what) const;

 private:
  std::filesystem::path path_;
  std::chrono::milliseconds busy_timeout_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, std::string_view sql, std::string what);
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  void bind(int index, double value);
  void bind(int index, std::int64_t value);
  void bind(int index, std::string_view text);

  /// Steps once: true if a row is available, false when done. Resets the statement on failure.
  bool step();
  /// Steps a statement that returns no rows, then resets it for the next use.
  void run();
  /// Makes the statement ready to run again. Bindings are kept: every use binds every parameter.
  void reset();

  [[nodiscard]] double column_double(int index) const { return sqlite3_column_double(stmt_, index); }
  [[nodiscard]] std::int64_t column_int64(int index) const { return sqlite3_column_int64(stmt_, index); }
  [[nodiscard]] std::string column_text(int index) const;
  [[nodiscard]] bool column_is_null(int index) const { return sqlite3_column_type(stmt_, index) == SQLITE_NULL; }

 private:
  void check(int rc) const;

  const Database* db_;
  std::string what_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// Runs `body` in a write transaction (BEGIN IMMEDIATE ... COMMIT). On BusyError the transaction is
/// rolled back and retried after 10, 20, 40, ... ms (at most 1 s apart) until the database's busy
/// timeout has passed, then fails with a runtime Error; any other exception rolls back and propagates.
void write_transaction(const Database& db, std::string_view what, const std::function<void()>& body);

/// `value` as SQLite's signed 64-bit INTEGER; fails (Error) if it does not fit.
[[nodiscard]] std::int64_t to_sql_integer(std::uint64_t value, std::string_view what);

}  // namespace mcswarm::store_detail
