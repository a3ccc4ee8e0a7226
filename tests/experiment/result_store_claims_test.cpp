// Tests of the claims by which several sweeps share one store (experiment/result_store_claims.hpp):
// disjoint claims, waiting for runs others hold, taking over the claims of dead owners (a gone pid,
// a reused pid, a lapsed heartbeat, a SIGKILLed process), heartbeats, and leaving.
#include "mcswarm/experiment/result_store_claims.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <thread>

#include "store_test_support.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using testing::identified_sweep;
using testing::store_synthetic;
using testing::synthetic_study;
using testing::TempDir;
using ::testing::HasSubstr;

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

// An owner row of someone else, holding a claim on `run_id`.
void add_foreign_claim(const std::filesystem::path& db, const Claimant& who, double heartbeat, const std::string& run_id) {
  execute(db, fmt::format("INSERT INTO owners (owner, host, machine, pid, process_start, heartbeat) VALUES "
                          "('other', '{}', '{}', {}, '{}', {}); INSERT INTO claims (run_id, owner) VALUES ('{}', 'other')",
                          who.host, who.machine, who.pid, who.process_start, heartbeat, run_id));
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A pid that is certainly not running: a child that exited and was waited for.
std::int64_t dead_pid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  int status = 0;
  waitpid(child, &status, 0);
  return child;
}

TEST(ThisProcess, IsAliveAndKnowsItsStartTime) {
  const Claimant me = this_process();
  EXPECT_EQ(me.pid, getpid());
  EXPECT_FALSE(me.process_start.empty());
  EXPECT_FALSE(me.machine.empty());
  EXPECT_TRUE(process_is_alive(me.pid, me.process_start));
  EXPECT_FALSE(process_is_alive(me.pid, me.process_start + "0"));  // the same pid, another process
  EXPECT_FALSE(process_is_alive(dead_pid(), me.process_start));
}

TEST(ProcessIsAlive, AZombieIsDead) {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  // Not waited for yet: a zombie once it exited.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  Claimant zombie;
  bool seen_dead = false;
  while (!seen_dead && std::chrono::steady_clock::now() < deadline) {
    std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
    std::string line;
    std::getline(stat, line);
    const auto fields = line.substr(line.rfind(')') + 2);
    if (!fields.empty() && fields[0] == 'Z') {
      std::istringstream in(fields);
      std::string field;
      for (int index = 3; index <= 22 && in >> field; ++index) zombie.process_start = field;
      seen_dead = !process_is_alive(child, zombie.process_start);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(seen_dead);
}

TEST(ClaimSession, TwoSessionsClaimDisjointRunsAndEndWithEveryRunOnce) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5, 1.0}, 3));  // 24 runs
  ResultStore store_a = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  ResultStore store_b = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  ClaimSession a(store_a, specs);
  ClaimSession b(store_b, specs);
  EXPECT_NE(a.owner(), b.owner());
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM owners"), 2);

  std::multiset<std::string> computed;
  bool a_done = false;
  bool b_done = false;
  while (!a_done || !b_done) {
    for (auto [session, store, done] : {std::tuple{&a, &store_a, &a_done}, std::tuple{&b, &store_b, &b_done}}) {
      if (*done) continue;
      const SourceAnswer answer = session->next();
      if (answer.spec) {
        computed.insert(answer.spec->run_id);
        EXPECT_TRUE(store_synthetic(*store, *answer.spec, 3));
      }
      *done = answer.exhausted;
    }
  }
  EXPECT_EQ(computed.size(), specs.size());
  for (const RunSpec& spec : specs) EXPECT_EQ(computed.count(spec.run_id), 1U) << spec.key();
  EXPECT_EQ(a.stored_by_others() + b.stored_by_others(), specs.size()) << "each run was passed once by the other";
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM claims"), 0);  // storing a run drops its claim
}

TEST(ClaimSession, RunsHeldByALiveOtherAreWaitedForThenFoundStored) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));  // 4 runs
  ResultStore store_a = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  ResultStore store_b = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  ClaimSession a(store_a, specs);
  std::vector<RunSpec> held;
  for (int i = 0; i < 4; ++i) held.push_back(*a.next().spec);
  ClaimSession b(store_b, specs);
  SourceAnswer answer = b.next();
  EXPECT_FALSE(answer.spec);
  EXPECT_FALSE(answer.exhausted) << "runs claimed by a live owner are not finished";
  for (const RunSpec& spec : held) store_synthetic(store_a, spec, 3);
  answer = b.next();
  EXPECT_FALSE(answer.spec);
  EXPECT_TRUE(answer.exhausted);
  EXPECT_EQ(b.stored_by_others(), 4U);
}

