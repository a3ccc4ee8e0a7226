// A study: a config's sweep run into a result store, resumably, by any number of processes.
//
// `run_study` is what `mcswarm sweep` and `mcswarm reproduce` do: expand the config's sweep axes
// (with the arena count overridable), identify every run (its effective config and the behaviour
// version give its id: experiment/result_store.hpp), keep this shard's part if asked, open or
// create the result store for this study (a store of another base config is refused), and run
// exactly the runs it does not hold yet, claiming each (experiment/result_store_claims.hpp) so that
// other sweeps on the same store share the work. Interrupting it (the cancel flag) loses nothing:
// the same call later does the rest. A finished study checkpoints the store.
//
// The pieces are public for the MPI driver (src/mcswarm/mpi/), which plans on rank 0, computes on
// the other ranks and stores on rank 0: `plan_study` and `StudySession` on rank 0,
// `expand_study` (cheap: no identities) on the workers.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/config.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/result_store_claims.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

/// Part I of N of a study (`--shard I/N`, 1-based): the runs at positions I-1, I-1+N, I-1+2N, ... of
/// the study's run list. Interleaving gives every shard the same share of each policy and k (whose
/// runs differ in cost by up to 2x), to within one run.
struct Shard {
  std::size_t index = 1;  ///< I, 1..count
  std::size_t count = 1;  ///< N

  /// Parses "I/N". Fails (usage Error naming --shard) unless 1 <= I <= N.
  [[nodiscard]] static Shard parse(std::string_view text);
};

struct StudyOptions {
  std::filesystem::path database{};           ///< the SQLite result store
  unsigned jobs = 0;                          ///< worker threads; 0: one per core
  std::optional<std::int64_t> arenas{};       ///< replaces the experiment.seed axis by seeds 1..arenas
  std::optional<Shard> shard{};               ///< only this part of the runs
  bool allow_mixed_versions = false;          ///< add runs to a store holding other behaviour versions
  const std::atomic<bool>* cancel = nullptr;  ///< when it becomes true, no further run starts
  std::ostream* progress = nullptr;           ///< where progress goes (nothing if null)
  bool terminal = false;                      ///< progress as a bar redrawn in place
  ClaimOptions claims{};                      ///< heartbeats (tests shorten them)
};

struct StudyOutcome {
  std::size_t total = 0;         ///< runs of the study (of this shard), each counted once
  std::size_t already_done = 0;  ///< found in the store at the start
  std::size_t finished = 0;      ///< computed and stored by this call
  std::size_t by_others = 0;     ///< stored by other sweeps on the store while this one ran
  std::size_t computed_twice = 0;  ///< computed here too, but another sweep stored them first (a lapsed claim)
  bool cancelled = false;
  double wall_seconds = 0.0;     ///< of this call's runs
  WorkerTimes worker_times;      ///< where the worker threads' time went (run_batch)
  std::vector<std::string> warnings;  ///< the store's (ResultStore::warnings)
};

/// The sweep axes of `config`, with the seed axis replaced by 1..arenas when given.
[[nodiscard]] std::vector<SweepAxis> study_axes(const ExperimentConfig& config, std::optional<std::int64_t> arenas);

/// Every run of the study's sweep, in expansion order, without run ids (cheap).
[[nodiscard]] std::vector<RunSpec> expand_study(const ConfigSource& source, const StudyOptions& options);

/// What a study computes.
struct StudyPlan {
  std::string base_config_text;  ///< effective_config_text(source, {}): the study's identity in a store
  std::vector<RunSpec> runs;     ///< distinct runs (with run ids) of this shard, in expansion order
};

/// Expands and identifies the study's runs: checks that every run's config parses (a bad value in
/// one corner of the sweep fails now, not after an hour), gives each its run id, drops runs equal
/// to an earlier one, and keeps the shard's part. Throws Error on bad input.
[[nodiscard]] StudyPlan plan_study(const ConfigSource& source, const StudyOptions& options);

/// The store side of a study: the store opened for it, the runs it still lacks, and the claims by
/// which this process takes them. `next` and `store` are the batch runner's source and sink.
class StudySession {
 public:
  StudySession(ConfigSource source, const StudyPlan& plan, const StudyOptions& options);

  [[nodiscard]] std::size_t total() const { return total_; }
  [[nodiscard]] std::size_t already_done() const { return already_done_; }

  /// Claims the next run to compute.
  SourceAnswer next();
  /// Stores a finished run (its claim goes with it).
  void store(const RunRecord& record);
  /// Leaves the store's writers and checkpoints the store; the counts of the session.
  StudyOutcome finish(bool cancelled, double wall_seconds);

 private:
  ConfigSource source_;
  ResultStore store_;
  std::size_t total_ = 0;
  std::size_t already_done_ = 0;
  std::size_t finished_ = 0;
  std::size_t duplicates_ = 0;  ///< runs this session computed that another had stored meanwhile
  std::optional<ClaimSession> claims_;
};

/// Runs the study of `source` (see the header comment). Throws Error on bad input or a mismatched
/// store, and after the pool stopped if a run failed (the other runs are stored).
StudyOutcome run_study(const ConfigSource& source, const StudyOptions& options);

}  // namespace mcswarm
