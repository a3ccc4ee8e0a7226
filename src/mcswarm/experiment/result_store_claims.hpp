// Several sweeps on one store: each claims the runs it computes, so none is computed twice while
// its claim is live, and the claims of a sweep that died are taken over.
//
// A sweep process joins the store as an owner (a row of `owners`: host, machine, pid, the
// process's start time, a heartbeat refreshed every few seconds by a thread of its own) and takes
// runs one at a time: in one write transaction it first removes the owners that died, with their
// claims, then claims (a row of `claims`) the first run of its list that is neither stored nor
// claimed. Storing a run removes its claim in the run's own transaction. When only runs claimed by
// live others are left, it answers "ask again later", and finishes when they are stored, or takes
// them over when their owner dies; so every sweep returns only once the whole list is stored.
//
// When an owner is dead:
//   - on the same machine (same kernel boot and pid namespace): its pid no longer runs, is a
//     zombie, or runs a process started at another time (the pid was reused); this is exact and
//     immediate, so a SIGKILLed sweep's runs are taken over at once;
//   - on another machine (a shared file system): its heartbeat is older than the timeout, which
//     needs the machines' clocks to agree to well within the timeout (NTP).
// Taking over a claim whose owner was only slow (its heartbeat lapsed) at worst computes a run
// twice; ResultStore::write_run then keeps the first copy (runs are deterministic).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm {

namespace store_detail {
class Statement;
}  // namespace store_detail

/// Who a claimant is.
struct Claimant {
  std::string host;           ///< host name, for people reading the owners table
  std::string machine;        ///< kernel boot id + pid namespace: pids are comparable within one machine
  std::int64_t pid = 0;
  std::string process_start;  ///< the process's start time (ticks since boot), to tell reused pids apart
};

/// This process as a claimant.
[[nodiscard]] Claimant this_process();

/// Whether process `pid` of this machine is running (not a zombie) and started at `process_start`.
[[nodiscard]] bool process_is_alive(std::int64_t pid, std::string_view process_start);

/// An owner of another machine is dead when its heartbeat is this old, s (the default).
inline constexpr double kHeartbeatTimeoutSeconds = 120.0;

/// Whether `owner` (a row of the owners table; its heartbeat in seconds since the epoch) is a live
/// sweep, as `judge` sees it at time `now` (see the header comment).
[[nodiscard]] bool owner_is_alive(const Claimant& owner, double heartbeat, const Claimant& judge, double now,
                                  double heartbeat_timeout_s = kHeartbeatTimeoutSeconds);

/// Seconds since the Unix epoch by the system clock.
[[nodiscard]] double unix_seconds();

struct ClaimOptions {
  double heartbeat_interval_s = 5.0;  ///< how often the owner row's heartbeat is refreshed
  double heartbeat_timeout_s = kHeartbeatTimeoutSeconds;  ///< see owner_is_alive
  Claimant claimant = this_process();
  std::function<double()> clock;      ///< seconds since the Unix epoch; empty: the system clock
};

class ClaimSession {
 public:
  /// Joins `store` as an owner that will compute `runs` (specs with run ids), taken in this order.
  ClaimSession(ResultStore& store, std::vector<RunSpec> runs, ClaimOptions options = {});
  ClaimSession(const ClaimSession&) = delete;
  ClaimSession& operator=(const ClaimSession&) = delete;
  /// Leaves the store: removes this owner's remaining claims and its owner row.
  ~ClaimSession();

  /// Claims the next run (see the header comment): a spec; or none and exhausted (every run of the
  /// list is stored or claimed by this owner); or none and not exhausted (only runs claimed by live
  /// others are left: ask again later). For BatchRunner's SpecSource.
  SourceAnswer next();

  /// Runs of the list that turned out to be stored by other sweeps during this session.
  [[nodiscard]] std::size_t stored_by_others() const { return stored_by_others_; }
  /// This owner's name in the owners and claims tables ("host:pid:start:n").
  [[nodiscard]] const std::string& owner() const { return owner_; }

 private:
  [[nodiscard]] double now() const;
  void reap() const;
  void heartbeat_loop(const std::stop_token& stop);

  struct Statements;  // prepared once: a claim is one short transaction per run

  ResultStore& store_;
  std::unique_ptr<Statements> statements_;
  std::vector<RunSpec> runs_;
  ClaimOptions options_;
  std::string owner_;
  std::size_t cursor_ = 0;             ///< runs_[0, cursor_) were claimed, found stored or deferred
  std::vector<std::size_t> deferred_;  ///< runs claimed by others when we reached them
  std::size_t stored_by_others_ = 0;

  std::mutex heartbeat_mutex_;
  std::condition_variable_any heartbeat_wakeup_;
  std::optional<std::string> heartbeat_failure_;  ///< guarded by heartbeat_mutex_
  std::jthread heartbeat_;                        ///< last: started after everything it uses
};

}  // namespace mcswarm
