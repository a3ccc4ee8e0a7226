#include "mcswarm/experiment/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <unordered_map>
#include <unordered_set>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/experiment/progress.hpp"
#include "mcswarm/experiment/run.hpp"

namespace mcswarm {

namespace {
constexpr std::string_view kSeedKey = "experiment.seed";

std::optional<std::size_t> parse_count(std::string_view text) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}
}  // namespace

Shard Shard::parse(std::string_view text) {
  const auto slash = text.find('/');
  const auto index = slash == std::string_view::npos ? std::nullopt : parse_count(text.substr(0, slash));
  const auto count = slash == std::string_view::npos ? std::nullopt : parse_count(text.substr(slash + 1));
  if (!index || !count || *index < 1 || *index > *count)
    fail("--shard {}: expected I/N with 1 <= I <= N (part I of N), e.g. --shard 2/8", text);
  return {*index, *count};
}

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

std::vector<RunSpec> expand_study(const ConfigSource& source, const StudyOptions& options) {
  return expand_sweep(study_axes(parse_config(source), options.arenas));
}

StudyPlan plan_study(const ConfigSource& source, const StudyOptions& options) {
  StudyPlan plan;
  plan.base_config_text = effective_config_text(source, {});
  std::unordered_map<std::string, std::string> identity_of;  // run id -> effective config, to catch collisions
  std::vector<RunSpec> distinct;
  for (RunSpec& spec : expand_study(source, options)) {
    (void)parse_config(source, spec.assignments);
    std::string text = effective_config_text(source, spec.assignments);
    spec.run_id = run_id_for(text, kBehaviourVersion);
    const auto [known, inserted] = identity_of.try_emplace(spec.run_id, std::move(text));
    if (!inserted) {
      if (known->second != effective_config_text(source, spec.assignments))
        fail("run id {} is shared by two different runs of the sweep (a 64-bit hash collision, at {}); change the "
             "sweep slightly (e.g. one more or one less arena)",
             spec.run_id, spec.key());
      continue;  // the same run as an earlier one (e.g. two spellings of one value)
    }
    distinct.push_back(std::move(spec));
  }
  if (!options.shard) {
    plan.runs = std::move(distinct);
    return plan;
  }
  for (std::size_t i = options.shard->index - 1; i < distinct.size(); i += options.shard->count)
    plan.runs.push_back(std::move(distinct[i]));
  return plan;
}

StudySession::StudySession(ConfigSource source, const StudyPlan& plan, const StudyOptions& options)
    : source_(std::move(source)),
      store_(ResultStore::open_study(options.database,
                                     {plan.base_config_text, kBehaviourVersion, std::string(program_version())},
                                     {.allow_mixed_versions = options.allow_mixed_versions})) {
  const ExperimentConfig config = parse_config(source_);
  if (const auto* paper = std::get_if<PaperLinkModel>(&config.link.alternative())) {
    // For the plots' Figure 3; written only when missing or different, so that a sweep with
    // nothing to do writes nothing.
    for (const auto& [key, value] :
         {std::pair{"link.pdr_max", fmt::format("{}", paper->pdr_max)}, std::pair{"link.d0", fmt::format("{}", paper->d0)}})
      if (store_.meta(key) != value) store_.set_meta(key, value);
  }
  const std::vector<std::string> stored_ids = store_.run_ids();
  const std::unordered_set<std::string> stored(stored_ids.begin(), stored_ids.end());
  std::vector<RunSpec> todo;
  for (const RunSpec& spec : plan.runs)
    if (!stored.contains(spec.run_id)) todo.push_back(spec);
  total_ = plan.runs.size();
  already_done_ = total_ - todo.size();
  claims_.emplace(store_, std::move(todo), options.claims);
}

SourceAnswer StudySession::next() { return claims_->next(); }

void StudySession::store(const RunRecord& record) {
  if (store_.write_run(record, effective_config_text(source_, record.spec.assignments)))
    ++finished_;
  else
    ++duplicates_;
}

StudyOutcome StudySession::finish(bool cancelled, double wall_seconds) {
  StudyOutcome outcome;
  outcome.total = total_;
  outcome.already_done = already_done_;
  outcome.finished = finished_;
  outcome.by_others = claims_->stored_by_others() + duplicates_;
  outcome.computed_twice = duplicates_;
  // A flag raised after the last run was handed out cancelled nothing.
  outcome.cancelled = cancelled && outcome.already_done + outcome.finished + outcome.by_others < total_;
  outcome.wall_seconds = wall_seconds;
  outcome.warnings = store_.warnings();
  claims_.reset();
  store_.checkpoint();
  return outcome;
}

StudyOutcome run_study(const ConfigSource& source, const StudyOptions& options) {
  const StudyPlan plan = plan_study(source, options);
  StudySession session(source, plan, options);
  std::optional<ProgressReporter> progress;
  if (options.progress != nullptr) {
    ProgressOptions progress_options;
    progress_options.terminal = options.terminal;
    progress.emplace(session.total(), session.already_done(), *options.progress, progress_options);
  }
  const auto start = std::chrono::steady_clock::now();
  const BatchOutcome batch = run_batch([&] { return session.next(); }, {.jobs = options.jobs, .cancel = options.cancel},
                                       make_run_function(source), [&](const RunRecord& record) { session.store(record); },
                                       progress ? &*progress : nullptr);
  StudyOutcome outcome =
      session.finish(batch.cancelled, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  outcome.worker_times = batch.times;
  return outcome;
}

}  // namespace mcswarm