TEST(ClaimSession, TheClaimsOfAGoneProcessOnThisMachineAreTakenOverAtOnce) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  Claimant gone = this_process();
  gone.pid = dead_pid();
  add_foreign_claim(dir / "r.sqlite", gone, wall_now(), specs[0].run_id);
  ClaimSession session(store, {specs[0]});
  const SourceAnswer answer = session.next();
  ASSERT_TRUE(answer.spec);
  EXPECT_EQ(answer.spec->run_id, specs[0].run_id);
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM owners WHERE owner = 'other'"), 0);
}

TEST(ClaimSession, AReusedPidIsNotItsOldOwner) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  Claimant earlier = this_process();  // this very pid, but a process started at another time
  earlier.process_start = "1";
  add_foreign_claim(dir / "r.sqlite", earlier, wall_now(), specs[0].run_id);
  ClaimSession session(store, {specs[0]});
  EXPECT_TRUE(session.next().spec);
}

TEST(ClaimSession, AnOwnerOnAnotherMachineIsDeadWhenItsHeartbeatLapsed) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  Claimant elsewhere{"node7", "another-boot/pid:[1]", 1, "1"};
  add_foreign_claim(dir / "r.sqlite", elsewhere, 1000.0, specs[0].run_id);
  double now = 1000.0 + 119.0;
  ClaimOptions options;
  options.clock = [&] { return now; };
  options.heartbeat_timeout_s = 120.0;
  ClaimSession session(store, {specs[0]}, options);
  SourceAnswer answer = session.next();
  EXPECT_FALSE(answer.spec) << "a heartbeat 119 s old is live with a 120 s timeout";
  EXPECT_FALSE(answer.exhausted);
  now = 1000.0 + 121.0;
  answer = session.next();
  ASSERT_TRUE(answer.spec);
  EXPECT_EQ(answer.spec->run_id, specs[0].run_id);
}

TEST(ClaimSession, TheHeartbeatIsRefreshedAndRejoinsAfterBeingTakenForDead) {
  const TempDir dir;
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  double now = 5000.0;
  std::mutex mutex;
  ClaimOptions options;
  options.heartbeat_interval_s = 0.02;
  options.clock = [&] {
    const std::lock_guard lock(mutex);
    return now;
  };
  ClaimSession session(store, {}, options);
  const std::string beat = "SELECT count(*) FROM owners WHERE heartbeat = 6000";
  {
    const std::lock_guard lock(mutex);
    now = 6000.0;
  }
  const auto wait_for_beat = [&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (count_rows(dir / "r.sqlite", beat) != 1 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return count_rows(dir / "r.sqlite", beat);
  };
  EXPECT_EQ(wait_for_beat(), 1);
  execute(dir / "r.sqlite", "DELETE FROM owners");  // as another sweep that took it for dead
  EXPECT_EQ(wait_for_beat(), 1) << "the owner row did not come back";
}

TEST(ClaimSession, LeavingRemovesTheOwnerAndItsClaims) {
  const TempDir dir;
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 1));
  ResultStore store = ResultStore::open_study(dir / "r.sqlite", synthetic_study());
  {
    ClaimSession session(store, specs);
    (void)session.next();
    (void)session.next();
    EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM claims"), 2);
  }
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM claims"), 0);
  EXPECT_EQ(count_rows(dir / "r.sqlite", "SELECT count(*) FROM owners"), 0);
}

// A real process claims a run and is killed with SIGKILL while holding it; a sweep running in
// this process takes the run over as soon as it reaches it.
TEST(ClaimSession, TheClaimOfASigkilledProcessIsTakenOver) {
  const TempDir dir;
  const auto db = dir / "r.sqlite";
  const auto specs = identified_sweep(testing::paper_axes({0.5}, 2));  // 8 runs
  { (void)ResultStore::open_study(db, synthetic_study()); }
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      ResultStore store = ResultStore::open_study(db, synthetic_study());
      ClaimSession session(store, specs);
      if (!session.next().spec) _exit(3);
      const char byte = 1;
      if (write(ready[1], &byte, 1) != 1) _exit(4);
      pause();  // holds the claim until killed
    } catch (...) {
      _exit(5);
    }
    _exit(6);
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1) << "the child did not claim a run";
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM claims"), 1);
  kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));

  ResultStore store = ResultStore::open_study(db, synthetic_study());
  ClaimSession session(store, specs);
  std::set<std::string> computed;
  for (SourceAnswer answer = session.next(); !answer.exhausted; answer = session.next()) {
    ASSERT_TRUE(answer.spec) << "a dead owner's claim made the session wait";
    computed.insert(answer.spec->run_id);
    store_synthetic(store, *answer.spec, 2);
  }
  EXPECT_EQ(computed.size(), specs.size());
  EXPECT_EQ(count_rows(db, "SELECT count(*) FROM runs"), 8);
}

}  // namespace
}  // namespace mcswarm
