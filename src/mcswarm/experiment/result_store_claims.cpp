#include "mcswarm/experiment/result_store_claims.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/result_store_sqlite.hpp"

namespace mcswarm {

using store_detail::Database;
using store_detail::OpenMode;
using store_detail::Statement;
using store_detail::write_transaction;

namespace {

std::string read_first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// The state (field 3) and start time (field 22) of /proc/<pid>/stat, or nothing if it is gone.
struct ProcessStat {
  char state = '?';
  std::string start;
};

std::optional<ProcessStat> read_stat(const std::string& pid) {
  const std::string line = read_first_line("/proc/" + pid + "/stat");
  const auto name_end = line.rfind(')');  // the command name may contain spaces and parentheses
  if (name_end == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(name_end + 1));
  ProcessStat stat;
  fields >> stat.state;
  std::string field;
  for (int index = 4; index <= 22 && fields >> field; ++index)
    if (index == 22) stat.start = field;
  if (stat.start.empty()) return std::nullopt;
  return stat;
}

std::string machine_id() {
  const std::string boot = read_first_line("/proc/sys/kernel/random/boot_id");
  std::array<char, 128> buffer{};
  const ssize_t length = readlink("/proc/self/ns/pid", buffer.data(), buffer.size() - 1);
  if (boot.empty() || length <= 0) return "";  // unknown: other owners are judged by their heartbeat
  return boot + "/" + std::string(buffer.data(), static_cast<std::size_t>(length));
}

// The owners row of a sweep process: who it is and its latest heartbeat (replacing an old row).
void register_owner(const Database& db, const std::string& owner, const Claimant& me, double heartbeat,
                    const char* what) {
  Statement insert(db,
                   "INSERT OR REPLACE INTO owners (owner, host, machine, pid, process_start, heartbeat) "
                   "VALUES (?, ?, ?, ?, ?, ?)",
                   what);
  insert.bind(1, owner);
  insert.bind(2, me.host);
  insert.bind(3, me.machine);
  insert.bind(4, me.pid);
  insert.bind(5, me.process_start);
  insert.bind(6, heartbeat);
  insert.run();
}

}  // namespace

Claimant this_process() {
  Claimant claimant;
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) == 0) claimant.host = host.data();
  claimant.machine = machine_id();
  claimant.pid = getpid();
  if (const auto stat = read_stat("self")) claimant.process_start = stat->start;
  return claimant;
}

bool process_is_alive(std::int64_t pid, std::string_view process_start) {
  const auto stat = read_stat(std::to_string(pid));
  return stat && stat->state != 'Z' && stat->state != 'X' && stat->start == process_start;
}

bool owner_is_alive(const Claimant& owner, double heartbeat, const Claimant& judge, double now,
                    double heartbeat_timeout_s) {
  const bool same_machine = !owner.machine.empty() && owner.machine == judge.machine;
  if (same_machine) return process_is_alive(owner.pid, owner.process_start);
  return now - heartbeat <= heartbeat_timeout_s;
}

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

struct ClaimSession::Statements {
  explicit Statements(const Database& db)
      : owners(db, "SELECT owner, machine, pid, process_start, heartbeat FROM owners WHERE owner != ?",
               "reading the owners"),
        remove_claims(db, "DELETE FROM claims WHERE owner = ?", "taking over a dead sweep's claims"),
        remove_owner(db, "DELETE FROM owners WHERE owner = ?", "removing a dead sweep"),
        remove_orphans(db, "DELETE FROM claims WHERE owner NOT IN (SELECT owner FROM owners)",
                       "removing orphaned claims"),
        state(db, "SELECT (SELECT 1 FROM runs WHERE run_id = ?1), (SELECT owner FROM claims WHERE run_id = ?1)",
              "looking up a run's claim"),
        claim(db, "INSERT INTO claims (run_id, owner) VALUES (?, ?)", "claiming a run") {}

  Statement owners;
  Statement remove_claims;
  Statement remove_owner;
  Statement remove_orphans;
  Statement state;
  Statement claim;
};

ClaimSession::ClaimSession(ResultStore& store, std::vector<RunSpec> runs, ClaimOptions options)
    : store_(store),
      statements_(std::make_unique<Statements>(store.database())),
      runs_(std::move(runs)),
      options_(std::move(options)) {
  static std::atomic<int> sessions{0};
  const Claimant& me = options_.claimant;
  owner_ = fmt::format("{}:{}:{}:{}", me.host, me.pid, me.process_start, sessions++);
  write_transaction(store_.database(), "joining the store's writers", [&] {
    register_owner(store_.database(), owner_, me, now(), "joining the store's writers");
  });
  heartbeat_ = std::jthread([this](const std::stop_token& stop) { heartbeat_loop(stop); });
}

