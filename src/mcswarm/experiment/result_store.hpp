// The result store: a study's durable, growing memory, one SQLite database, written one finished
// run at a time.
//
// What a run is. A run is identified by what it is, not by where it sits in a sweep: its identity
// is its effective config (the study's config with the run's sweep assignments applied, [sweep]
// removed, in canonical form: experiment/config.hpp `effective_config_text`) plus the behaviour
// version of the program (core/version.hpp). Its id is a 64-bit FNV-1a hash of that identity, as
// 16 hex digits (`run_id_for`); the store keeps the identity next to the id and refuses two
// different identities with one id. So a run has the same id in every sweep that contains it:
// a sweep runs exactly the runs of its expansion the store does not hold yet, a study grows (more
// arenas, another k, another policy) by adding runs, and exports are byte-identical however the
// store was filled (one process or several, --jobs 1 or 2, grown or fresh, merged shards, MPI).
//
// What a study is. A store belongs to one study: its base config (the effective config without
// any run's assignments) is fixed when the store is created; a sweep with another base config is
// refused (with the first differing line), because plots and exports group runs by policy and k
// and would silently mix two experiments. The sweep itself is free to change: that is how a
// study grows. Runs of two behaviour versions are not mixed unless asked (allow_mixed_versions).
//
// Why SQLite: a sweep must survive Ctrl-C, kill -9 and power loss without losing or duplicating
// anything. Each finished run is written in ONE transaction (its row in `runs` and all its
// per-second samples), so after any interruption a run is either completely present or completely
// absent. Durability: write-ahead log with synchronous=NORMAL; a committed run survives the
// process dying the moment write_run returns; after an OS crash or a power cut the last few commits
// may be rolled back (whole runs, never a corrupt file) and the resumed sweep redoes them. A finished
// sweep checkpoints the log (`checkpoint`), so that the .sqlite file alone is complete.
//
// Trust. Before a sweep or a merge uses a store, SQLite's `PRAGMA quick_check` must pass: a store
// with damaged pages is refused (a usage error naming the file), never taken as complete. A store
// whose owners table lists writers but that has no -wal file beside it was copied without its
// log: the copy lacks the runs committed since its last checkpoint, which is said (warnings()),
// and a sweep on it redoes them. Stores on read-only media are opened immutable for reading.
//
// Schema (version 2):
//   meta(key TEXT PRIMARY KEY, value TEXT)       schema_version, the study's config_text and
//                                                config_hash, created_by; free keys (set_meta)
//   runs(run_id TEXT PRIMARY KEY, policy, k, seed, behaviour_version, program_version, config,
//        wall_seconds, finished_at)              config = the run's effective config (its identity)
//   series(run_id, <one column per kMetricColumns entry>)  PRIMARY KEY (run_id, time_s), WITHOUT ROWID
//   owners(owner, host, machine, pid, process_start, heartbeat, started_at)  sweeps writing now
//   claims(run_id, owner, claimed_at)            runs being computed (experiment/result_store_claims.hpp)
// The series columns are generated from kMetricColumns (REAL for double members, INTEGER for
// counters), so adding a metric there adds it here, to the export and to load_series.
//
// Export: runs.csv (run_id, policy, k, seed, behaviour_version, then every config key whose value
// differs between the store's runs) and series.csv (run_id, then the metric columns), runs sorted
// by (policy, k, seed, run_id) and samples by time, numbers in the shortest text that reads back
// to the same value, so the bytes depend only on which runs are stored and their results.
//
// A ResultStore is one connection; use it from one thread at a time (the batch runner's source
// and sink).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/core/hash.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

namespace store_detail {
class Database;
}  // namespace store_detail

/// What a sweep writes into a store: the study it belongs to and the program writing.
struct StudyIdentity {
  std::string config_text;                    ///< the study's base config: effective_config_text(source, {})
  int behaviour_version = kBehaviourVersion;  ///< of the runs this program computes
  std::string program_version;                ///< recorded with each run (not part of any identity)
};

/// A run's id: fnv1a64("behaviour_version = V\n" + effective config text) as 16 lowercase hex digits.
[[nodiscard]] std::string run_id_for(std::string_view effective_config_text, int behaviour_version);

/// A run as stored (everything but the series, which load_series reads).
struct StoredRun {
  std::string run_id;
  std::string policy;
  double k = 0.0;
  std::uint64_t seed = 0;
  int behaviour_version = 0;
  std::string program_version;
  std::string config_text;  ///< the run's effective config
  double wall_seconds = 0.0;
  std::string finished_at;  ///< UTC, ISO 8601, when the run was committed
};

/// One condition of a run selection: a short name (policy, k, seed, behaviour_version) or a dotted
/// key of the runs' effective config, and the value it must have.
struct RunCondition {
  std::string key;
  SweepValue value;
};

/// Which runs an export takes: those meeting every condition (all runs if there are none).
struct RunFilter {
  std::vector<RunCondition> conditions;

