// Programs running beside a test: started in the background, waited for, killed, and looked at
// through their store (for the tests of several sweeps on one store, killed sweeps and MPI jobs).
// Header only; POSIX and Linux (/proc).
#pragma once

#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.hpp"

namespace mcswarm::test {

/// A shell command running in the background, in a session of its own (so that everything it
/// starts can be found and killed), with stdout and stderr in temporary files.
class Background {
 public:
  explicit Background(const std::string& command_line)
      : out_(unique_temp_file("mcswarm-bg-out")), err_(unique_temp_file("mcswarm-bg-err")) {
    pid_ = fork();
    if (pid_ == 0) {
      setsid();
      const std::string redirected =
          "exec " + command_line + " >" + shell_quote(out_.string()) + " 2>" + shell_quote(err_.string()) + " </dev/null";
      execl("/bin/sh", "sh", "-c", redirected.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() {
    if (!waited_) {
      kill_all(SIGKILL);
      (void)wait();
    }
    std::filesystem::remove(out_);
    std::filesystem::remove(err_);
  }

  [[nodiscard]] pid_t pid() const { return pid_; }

  /// Sends `signal` to the program itself.
  void signal(int signal) const { ::kill(pid_, signal); }

  /// Sends `signal` to every process of the program's session (e.g. mpirun and its ranks).
  void kill_all(int signal) const {
    for (const pid_t member : session_members()) ::kill(member, signal);
  }

  /// The live processes of the program's session, the program included (until it is waited for).
  [[nodiscard]] std::vector<pid_t> session_members() const {
    std::vector<pid_t> members;
    for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
      const std::string name = entry.path().filename();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      const pid_t member = std::stoi(name);
      if (getsid(member) == pid_) members.push_back(member);
    }
    return members;
  }

  /// Waits for the program to end; its exit code (-1 if a signal ended it) and output.
  CliResult wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    CliResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    signalled_ = WIFSIGNALED(status);
    result.out = read_whole_file(out_);
    result.err = read_whole_file(err_);
    return result;
  }
  [[nodiscard]] bool signalled() const { return signalled_; }

 private:
  std::filesystem::path out_;
  std::filesystem::path err_;
  pid_t pid_ = -1;
  bool waited_ = false;
  bool signalled_ = false;
};

/// The first column of the first row of `sql` on the store at `db` as a number, through a
/// connection of its own; -1 if the store cannot be read (yet).
inline std::int64_t query_number(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* connection = nullptr;
  std::int64_t value = -1;
  if (sqlite3_open_v2(db.c_str(), &connection, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(connection, 5000);
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(connection, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW)
      value = sqlite3_column_int64(statement, 0);
    sqlite3_finalize(statement);
  }
  sqlite3_close(connection);
  return value;
}

/// The text values of the first column of `sql` on the store at `db`.
inline std::vector<std::string> query_texts(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* connection = nullptr;
  std::vector<std::string> values;
  if (sqlite3_open_v2(db.c_str(), &connection, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(connection, 5000);
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(connection, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK)
      while (sqlite3_step(statement) == SQLITE_ROW)
        values.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(statement, 0)));
    sqlite3_finalize(statement);
  }
  sqlite3_close(connection);
  return values;
}

/// Polls `condition` every 5 ms until it holds or `seconds` passed; whether it held.
inline bool wait_until(const std::function<bool()>& condition, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// runs.csv and series.csv of `mcswarm export --db DB --csv DIR`, concatenated.
inline std::string exported(const std::filesystem::path& db, const std::filesystem::path& dir) {
  const auto result = run_mcswarm({"export", "--db", db.string(), "--csv", dir.string()});
  if (result.exit_code != 0) return "export failed: " + result.err;
  return read_whole_file(dir / "runs.csv") + read_whole_file(dir / "series.csv");
}

}  // namespace mcswarm::test
