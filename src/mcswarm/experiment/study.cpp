#include "mcswarm/experiment/study.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/batch_runner.hpp"
#include "mcswarm/experiment/progress.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/run.hpp"

#ifndef MCSWARM_VERSION
#error "MCSWARM_VERSION must be defined by the build"
#endif

namespace mcswarm {

namespace {
constexpr std::string_view kSeedKey = "experiment.seed";
}  // namespace

std::vector<SweepAxis> study_axes(const ExperimentConfig& config, std::optional<std::int64_t> arenas) {
  std::vector<SweepAxis> axes = config.sweep;
  if (!arenas) return axes;
  if (*arenas < 1) fail("--arenas must be at least 1, not {}", *arenas);
  SweepAxis seeds = SweepAxis::integers(std::string(kSeedKey), 1, *arenas);
  const auto existing = std::find_if(axes.begin(), axes.end(), [](const SweepAxis& a) { return a.key == kSeedKey; });
  if (existing != axes.end()) {
    *existing = std::move(seeds);
  } else {
    axes.push_back(std::move(seeds));
  }
  return axes;
}

StudyOutcome run_study(const ConfigSource& source, const StudyOptions& options) {
  const ExperimentConfig config = parse_config(source);
  const std::vector<SweepAxis> axes = study_axes(config, options.arenas);
  const std::vector<RunSpec> specs = expand_sweep(axes);
  // Every run's config must parse before the first one starts: a bad value in one corner of the
  // sweep should fail now, not after an hour.
  for (const RunSpec& spec : specs) parse_config(source, spec.assignments);

  ResultStore store = ResultStore::open(options.database, {resolved_config_text(source), MCSWARM_VERSION, describe_sweep(axes)});
  if (const auto* paper = std::get_if<PaperLinkModel>(&config.link.alternative())) {
    store.set_meta("link.pdr_max", fmt::format("{}", paper->pdr_max));
    store.set_meta("link.d0", fmt::format("{}", paper->d0));
  }
  const std::vector<RunSpec> todo = store.unfinished(specs);

  StudyOutcome outcome;
  outcome.total = specs.size();
  outcome.already_done = specs.size() - todo.size();
  std::optional<ProgressReporter> progress;
  if (options.progress != nullptr) {
    ProgressOptions progress_options;
    progress_options.terminal = options.terminal;
    progress.emplace(specs.size(), outcome.already_done, *options.progress, progress_options);
  }
  const auto start = std::chrono::steady_clock::now();
  const BatchOutcome batch = run_batch(
      todo, {.jobs = options.jobs, .cancel = options.cancel}, make_run_function(source),
      [&store](const RunRecord& record) { store.write_run(record); }, progress ? &*progress : nullptr);
  outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.finished = batch.finished;
  outcome.cancelled = batch.cancelled;
  return outcome;
}

}  // namespace mcswarm