  /// Parses `policy=mixed,k=0.25,radio.mac.expiry=always` (values as TOML, or a bare word as a
  /// string). Fails (usage Error naming --where) on a condition without '=' or without a key.
  [[nodiscard]] static RunFilter parse(std::string_view text);
};

struct StoreOptions {
  bool check_integrity = true;                     ///< run PRAGMA quick_check when opening
  std::chrono::milliseconds busy_timeout{60'000};  ///< how long a lock held by another process is waited for
  bool allow_mixed_versions = false;               ///< open_study: accept runs of other behaviour versions
};

/// What a merge did.
struct MergeOutcome {
  std::size_t copied = 0;      ///< runs added to the output
  std::size_t duplicates = 0;  ///< runs already in the output with identical results, skipped
};

class ResultStore {
 public:
  /// Opens the store at `path` for a sweep of `identity`, creating it (and the schema) if it does
  /// not exist or has no tables. Fails if the store is read-only (runtime error), damaged, not an
  /// mcswarm store of this schema version, of another base config, or holds runs of another
  /// behaviour version (unless options.allow_mixed_versions) (usage errors).
  [[nodiscard]] static ResultStore open_study(const std::filesystem::path& path, const StudyIdentity& identity,
                                              const StoreOptions& options = {});

  /// Opens an existing store for reading (export, plots, merges), whatever its study; immutable
  /// when the file or its folder is not writable. Fails if it does not exist, is damaged (when
  /// options.check_integrity), or is not an mcswarm store of this schema version.
  [[nodiscard]] static ResultStore open_existing(const std::filesystem::path& path, const StoreOptions& options = {});

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  /// What the user should know about the store (e.g. it was copied without its -wal file).
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

  /// The study's base config text, as recorded when the store was created.
  [[nodiscard]] std::string study_config_text() const;
  /// Ids of the runs present, ascending.
  [[nodiscard]] std::vector<std::string> run_ids() const;
  /// How many runs each behaviour version has.
  [[nodiscard]] std::map<int, std::size_t> behaviour_versions() const;

  /// Stores a finished run (its spec's run id must be run_id_for(config_text, the identity's
  /// behaviour version)) and all its samples in one transaction, and removes any claim on it.
  /// Returns false, storing nothing, if the run is already there (another sweep stored it after
  /// taking over a claim this one had lost). Fails if another identity has the same id, or on any
  /// SQLite error (nothing of the run is stored then).
  bool write_run(const RunRecord& record, std::string_view config_text);

  /// Stores a run read from another store (merge): as write_run, with the run's own versions.
  bool copy_run(const StoredRun& run, const std::vector<SecondSample>& series);

  /// A free key/value entry of the meta table (e.g. "link.pdr_max" for the plots); overwrites.
  /// The identity keys (schema_version, config_text, config_hash, created_by) cannot be set.
  void set_meta(std::string_view key, std::string_view value);
  [[nodiscard]] std::optional<std::string> meta(std::string_view key) const;

  /// Every stored run, by ascending id.
  [[nodiscard]] std::vector<StoredRun> load_runs() const;

  /// The series of run `run_id`, by ascending time (empty if the run is absent).
  [[nodiscard]] std::vector<SecondSample> load_series(std::string_view run_id) const;

  /// Writes `dir`/runs.csv and `dir`/series.csv (creating `dir`) for the runs `filter` selects; see
  /// the header comment. Each file appears complete or not at all (written to a temporary name,
  /// checked through its close, then renamed; removed on failure). Fails with a usage Error naming
  /// the key or value if a condition's key is neither a short name nor a key of the runs' configs,
  /// or its value has another type; with a runtime Error if the files cannot be written.
  /// Returns the number of runs exported.
  std::size_t export_csv(const std::filesystem::path& dir, const RunFilter& filter = {}) const;

  /// Copies the write-ahead log into the database file and empties it, so that the .sqlite file
  /// alone is complete. Other connections may keep it from finishing; that is not an error.
  void checkpoint();

  /// The connection, for the store's own modules (claims, merges).
  [[nodiscard]] const store_detail::Database& database() const;

 private:
  struct Impl;
  ResultStore(std::filesystem::path path, std::unique_ptr<Impl> impl);
  // Inside an open write transaction: stores `run` unless it is there (false); see write_run.
  bool insert_run(const StoredRun& run, const std::vector<SecondSample>& series);
  friend MergeOutcome merge_stores(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs,
                                   const StoreOptions& options);

  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
  StudyIdentity identity_;
  std::vector<std::string> warnings_;
};

/// Merges the runs of `inputs` into `output` (created if missing), in one transaction: nothing is
/// written unless everything can be. Every store must pass quick_check and belong to the same
/// study (base config) with the same behaviour versions (the output's too, if it exists; unless
/// options.allow_mixed_versions); a run present twice with identical results is skipped, with
/// different results (or another identity under one id) the merge is refused naming the run.
MergeOutcome merge_stores(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs,
                          const StoreOptions& options = {});

}  // namespace mcswarm
