// The result store: one SQLite database per experiment, written one finished run at a time.
//
// Why SQLite: a sweep of 1600 runs takes a while, and must survive Ctrl-C, kill -9 and power
// loss without losing or duplicating anything. Each finished run is written in ONE transaction (its
// row in `runs`, its swept parameters, and all its per-second samples), so after any interruption
// a run is either completely present or completely absent; restarting the sweep skips the runs
// present (`unfinished`) and redoes the others. Primary keys make a duplicate impossible rather
// than unlikely.
//
// Durability: write-ahead log with synchronous=NORMAL. A committed run survives the process dying
// (Ctrl-C, kill -9, a crash) the moment write_run returns. After an OS crash or a power cut the
// last few commits may be rolled back: whole runs, never part of one, and never a corrupt file;
// the resumed sweep simply redoes them. synchronous=FULL would buy keeping those few runs at one
// fsync per run (measured about 7 ms on the development VM, against 1.5 ms for the whole write and
// < 100 ms for the run), paid by every sweep; recomputing a few runs after a power cut is cheaper.
//
// A database belongs to one experiment: it stores the config text, its hash (FNV-1a 64 over the
// canonical form of the TOML, so comments, blank lines and key order do not matter), the program
// version and the sweep's description. Opening it with another config or another program version
// is refused, because mixing results of two experiments in one table is silent corruption.
//
// Schema (version 1):
//   meta(key TEXT PRIMARY KEY, value TEXT)                   identity + free key/value (set_meta)
//   runs(run_id INTEGER PRIMARY KEY, run_key TEXT UNIQUE, policy, k, seed, wall_seconds, finished_at)
//   assignments(run_id, position, key, type, value)          the run's swept parameters, in axis order
//   series(run_id, <one column per kMetricColumns entry>)    PRIMARY KEY (run_id, time_s), WITHOUT ROWID
// The series columns are generated from kMetricColumns (REAL for double members, INTEGER for
// counters), so adding a metric there adds it here, to the export and to load_series.
//
// Export: runs.csv (run_id, policy, k, seed, then one column per swept key path) and series.csv
// (run_id, then the metric columns), sorted by run id and time, numbers in the shortest text that
// reads back to the same value, so the bytes depend only on the results.
//
// A ResultStore is one connection; use it from one thread at a time (the batch runner's sink).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

/// What makes two sweeps the same experiment.
struct ExperimentIdentity {
  std::string config_text;        ///< the TOML config as written (stored verbatim; hashed canonically)
  std::string program_version;    ///< e.g. "0.1.0"
  std::string sweep_description;  ///< describe_sweep(axes), for people reading the database
};

/// The config text in canonical form: parsed as TOML and written back (keys sorted, comments and
/// formatting dropped). Fails (Error) if `toml_text` is not valid TOML.
[[nodiscard]] std::string canonical_config_text(std::string_view toml_text);

/// FNV-1a 64-bit hash of `text` (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
[[nodiscard]] std::uint64_t fnv1a64(std::string_view text);

/// The hash a database records for a config: fnv1a64(canonical_config_text(toml_text)).
[[nodiscard]] std::uint64_t config_hash(std::string_view toml_text);

/// A run as stored (everything but the series, which load_series reads).
struct StoredRun {
  RunSpec spec;
  std::string policy;
  double k = 0.0;
  std::uint64_t seed = 0;
  double wall_seconds = 0.0;
  std::string finished_at;  ///< UTC, ISO 8601, when the run was committed
};

class ResultStore {
 public:
  /// Opens the database at `path` for a sweep of `identity`, creating it (and the schema) if it
  /// does not exist or has no tables. Fails if it is not an mcswarm database, has another schema
  /// version, or was made by another configuration or program version.
  [[nodiscard]] static ResultStore open(const std::filesystem::path& path, const ExperimentIdentity& identity);

  /// Opens an existing database for reading (export, plots, summaries), whatever its identity.
  /// Fails if it does not exist or is not an mcswarm database of this schema version.
  [[nodiscard]] static ResultStore open_existing(const std::filesystem::path& path);

  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ~ResultStore();

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  /// Ids of the runs present, ascending.
  [[nodiscard]] std::vector<std::size_t> finished_run_ids() const;

  /// The specs of `all` that are not in the database, in the order given. Fails if a stored run's
  /// key differs from the key of the spec with its id (the sweep expansion changed).
  [[nodiscard]] std::vector<RunSpec> unfinished(const std::vector<RunSpec>& all) const;

  /// Stores a finished run and all its samples in one transaction. Fails (and stores nothing) if
  /// its id or key is already present, or on any SQLite error.
  void write_run(const RunRecord& record);

  /// A free key/value entry of the meta table (e.g. "link.pdr_max" for the plots); overwrites.
  /// The identity keys (config_text, config_hash, program_version, schema_version,
  /// sweep_description) cannot be set.
  void set_meta(std::string_view key, std::string_view value);
  [[nodiscard]] std::optional<std::string> meta(std::string_view key) const;

  /// Every stored run, by ascending id.
  [[nodiscard]] std::vector<StoredRun> load_runs() const;

  /// The series of run `run_id`, by ascending time (empty if the run is absent).
  [[nodiscard]] std::vector<SecondSample> load_series(std::size_t run_id) const;

  /// Writes `dir`/runs.csv and `dir`/series.csv (creating `dir`); see the header comment.
  void export_csv(const std::filesystem::path& dir) const;

 private:
  struct Impl;
  ResultStore(std::filesystem::path path, std::unique_ptr<Impl> impl);

  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mcswarm