ClaimSession::~ClaimSession() {
  heartbeat_.request_stop();
  heartbeat_wakeup_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
  try {
    write_transaction(store_.database(), "leaving the store's writers", [&] {
      statements_->remove_claims.bind(1, owner_);
      statements_->remove_claims.run();
      statements_->remove_owner.bind(1, owner_);
      statements_->remove_owner.run();
    });
  } catch (const Error&) {
    // Left behind, the rows are removed by the next sweep: this process will not be alive.
  }
}

double ClaimSession::now() const {
  return options_.clock ? options_.clock() : unix_seconds();
}

void ClaimSession::reap() const {
  Statement& owners = statements_->owners;
  owners.bind(1, owner_);
  std::vector<std::string> dead;
  const double time = now();
  while (owners.step()) {
    const Claimant owner{"", owners.column_text(1), owners.column_int64(2), owners.column_text(3)};
    if (!owner_is_alive(owner, owners.column_double(4), options_.claimant, time, options_.heartbeat_timeout_s))
      dead.push_back(owners.column_text(0));
  }
  owners.reset();
  for (const std::string& owner : dead) {
    statements_->remove_claims.bind(1, owner);
    statements_->remove_claims.run();
    statements_->remove_owner.bind(1, owner);
    statements_->remove_owner.run();
  }
  // Claims whose owner row is gone (its owner was removed as dead) are no one's.
  statements_->remove_orphans.run();
}

SourceAnswer ClaimSession::next() {
  {
    const std::lock_guard lock(heartbeat_mutex_);
    if (heartbeat_failure_) fail_runtime("{}", *heartbeat_failure_);
  }
  const Database& db = store_.database();
  std::optional<RunSpec> claimed;
  std::size_t cursor = 0;
  std::vector<std::size_t> deferred;
  std::size_t found_stored = 0;
  // The body starts from the committed state each time write_transaction retries it.
  write_transaction(db, "claiming a run", [&] {
    claimed.reset();
    cursor = cursor_;
    deferred = deferred_;
    found_stored = 0;
    reap();
    Statement& state = statements_->state;
    Statement& claim = statements_->claim;
    enum class Seen { kStored, kClaimed, kFree };
    const auto look = [&](const RunSpec& spec) {
      state.bind(1, spec.run_id);
      state.step();
      const Seen seen = !state.column_is_null(0) ? Seen::kStored : !state.column_is_null(1) ? Seen::kClaimed : Seen::kFree;
      state.reset();
      return seen;
    };
    const auto take = [&](const RunSpec& spec) {
      claim.bind(1, spec.run_id);
      claim.bind(2, owner_);
      claim.run();
      claimed = spec;
    };
    while (cursor < runs_.size()) {
      const std::size_t index = cursor++;
      switch (look(runs_[index])) {
        case Seen::kStored:
          ++found_stored;
          break;
        case Seen::kClaimed:
          deferred.push_back(index);
          break;
        case Seen::kFree:
          take(runs_[index]);
          return;
      }
    }
    for (auto it = deferred.begin(); it != deferred.end();) {
      const RunSpec& spec = runs_[*it];
      const Seen seen = look(spec);
      if (seen == Seen::kClaimed) {
        ++it;
        continue;
      }
      it = deferred.erase(it);
      if (seen == Seen::kStored) {
        ++found_stored;
        continue;
      }
      take(spec);
      return;
    }
  });
  cursor_ = cursor;
  deferred_ = std::move(deferred);
  stored_by_others_ += found_stored;
  if (claimed) return {.spec = std::move(claimed), .exhausted = false};
  return {.spec = std::nullopt, .exhausted = deferred_.empty()};
}

void ClaimSession::heartbeat_loop(const std::stop_token& stop) {
  try {
    const Database db(store_.path(), OpenMode::kReadWriteCreate, store_.database().busy_timeout());
    db.exec("PRAGMA synchronous = NORMAL", "setting pragmas");  // as the store's own connection
    const auto interval = std::chrono::duration<double>(options_.heartbeat_interval_s);
    for (;;) {
      {
        std::unique_lock lock(heartbeat_mutex_);
        heartbeat_wakeup_.wait_for(lock, stop, interval, [] { return false; });
        if (stop.stop_requested()) return;
      }
      write_transaction(db, "refreshing the heartbeat", [&] {
        Statement update(db, "UPDATE owners SET heartbeat = ? WHERE owner = ?", "refreshing the heartbeat");
        update.bind(1, now());
        update.bind(2, owner_);
        update.run();
        if (sqlite3_changes(db.get()) == 0) {
          // Another sweep took this one for dead (its heartbeat lapsed); join again. Its claims are
          // gone: the runs in progress may be computed twice, and write_run keeps one copy.
          register_owner(db, owner_, options_.claimant, now(), "joining the store's writers again");
        }
      });
    }
  } catch (const std::exception& error) {
    const std::lock_guard lock(heartbeat_mutex_);
    heartbeat_failure_ = fmt::format("the heartbeat of this sweep failed: {}", error.what());
  }
}

}  // namespace mcswarm
