// A study: a config's sweep run into a result store, resumably, on a pool of workers.
//
// `run_study` is what `mcswarm sweep` and `mcswarm reproduce` do: expand the config's sweep axes
// (with the arena count and duration overridable), open or create the result store for exactly
// this experiment (a database made by another config is refused), run only the runs it does not
// hold yet, and store each one as it finishes. Interrupting it (the cancel flag) loses nothing:
// the same call later does the rest.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <vector>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

struct StudyOptions {
  std::filesystem::path database;             ///< the SQLite result store
  unsigned jobs = 0;                          ///< worker threads; 0: one per core
  std::optional<std::int64_t> arenas;         ///< replaces the experiment.seed axis by seeds 1..arenas
  const std::atomic<bool>* cancel = nullptr;  ///< when it becomes true, no further run starts
  std::ostream* progress = nullptr;           ///< where progress goes (nothing if null)
  bool terminal = false;                      ///< progress as a bar redrawn in place
};

struct StudyOutcome {
  std::size_t total = 0;         ///< runs in the sweep
  std::size_t already_done = 0;  ///< found in the database at the start
  std::size_t finished = 0;      ///< run and stored by this call
  bool cancelled = false;
  double wall_seconds = 0.0;     ///< of this call's runs
};

/// The sweep axes of `config`, with the seed axis replaced by 1..arenas when given.
std::vector<SweepAxis> study_axes(const ExperimentConfig& config, std::optional<std::int64_t> arenas);

/// Runs the study of `source` (see the header comment). Throws Error on bad input or a mismatched
/// database, and after the pool stopped if a run failed (the other runs are stored).
StudyOutcome run_study(const ConfigSource& source, const StudyOptions& options);

}  // namespace mcswarm
